// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "hevctl/lti/polynomial.h"

namespace hevctl::robust {

/// An interval polynomial P(s) = Σ a_i s^i with α_i ≤ a_i ≤ β_i, each coefficient varying
/// independently of the others (the paper's eq 57). Bounds are stored highest power first, as
/// lti::Polynomial and the paper write them: lower()[0] is α_n.
///
/// The degree is invariant over the family: the leading interval [α_n, β_n] must exclude 0
/// (otherwise some member drops degree and Kharitonov's theorem does not apply).
class IntervalPolynomial {
 public:
  /// From the lower and upper bounds, highest power first, of equal length ≥ 1. Throws
  /// std::invalid_argument, naming the coefficient and the values, when the lengths differ or
  /// are zero, a bound is NaN or infinite, α_i > β_i, or the leading interval contains 0
  /// ("degree drop").
  IntervalPolynomial(std::vector<double> lower, std::vector<double> upper);
  /// The degenerate family {p} (α = β = p's coefficients). Throws for the zero polynomial.
  static IntervalPolynomial point(const lti::Polynomial& p);

  int degree() const { return static_cast<int>(lower_.size()) - 1; }
  /// α_n ... α_0 and β_n ... β_0.
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /// α_i and β_i of s^power (0 outside 0..degree()).
  double lower_coefficient(int power) const;
  double upper_coefficient(int power) const;
  /// True when the leading interval is positive (otherwise it is negative).
  bool leading_positive() const { return lower_.front() > 0.0; }

  /// The member with a_i = α_i + t_i (β_i − α_i); t highest power first, t_i ∈ [0, 1]. Throws
  /// std::invalid_argument when t has the wrong size or leaves [0, 1].
  lti::Polynomial member(const std::vector<double>& t) const;
  /// True when every coefficient of p (padded to this degree) lies in its interval.
  bool contains(const lti::Polynomial& p) const;
  /// −P: intervals [−β_i, −α_i].
  IntervalPolynomial negated() const;

 private:
  std::vector<double> lower_;
  std::vector<double> upper_;
};

/// Which bound each power takes in Kharitonov's four polynomials (eq 58): with i the power,
///   p1: α0 α1 β2 β3 α4 α5 …   (i mod 4 ∈ {0,1} → α, {2,3} → β)
///   p2: β0 α1 α2 β3 β4 α5 …   ({0,3} → β)
///   p3: α0 β1 β2 α3 α4 β5 …   ({1,2} → β)
///   p4: β0 β1 α2 α3 β4 β5 …   ({0,1} → β)
/// For a positive leading interval, p1 = E_min + O_min, p2 = E_max + O_min, p3 = E_min + O_max,
/// p4 = E_max + O_max, where E(jω) (even part) and O(jω)/(jω) (odd part) of every member lie
/// between the E_min/E_max, O_min/O_max of these polynomials for all ω ≥ 0.
/// kharitonov_uses_upper(k, power) is true when p_{k+1} takes β at that power (k = 0..3).
bool kharitonov_uses_upper(int k, int power);

/// The four Kharitonov polynomials p1..p4 of eq (58), highest power first. For a negative
/// leading interval they are −(the Kharitonov polynomials of −P): still members of P, and
/// Hurwitz exactly when those of −P are.
std::array<lti::Polynomial, 4> kharitonov_polynomials(const IntervalPolynomial& p);

/// Kharitonov's verdict on an interval polynomial.
struct KharitonovAnalysis {
  std::array<lti::Polynomial, 4> polynomials;  ///< p1..p4 (eq 58)
  std::array<bool, 4> hurwitz{};               ///< exact Routh test of each (lti::is_hurwitz)
  /// Every member of P is Hurwitz (all four Kharitonov polynomials are): Kharitonov 1978,
  /// "Asymptotic stability of an equilibrium position of a family of systems of linear
  /// differential equations", Differ. Uravn. 14, 2086–2088; the paper's ref [23].
  bool robustly_stable = false;
};

/// Kharitonov's theorem: the four polynomials of eq (58) and their Routh tests. Degree 0
/// families are robustly stable (a constant that excludes 0 has no roots).
KharitonovAnalysis kharitonov_analysis(const IntervalPolynomial& p);

/// "p1".."p4" for index 0..3.
std::string_view kharitonov_name(int k);

}  // namespace hevctl::robust
