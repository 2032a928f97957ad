// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/lti/polynomial.h"

namespace hevctl::lti {

/// A continuous-time SISO transfer function G(s) = num(s) / den(s), polynomials highest
/// power first. A value type: copyable, all operations return new objects.
class TransferFunction {
 public:
  /// G(s) = 1.
  TransferFunction() : num_(Polynomial::constant(1.0)), den_(Polynomial::constant(1.0)) {}
  /// Throws std::invalid_argument when den is the zero polynomial.
  TransferFunction(Polynomial num, Polynomial den);
  /// The static gain k.
  explicit TransferFunction(double k)
      : num_(Polynomial::constant(k)), den_(Polynomial::constant(1.0)) {}

  /// Parses "(100s+1)/(s+100)", "2/(s^2+s+0.01)", "5e7/(s^5+691.7s^4+...)", "5",
  /// "10*(s+1)/(s*(s+2))". Grammar: sums, products (explicit '*' or juxtaposition),
  /// quotients, unary minus, parentheses, non-negative integer powers '^', numbers
  /// (with exponents) and the variable 's'. Throws TfParseError naming the column.
  static TransferFunction parse(std::string_view text);

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }

  /// G(s) at complex s (evalfr).
  std::complex<double> operator()(std::complex<double> s) const { return num_(s) / den_(s); }
  /// G(jω).
  /// G(jω): both polynomials by real Horner (Polynomial::at_jw) and Smith's complex division
  /// (R. L. Smith, CACM 5(8), 1962), which avoids overflow in |d|² and the cost of the
  /// fully general C99 division. Non-finite at a pole on the axis.
  std::complex<double> freqresp(double omega) const;

  std::vector<std::complex<double>> poles() const { return den_.roots(); }
  std::vector<std::complex<double>> zeros() const { return num_.roots(); }
  /// G(0): +-inf for a pole at the origin with non-zero numerator, NaN for 0/0.
  double dcgain() const;
  /// deg num <= deg den.
  bool is_proper() const { return num_.degree() <= den_.degree(); }
  bool is_strictly_proper() const { return num_.degree() < den_.degree(); }
  /// Throws std::invalid_argument "CONTEXT G is improper (numerator degree n > denominator
  /// degree d)" unless is_proper(); `context` names the caller and the system ("ss: the
  /// transfer function").
  void check_proper(std::string_view context) const;
  /// Relative degree deg den - deg num.
  int relative_degree() const { return den_.degree() - num_.degree(); }
  /// Same G with a monic denominator.
  TransferFunction normalized() const;

  friend TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator+(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator-(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator-(const TransferFunction& a);
  friend TransferFunction operator/(const TransferFunction& a, const TransferFunction& b);

  /// "(num)/(den)" with %.6g coefficients, or just "num" when den = 1; parse() reads it back.
  std::string to_string() const;

 private:
  Polynomial num_;
  Polynomial den_;
};

/// Thrown by TransferFunction::parse: the message quotes the text and names the
/// 1-based column of the offending character.
class TfParseError : public std::invalid_argument {
 public:
  TfParseError(const std::string& message, std::size_t column)
      : std::invalid_argument(message), column_(column) {}
  std::size_t column() const { return column_; }

 private:
  std::size_t column_;
};

/// sys2 * sys1 (signal passes sys1 first), as python-control's series.
TransferFunction series(const TransferFunction& sys1, const TransferFunction& sys2);
TransferFunction parallel(const TransferFunction& sys1, const TransferFunction& sys2);
/// Closed loop sys1 / (1 - sign * sys1 * sys2); sign = -1 is negative feedback
/// (python-control's convention). Built on polynomials, without cancellation.
TransferFunction feedback(const TransferFunction& sys1,
                          const TransferFunction& sys2 = TransferFunction(1.0), int sign = -1);
/// Cancels pole/zero pairs closer than tol * max(1, |p|) (MATLAB minreal's default tol is
/// sqrt(eps)); the high-frequency gain num.leading/den.leading is kept.
TransferFunction minreal(const TransferFunction& sys, double tol = 1.4901161193847656e-08);

}  // namespace hevctl::lti
