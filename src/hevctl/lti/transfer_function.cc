// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/transfer_function.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hevctl::lti {

TransferFunction::TransferFunction(Polynomial num, Polynomial den)
    : num_(std::move(num)), den_(std::move(den)) {
  if (den_.is_zero()) {
    throw std::invalid_argument(
        "TransferFunction: the denominator is the zero polynomial (numerator " + num_.to_string() +
        ")");
  }
}

double TransferFunction::dcgain() const {
  const double n0 = num_.coefficient(0);
  const double d0 = den_.coefficient(0);
  if (d0 != 0.0) return n0 / d0;
  // Pole at the origin: look at the lowest-order terms (as MATLAB, +-inf or NaN).
  int kn = 0;
  while (kn <= num_.degree() && num_.coefficient(kn) == 0.0) ++kn;
  int kd = 0;
  while (kd <= den_.degree() && den_.coefficient(kd) == 0.0) ++kd;
  if (num_.is_zero()) return std::numeric_limits<double>::quiet_NaN();
  if (kn > kd) return 0.0;
  if (kn == kd) return num_.coefficient(kn) / den_.coefficient(kd);
  const double sign = (num_.coefficient(kn) > 0) == (den_.coefficient(kd) > 0) ? 1.0 : -1.0;
  return sign * std::numeric_limits<double>::infinity();
}

void TransferFunction::check_proper(std::string_view context) const {
  if (is_proper()) return;
  throw std::invalid_argument(std::string(context) + " " + to_string() +
                              " is improper (numerator degree " + std::to_string(num_.degree()) +
                              " > denominator degree " + std::to_string(den_.degree()) + ")");
}

TransferFunction TransferFunction::normalized() const {
  const double lead = den_.leading();
  return {num_ * (1.0 / lead), den_.monic()};
}

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return {a.num_ * b.num_, a.den_ * b.den_};
}

TransferFunction operator+(const TransferFunction& a, const TransferFunction& b) {
  if (a.den_ == b.den_) return {a.num_ + b.num_, a.den_};
  return {a.num_ * b.den_ + b.num_ * a.den_, a.den_ * b.den_};
}

TransferFunction operator-(const TransferFunction& a) { return {-a.num_, a.den_}; }

TransferFunction operator-(const TransferFunction& a, const TransferFunction& b) {
  return a + (-b);
}

TransferFunction operator/(const TransferFunction& a, const TransferFunction& b) {
  if (b.num_.is_zero()) {
    throw std::invalid_argument("TransferFunction: division by the zero transfer function");
  }
  return {a.num_ * b.den_, a.den_ * b.num_};
}

std::string TransferFunction::to_string() const {
  if (den_.degree() == 0 && den_.leading() == 1.0) return num_.to_string();
  return "(" + num_.to_string() + ")/(" + den_.to_string() + ")";
}

TransferFunction series(const TransferFunction& sys1, const TransferFunction& sys2) {
  return sys2 * sys1;
}

TransferFunction parallel(const TransferFunction& sys1, const TransferFunction& sys2) {
  return sys1 + sys2;
}

TransferFunction feedback(const TransferFunction& sys1, const TransferFunction& sys2, int sign) {
  if (sign != 1 && sign != -1) {
    throw std::invalid_argument("feedback: sign must be -1 (negative) or +1 (positive), got " +
                                std::to_string(sign));
  }
  // G/(1 - sign G H) = nG dH / (dG dH - sign nG nH)
  Polynomial num = sys1.num() * sys2.den();
  Polynomial den = sys1.den() * sys2.den() - static_cast<double>(sign) * (sys1.num() * sys2.num());
  if (den.is_zero()) {
    throw std::invalid_argument("feedback: the closed loop is ill-posed (1 - sign*G*H = 0)");
  }
  return {std::move(num), std::move(den)};
}

TransferFunction minreal(const TransferFunction& sys, double tol) {
  if (sys.num().is_zero())
    return TransferFunction(Polynomial::constant(0.0), Polynomial::constant(1.0));
  auto zeros = sys.zeros();
  auto poles = sys.poles();
  std::vector<bool> zero_used(zeros.size(), false);
  std::vector<std::complex<double>> kept_poles;
  for (const auto& p : poles) {
    bool cancelled = false;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < zeros.size(); ++i) {
      if (zero_used[i]) continue;
      const double d = std::abs(zeros[i] - p);
      if (d < best) {
        best = d;
        best_index = i;
      }
    }
    if (best <= tol * std::max(1.0, std::abs(p))) {
      zero_used[best_index] = true;
      cancelled = true;
    }
    if (!cancelled) kept_poles.push_back(p);
  }
  if (kept_poles.size() == poles.size()) return sys;
  std::vector<std::complex<double>> kept_zeros;
  for (std::size_t i = 0; i < zeros.size(); ++i)
    if (!zero_used[i]) kept_zeros.push_back(zeros[i]);
  const double gain = sys.num().leading() / sys.den().leading();
  return {Polynomial::from_roots(kept_zeros, gain), Polynomial::from_roots(kept_poles)};
}

std::complex<double> TransferFunction::freqresp(double omega) const {
  const std::complex<double> n = num_.at_jw(omega);
  const std::complex<double> d = den_.at_jw(omega);
  const double nr = n.real();
  const double ni = n.imag();
  const double dr = d.real();
  const double di = d.imag();
  if (dr == 0.0 && di == 0.0) return n / d;  // the C99 rules for x/0 (inf, nan)
  if (std::abs(dr) >= std::abs(di)) {
    const double r = di / dr;
    const double t = dr + di * r;
    return {(nr + ni * r) / t, (ni - nr * r) / t};
  }
  const double r = dr / di;
  const double t = dr * r + di;
  return {(nr * r + ni) / t, (ni * r - nr) / t};
}

}  // namespace hevctl::lti
