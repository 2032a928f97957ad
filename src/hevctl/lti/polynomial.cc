// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/polynomial.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

extern "C" {
// LAPACK: eigenvalues of a general matrix, with balancing (permutation and scaling).
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t jobvl_len,
            std::size_t jobvr_len);
}

namespace hevctl::lti {

Polynomial::Polynomial(std::vector<double> coefficients) : c_(std::move(coefficients)) {
  for (std::size_t i = 0; i < c_.size(); ++i) {
    if (!std::isfinite(c_[i])) {
      std::ostringstream msg;
      msg << "Polynomial: coefficient " << i << " (highest power first) is " << c_[i]
          << "; expected a finite number";
      throw std::invalid_argument(msg.str());
    }
  }
  strip();
}

Polynomial Polynomial::constant(double c) { return Polynomial(std::vector<double>{c}); }

Polynomial Polynomial::from_roots(const std::vector<std::complex<double>>& roots, double gain) {
  std::vector<std::complex<double>> c{std::complex<double>(gain, 0.0)};
  for (const auto& r : roots) {
    c.emplace_back(0.0, 0.0);
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] -= r * c[k - 1];
  }
  double scale = 0.0;
  for (const auto& x : c) scale = std::max(scale, std::abs(x));
  std::vector<double> real(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (std::abs(c[k].imag()) > 1e-9 * std::max(scale, 1.0) * static_cast<double>(c.size())) {
      std::ostringstream msg;
      msg << "Polynomial::from_roots: the roots are not closed under conjugation (coefficient " << k
          << " has imaginary part " << c[k].imag() << ")";
      throw std::invalid_argument(msg.str());
    }
    real[k] = c[k].real();
  }
  return Polynomial(std::move(real));
}

void Polynomial::strip() {
  auto first = std::find_if(c_.begin(), c_.end(), [](double x) { return x != 0.0; });
  c_.erase(c_.begin(), first);
}

double Polynomial::coefficient(int power) const {
  if (power < 0 || power > degree()) return 0.0;
  return c_[static_cast<std::size_t>(degree() - power)];
}

double Polynomial::operator()(double s) const {
  double acc = 0.0;
  for (double x : c_) acc = acc * s + x;
  return acc;
}

std::complex<double> Polynomial::operator()(std::complex<double> s) const {
  std::complex<double> acc = 0.0;
  for (double x : c_) acc = acc * s + x;
  return acc;
}

std::complex<double> Polynomial::at_jw(double omega) const {
  // (re + j im)(jω) + x = (x − im ω) + j re ω
  double re = 0.0;
  double im = 0.0;
  for (double x : c_) {
    const double next_re = x - im * omega;
    im = re * omega;
    re = next_re;
  }
  return {re, im};
}

Polynomial Polynomial::derivative() const {
  if (degree() < 1) return {};
  std::vector<double> d(c_.size() - 1);
  const int n = degree();
  for (int k = 0; k < n; ++k)
    d[static_cast<std::size_t>(k)] = c_[static_cast<std::size_t>(k)] * (n - k);
  return Polynomial(std::move(d));
}

std::vector<std::complex<double>> Polynomial::roots() const {
  std::vector<std::complex<double>> result;
  if (degree() < 1) return result;
  // Trailing zeros are exact roots at the origin.
  std::size_t last = c_.size();
  while (last > 1 && c_[last - 1] == 0.0) {
    --last;
    result.emplace_back(0.0, 0.0);
  }
  const int n = static_cast<int>(last) - 1;
  if (n == 0) return result;
  if (n == 1) {
    result.emplace_back(-c_[1] / c_[0], 0.0);
    return result;
  }
  // Companion matrix (first row -c[1..n]/c[0], ones on the subdiagonal), column-major.
  std::vector<double> a(static_cast<std::size_t>(n * n), 0.0);
  for (int j = 0; j < n; ++j)
    a[static_cast<std::size_t>(j * n)] = -c_[static_cast<std::size_t>(j + 1)] / c_[0];
  for (int i = 1; i < n; ++i) a[static_cast<std::size_t>((i - 1) * n + i)] = 1.0;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  int lwork = -1;
  int info = 0;
  double query = 0.0;
  const int one = 1;
  dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), nullptr, &one, nullptr, &one, &query,
         &lwork, &info, 1, 1);
  lwork = std::max(static_cast<int>(query), 4 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), nullptr, &one, nullptr, &one,
         work.data(), &lwork, &info, 1, 1);
  if (info != 0) {
    throw std::runtime_error("Polynomial::roots: LAPACK DGEEV failed with INFO = " +
                             std::to_string(info) + " for " + to_string());
  }
  for (int i = 0; i < n; ++i)
    result.emplace_back(wr[static_cast<std::size_t>(i)], wi[static_cast<std::size_t>(i)]);
  return result;
}

