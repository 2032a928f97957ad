// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/lambda_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace hevctl::robust {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The two numbers [b ± √(b² − 4ac)] / (2d), "+" first; NaN when b² − 4ac < 0. The root that
// suffers cancellation is computed as 2ac / (d (b ± √D)), which is the same number exactly.
std::pair<double, double> printed_roots(double b, double a, double c, double d) {
  const double disc = b * b - 4.0 * a * c;
  if (!(disc >= 0.0)) return {kNaN, kNaN};
  const double sq = std::sqrt(disc);
  if (b >= 0.0) {
    const double big = b + sq;
    const double plus = big / (2.0 * d);
    const double minus = big == 0.0 ? 0.0 : 2.0 * a * c / (d * big);
    return {plus, minus};
  }
  const double big = b - sq;
  const double minus = big / (2.0 * d);
  const double plus = 2.0 * a * c / (d * big);
  return {plus, minus};
}

// NaN-propagating min/max (std::min/max would silently drop a NaN operand).
double nan_min(double x, double y) {
  return std::isnan(x) || std::isnan(y) ? kNaN : std::min(x, y);
}
double nan_max(double x, double y) {
  return std::isnan(x) || std::isnan(y) ? kNaN : std::max(x, y);
}

}  // namespace

std::string_view to_string(LambdaFormula formula) {
  return core::name_of(kLambdaFormulaNames, formula);
}

std::string_view to_string(LambdaStatus status) {
  return core::name_of(kLambdaStatusNames, status);
}

LambdaMargin fifth_order_lambda_margin(const IntervalPolynomial& p_in, LambdaFormula formula) {
  if (p_in.degree() != 5) {
    throw std::invalid_argument(
        "fifth-order lambda margin (eqs 59-60): needs a degree-5 interval "
        "polynomial, got degree " +
        std::to_string(p_in.degree()));
  }
  const IntervalPolynomial p = p_in.leading_positive() ? p_in : p_in.negated();
  auto al = [&](int i) { return p.lower_coefficient(i); };
  auto be = [&](int i) { return p.upper_coefficient(i); };
  LambdaMargin m;
  m.formula = formula;
  // E_min = α0 − β2 x + α4 x²: roots [β2 ± √(β2² − 4 α0 α4)] / (2 α4).
  std::tie(m.r1, m.r2) = printed_roots(be(2), al(0), al(4), al(4));
  // E_max = β0 − α2 x + β4 x²; the paper prints the divisor 2 α4.
  const double r34_divisor = formula == LambdaFormula::kPrinted ? al(4) : be(4);
  std::tie(m.r3, m.r4) = printed_roots(al(2), be(0), be(4), r34_divisor);
  // O_min = α1 − β3 x + α5 x², O_max = β1 − α3 x + β5 x².
  std::tie(m.q1, m.q2) = printed_roots(be(3), al(1), al(5), al(5));
  std::tie(m.q3, m.q4) = printed_roots(al(3), be(1), be(5), be(5));

  m.lambda1 = m.q3 - m.r1;
  m.lambda2 = m.r3 - nan_max(m.q2, m.q4);
  m.lambda3 = nan_min(m.q2, m.q4) - nan_max(m.r2, m.r4);
  m.margin = nan_min(nan_min(m.lambda1, m.lambda2), m.lambda3);

  bool positive = true;
  for (int i = 0; i <= 5; ++i) positive = positive && al(i) > 0.0;
  const bool real = !std::isnan(m.margin);
  if (!positive) {
    m.status = LambdaStatus::kNonPositiveCoefficient;
  } else if (!real) {
    m.status = LambdaStatus::kComplexRoots;
  } else {
    m.status = m.margin > 0.0 ? LambdaStatus::kConditionHolds : LambdaStatus::kConditionFails;
  }
  return m;
}

}  // namespace hevctl::robust
