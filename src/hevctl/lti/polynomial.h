// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace hevctl::lti {

/// A real polynomial p(s) = c[0] s^n + c[1] s^(n-1) + ... + c[n], stored highest power
/// first as in MATLAB and the paper. Leading zeros are stripped on construction, so
/// `degree()` is exact; the zero polynomial has degree -1 and an empty coefficient list.
class Polynomial {
 public:
  /// The zero polynomial.
  Polynomial() = default;
  /// From coefficients, highest power first. Throws std::invalid_argument on NaN/inf.
  explicit Polynomial(std::vector<double> coefficients);
  Polynomial(std::initializer_list<double> coefficients)
      : Polynomial(std::vector<double>(coefficients)) {}
  /// The constant polynomial c.
  static Polynomial constant(double c);
  /// gain * prod (s - r_i). Complex roots must come in conjugate pairs (to 1e-9
  /// relative); the result's imaginary rounding is discarded. Throws otherwise.
  static Polynomial from_roots(const std::vector<std::complex<double>>& roots, double gain = 1.0);

  /// Degree; -1 for the zero polynomial.
  int degree() const { return static_cast<int>(c_.size()) - 1; }
  bool is_zero() const { return c_.empty(); }
  /// Coefficients, highest power first (empty for the zero polynomial).
  const std::vector<double>& coefficients() const { return c_; }
  /// Coefficient of s^power (0 when power is above the degree or negative).
  double coefficient(int power) const;
  /// Coefficient of the highest power (0 for the zero polynomial).
  double leading() const { return c_.empty() ? 0.0 : c_.front(); }

  /// Horner evaluation.
  double operator()(double s) const;
  std::complex<double> operator()(std::complex<double> s) const;
  /// p(jω) by Horner's rule in real arithmetic (two multiplications per coefficient).
  std::complex<double> at_jw(double omega) const;

  Polynomial derivative() const;
  /// Roots as the eigenvalues of the balanced companion matrix (LAPACK DGEEV, which
  /// balances by permutation and scaling, as MATLAB's roots). Zero roots from trailing
  /// zero coefficients are returned exactly. Empty for constants.
  std::vector<std::complex<double>> roots() const;

  /// p(-s): the coefficient of s^k changes sign for odd k.
  Polynomial mirrored() const;
  /// Same polynomial scaled so that the leading coefficient is 1. Throws for zero.
  Polynomial monic() const;

  Polynomial& operator+=(const Polynomial& other);
  Polynomial& operator-=(const Polynomial& other);
  Polynomial& operator*=(const Polynomial& other);
  Polynomial& operator*=(double k);
  friend Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
  friend Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
  friend Polynomial operator*(Polynomial a, const Polynomial& b) { return a *= b; }
  friend Polynomial operator*(Polynomial a, double k) { return a *= k; }
  friend Polynomial operator*(double k, Polynomial a) { return a *= k; }
  friend Polynomial operator-(Polynomial a) { return a *= -1.0; }
  friend bool operator==(const Polynomial& a, const Polynomial& b) { return a.c_ == b.c_; }

  /// "s^2 + 2 s + 0.001" style, with %.6g coefficients; variable name configurable.
  std::string to_string(char variable = 's') const;

 private:
  void strip();
  std::vector<double> c_;
};

/// The Routh array of a polynomial, built with the two classical special cases:
/// - a zero (to rounding) first-column entry in an otherwise non-zero row is replaced by
///   +epsilon (the ε-method; sign changes are counted in the limit ε → 0+);
/// - an all-zero row is replaced by the coefficients of the derivative of the auxiliary
///   polynomial formed from the row above (roots symmetric about the origin).
/// Reference: Dorf & Bishop, Modern Control Systems, §6.2; Ogata, Modern Control
/// Engineering, §5-6.
struct RouthArray {
  /// rows[k] belongs to s^(n-k); every row is padded to the same length.
  std::vector<std::vector<double>> rows;
  /// Sign changes in the first column = number of roots with positive real part.
  int rhp_roots = 0;
  /// Roots on the imaginary axis (from auxiliary polynomials), counted with multiplicity.
  int imaginary_axis_roots = 0;
  /// True when a zero first-column entry was replaced by ε.
  bool epsilon_used = false;
  /// Indices of the rows that were all zero (replaced by an auxiliary derivative).
  std::vector<int> zero_rows;
};

/// Routh array of p (degree >= 1). Throws std::invalid_argument for constants or the
/// zero polynomial. A negative leading coefficient is handled by negating p.
RouthArray routh_array(const Polynomial& p);

/// True when every root of p has a strictly negative real part, decided by the Routh
/// array (no root finding). Any ε substitution or zero row means a root on or right of
/// the imaginary axis, hence false. Constants (degree 0, non-zero) are Hurwitz.
bool is_hurwitz(const Polynomial& p);

}  // namespace hevctl::lti