Polynomial Polynomial::mirrored() const {
  std::vector<double> m = c_;
  const int n = degree();
  for (int k = 0; k <= n; ++k) {
    if ((n - k) % 2 == 1) m[static_cast<std::size_t>(k)] = -m[static_cast<std::size_t>(k)];
  }
  return Polynomial(std::move(m));
}

Polynomial Polynomial::monic() const {
  if (is_zero())
    throw std::invalid_argument(
        "Polynomial::monic: the zero polynomial has no leading coefficient");
  Polynomial p = *this;
  const double lead = p.c_.front();
  for (double& x : p.c_) x /= lead;
  p.c_.front() = 1.0;
  return p;
}

Polynomial& Polynomial::operator+=(const Polynomial& other) {
  if (other.c_.size() > c_.size()) c_.insert(c_.begin(), other.c_.size() - c_.size(), 0.0);
  const std::size_t offset = c_.size() - other.c_.size();
  for (std::size_t k = 0; k < other.c_.size(); ++k) c_[offset + k] += other.c_[k];
  strip();
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& other) { return *this += -1.0 * other; }

Polynomial& Polynomial::operator*=(const Polynomial& other) {
  if (is_zero() || other.is_zero()) {
    c_.clear();
    return *this;
  }
  std::vector<double> r(c_.size() + other.c_.size() - 1, 0.0);
  for (std::size_t i = 0; i < c_.size(); ++i)
    for (std::size_t j = 0; j < other.c_.size(); ++j) r[i + j] += c_[i] * other.c_[j];
  c_ = std::move(r);
  strip();
  return *this;
}

Polynomial& Polynomial::operator*=(double k) {
  if (!std::isfinite(k)) throw std::invalid_argument("Polynomial: scaling by a non-finite number");
  for (double& x : c_) x *= k;
  strip();
  return *this;
}

std::string Polynomial::to_string(char variable) const {
  if (is_zero()) return "0";
  std::string out;
  const int n = degree();
  for (int k = 0; k <= n; ++k) {
    double x = c_[static_cast<std::size_t>(k)];
    if (x == 0.0) continue;
    const int power = n - k;
    char buf[64];
    if (out.empty()) {
      if (x < 0) out += "-";
    } else {
      out += x < 0 ? " - " : " + ";
    }
    x = std::abs(x);
    const bool unit = (x == 1.0 && power > 0);
    if (!unit) {
      std::snprintf(buf, sizeof buf, "%.6g", x);
      out += buf;
    }
    if (power > 0) {
      out += variable;
      if (power > 1) out += "^" + std::to_string(power);
    }
  }
  return out;
}

namespace {

// One Routh row entry with its rounding-error scale, so "zero" means zero to rounding.
struct Entry {
  double value;
  double error;  // absolute rounding-error bound estimate
};

bool is_negligible(const Entry& e) { return std::abs(e.value) <= e.error; }

}  // namespace

