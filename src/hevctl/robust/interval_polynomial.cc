// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/interval_polynomial.h"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace hevctl::robust {

namespace {

std::string num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

std::string power_name(int power) {
  if (power == 0) return "s^0 (constant)";
  return "s^" + std::to_string(power);
}

}  // namespace

IntervalPolynomial::IntervalPolynomial(std::vector<double> lower, std::vector<double> upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.empty() || upper_.empty()) {
    throw std::invalid_argument("interval polynomial: empty coefficient list (lower has " +
                                std::to_string(lower_.size()) + ", upper " +
                                std::to_string(upper_.size()) + " coefficients)");
  }
  if (lower_.size() != upper_.size()) {
    throw std::invalid_argument("interval polynomial: lower has " + std::to_string(lower_.size()) +
                                " coefficients, upper " + std::to_string(upper_.size()) +
                                "; they must have the same degree");
  }
  const int n = degree();
  for (std::size_t k = 0; k < lower_.size(); ++k) {
    const int power = n - static_cast<int>(k);
    const double lo = lower_[k];
    const double hi = upper_[k];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      throw std::invalid_argument("interval polynomial: coefficient of " + power_name(power) +
                                  " has a non-finite bound [" + num(lo) + ", " + num(hi) + "]");
    }
    if (lo > hi) {
      throw std::invalid_argument("interval polynomial: coefficient of " + power_name(power) +
                                  " has lower bound " + num(lo) + " > upper bound " + num(hi));
    }
  }
  if (lower_.front() <= 0.0 && upper_.front() >= 0.0) {
    throw std::invalid_argument("interval polynomial: the leading coefficient interval (" +
                                power_name(n) + ") [" + num(lower_.front()) + ", " +
                                num(upper_.front()) +
                                "] contains 0, so members drop degree (Kharitonov's theorem "
                                "needs a degree-invariant family)");
  }
}

IntervalPolynomial IntervalPolynomial::point(const lti::Polynomial& p) {
  if (p.is_zero()) throw std::invalid_argument("interval polynomial: the zero polynomial");
  return IntervalPolynomial(p.coefficients(), p.coefficients());
}

double IntervalPolynomial::lower_coefficient(int power) const {
  if (power < 0 || power > degree()) return 0.0;
  return lower_[static_cast<std::size_t>(degree() - power)];
}

double IntervalPolynomial::upper_coefficient(int power) const {
  if (power < 0 || power > degree()) return 0.0;
  return upper_[static_cast<std::size_t>(degree() - power)];
}

lti::Polynomial IntervalPolynomial::member(const std::vector<double>& t) const {
  if (t.size() != lower_.size()) {
    throw std::invalid_argument("interval polynomial member: got " + std::to_string(t.size()) +
                                " parameters for " + std::to_string(lower_.size()) +
                                " coefficients");
  }
  std::vector<double> c(lower_.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!(t[k] >= 0.0 && t[k] <= 1.0)) {
      throw std::invalid_argument("interval polynomial member: t[" + std::to_string(k) +
                                  "] = " + num(t[k]) + " is outside [0, 1]");
    }
    c[k] = t[k] == 1.0 ? upper_[k] : lower_[k] + t[k] * (upper_[k] - lower_[k]);
  }
  return lti::Polynomial(std::move(c));
}

bool IntervalPolynomial::contains(const lti::Polynomial& p) const {
  if (p.degree() > degree()) return false;
  for (int power = 0; power <= degree(); ++power) {
    const double a = p.coefficient(power);
    if (a < lower_coefficient(power) || a > upper_coefficient(power)) return false;
  }
  return true;
}

IntervalPolynomial IntervalPolynomial::negated() const {
  std::vector<double> lo(upper_.size());
  std::vector<double> hi(lower_.size());
  for (std::size_t k = 0; k < lo.size(); ++k) {
    lo[k] = -upper_[k];
    hi[k] = -lower_[k];
  }
  return IntervalPolynomial(std::move(lo), std::move(hi));
}

bool kharitonov_uses_upper(int k, int power) {
  const int r = power % 4;
  switch (k) {
    case 0:
      return r == 2 || r == 3;
    case 1:
      return r == 0 || r == 3;
    case 2:
      return r == 1 || r == 2;
    case 3:
      return r == 0 || r == 1;
    default:
      throw std::invalid_argument("kharitonov_uses_upper: index " + std::to_string(k) +
                                  " is not 0..3");
  }
}

std::array<lti::Polynomial, 4> kharitonov_polynomials(const IntervalPolynomial& p) {
  if (!p.leading_positive()) {
    std::array<lti::Polynomial, 4> out = kharitonov_polynomials(p.negated());
    for (auto& q : out) q = -q;
    return out;
  }
  std::array<lti::Polynomial, 4> out;
  const int n = p.degree();
  for (int k = 0; k < 4; ++k) {
    std::vector<double> c(static_cast<std::size_t>(n + 1));
    for (int power = 0; power <= n; ++power) {
      c[static_cast<std::size_t>(n - power)] =
          kharitonov_uses_upper(k, power) ? p.upper_coefficient(power) : p.lower_coefficient(power);
    }
    out[static_cast<std::size_t>(k)] = lti::Polynomial(std::move(c));
  }
  return out;
}

KharitonovAnalysis kharitonov_analysis(const IntervalPolynomial& p) {
  KharitonovAnalysis a;
  a.polynomials = kharitonov_polynomials(p);
  a.robustly_stable = true;
  for (std::size_t k = 0; k < 4; ++k) {
    a.hurwitz[k] = lti::is_hurwitz(a.polynomials[k]);
    a.robustly_stable = a.robustly_stable && a.hurwitz[k];
  }
  return a;
}

std::string_view kharitonov_name(int k) {
  static constexpr std::array<std::string_view, 4> kNames = {"p1", "p2", "p3", "p4"};
  if (k < 0 || k > 3) {
    throw std::invalid_argument("kharitonov_name: index " + std::to_string(k) + " is not 0..3");
  }
  return kNames[static_cast<std::size_t>(k)];
}

}  // namespace hevctl::robust