RouthArray routh_array(const Polynomial& p_in) {
  if (p_in.degree() < 1) {
    throw std::invalid_argument("routh_array: need a polynomial of degree >= 1, got " +
                                p_in.to_string());
  }
  const Polynomial p = p_in.leading() < 0 ? -p_in : p_in;
  const int n = p.degree();
  const std::size_t width = static_cast<std::size_t>(n / 2 + 1);
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const std::size_t rows_count = static_cast<std::size_t>(n + 1);
  std::vector<std::vector<Entry>> rows(rows_count, std::vector<Entry>(width, Entry{0.0, 0.0}));
  const auto& c = p.coefficients();
  for (int k = 0; k <= n; ++k) {
    const std::size_t r = static_cast<std::size_t>(k % 2);
    const std::size_t col = static_cast<std::size_t>(k / 2);
    rows[r][col] = Entry{c[static_cast<std::size_t>(k)], 0.0};
  }
  RouthArray out;
  // Scale for ε: tiny relative to the largest coefficient.
  double cmax = 0.0;
  for (double x : c) cmax = std::max(cmax, std::abs(x));
  const double epsilon = 1e-9 * cmax;
  int aux_row = -1;  // row index of the most recent auxiliary polynomial
  int aux_degree = 0;

  auto row_is_zero = [&](std::size_t r) {
    return std::all_of(rows[r].begin(), rows[r].end(), is_negligible);
  };

  for (std::size_t r = 1; r < rows_count; ++r) {
    if (r >= 2) {
      const auto& a = rows[r - 2];
      const auto& b = rows[r - 1];
      for (std::size_t j = 0; j + 1 < width; ++j) {
        // r[j] = (b0 * a[j+1] - a0 * b[j+1]) / b0 = a[j+1] - a0 * b[j+1] / b0
        const double q = a[0].value * b[j + 1].value / b[0].value;
        const double v = a[j + 1].value - q;
        const double err =
            16.0 * kEps * (std::abs(a[j + 1].value) + std::abs(q)) + a[j + 1].error +
            std::abs(q) * (b[j + 1].error / std::max(std::abs(b[j + 1].value), 1e-300) +
                           a[0].error / std::max(std::abs(a[0].value), 1e-300) +
                           b[0].error / std::abs(b[0].value));
        rows[r][j] = Entry{v, err};
      }
      rows[r][width - 1] = Entry{0.0, 0.0};
    }
    // Entries beyond the polynomial's remaining degree are structurally zero.
    const int power = n - static_cast<int>(r);
    const std::size_t used = static_cast<std::size_t>(power / 2 + 1);
    for (std::size_t j = used; j < width; ++j) rows[r][j] = Entry{0.0, 0.0};
    if (row_is_zero(r)) {
      // Auxiliary polynomial from row r-1 (powers power+1, power-1, ...): replace by its
      // derivative's coefficients.
      out.zero_rows.push_back(static_cast<int>(r));
      const int aux_power = power + 1;
      aux_row = static_cast<int>(r) - 1;
      aux_degree = aux_power;
      for (std::size_t j = 0; j < used; ++j) {
        const int pw = aux_power - 2 * static_cast<int>(j);
        rows[r][j] = Entry{rows[r - 1][j].value * pw, rows[r - 1][j].error * pw};
      }
    } else if (is_negligible(rows[r][0])) {
      out.epsilon_used = true;
      rows[r][0] = Entry{epsilon, 0.0};
    }
  }
  // Count sign changes in the first column.
  auto sign_changes = [&](std::size_t from) {
    int changes = 0;
    for (std::size_t r = from + 1; r < rows_count; ++r) {
      if ((rows[r][0].value > 0) != (rows[r - 1][0].value > 0)) ++changes;
    }
    return changes;
  };
  out.rhp_roots = sign_changes(0);
  if (aux_row >= 0) {
    // Roots of the auxiliary polynomial are symmetric about the origin: those in the right
    // half plane equal the sign changes from its row down; the rest lie on the jω axis.
    // Repeated zero rows nest; the outermost auxiliary polynomial contains the inner ones.
    const int first_aux = out.zero_rows.front() - 1;
    const int first_degree = n - first_aux;
    const int rhp_aux = sign_changes(static_cast<std::size_t>(first_aux));
    out.imaginary_axis_roots = first_degree - 2 * rhp_aux;
    (void)aux_degree;
  }
  out.rows.assign(rows_count, std::vector<double>(width, 0.0));
  for (std::size_t r = 0; r < rows_count; ++r)
    for (std::size_t j = 0; j < width; ++j) out.rows[r][j] = rows[r][j].value;
  return out;
}

bool is_hurwitz(const Polynomial& p) {
  if (p.is_zero()) return false;
  if (p.degree() == 0) return true;
  // Necessary condition: all coefficients strictly of one sign.
  const double s = p.leading() > 0 ? 1.0 : -1.0;
  for (double x : p.coefficients()) {
    if (s * x <= 0.0) return false;
  }
  const RouthArray r = routh_array(p);
  return r.rhp_roots == 0 && !r.epsilon_used && r.zero_rows.empty();
}

}  // namespace hevctl::lti
