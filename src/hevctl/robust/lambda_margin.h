// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/robust/interval_polynomial.h"

namespace hevctl::robust {

/// Which formula for λr3,4 the fifth-order condition uses.
enum class LambdaFormula {
  /// As printed after eq (59): λr3,4 = [α2 ± √(α2² − 4β0β4)] / (2α4). The paper's numbers
  /// (after eqs 66 and 67) follow this formula.
  kPrinted,
  /// The zeros (in ω²) of the even part E_max(ω) = β0 − α2 ω² + β4 ω⁴ of p2/p4, as the
  /// Hermite–Biehler interlacing argument requires: λr3,4 = [α2 ± √(α2² − 4β0β4)] / (2β4).
  kCorrected,
};
inline constexpr core::NameTable<LambdaFormula, 2> kLambdaFormulaNames = {{
    {LambdaFormula::kPrinted, "printed"},
    {LambdaFormula::kCorrected, "corrected"},
}};
std::string_view to_string(LambdaFormula formula);

/// Outcome of the fifth-order test.
enum class LambdaStatus {
  kConditionHolds,  ///< all eight λ real and (59) holds: every λ_k > 0
  kConditionFails,  ///< all eight λ real, (59) fails: some λ_k ≤ 0
  kComplexRoots,    ///< a discriminant is negative: the λ it defines (and the λ_k using it) are
                    ///< NaN; (59) cannot hold (a Kharitonov polynomial's even or odd part has
                    ///< non-real zeros, so it is not Hurwitz)
  kNonPositiveCoefficient,  ///< some α_i ≤ 0 (after normalizing the leading sign): no member
                            ///< is Hurwitz-certified by (59); the λ are still computed
};
inline constexpr core::NameTable<LambdaStatus, 4> kLambdaStatusNames = {{
    {LambdaStatus::kConditionHolds, "condition_holds"},
    {LambdaStatus::kConditionFails, "condition_fails"},
    {LambdaStatus::kComplexRoots, "complex_roots"},
    {LambdaStatus::kNonPositiveCoefficient, "non_positive_coefficient"},
}};
/// "condition_holds", "condition_fails", "complex_roots", "non_positive_coefficient".
std::string_view to_string(LambdaStatus status);

/// The paper's fifth-order robust-stability condition (59) and stability margin (60), for an
/// interval polynomial of degree 5 (a negative leading interval is first negated), with the
/// coefficient bounds α_i ≤ a_i ≤ β_i of s^i:
///
///   λr1,2 = [β2 ± √(β2² − 4α0α4)] / (2α4)     zeros in x = ω² of E_min = α0 − β2 x + α4 x²
///   λr3,4 = [α2 ± √(α2² − 4β0β4)] / (2α4 or 2β4, see LambdaFormula)   (E_max = β0 − α2 x + β4 x²)
///   λq1,2 = [β3 ± √(β3² − 4α1α5)] / (2α5)     zeros of O_min = α1 − β3 x + α5 x²
///   λq3,4 = [α3 ± √(α3² − 4β1β5)] / (2β5)     zeros of O_max = β1 − α3 x + β5 x²
///   (59)  λq3 > λr1,  λr3 > max(λq2, λq4),  min(λq2, λq4) > max(λr2, λr4)
///   (60)  margin = min(λ1, λ2, λ3),  λ1 = λq3 − λr1,  λ2 = λr3 − max(λq2, λq4),
///                                     λ3 = min(λq2, λq4) − max(λr2, λr4)
///
/// All λ are squared frequencies (rad²/s²). With kCorrected, (59) is the interlacing of the
/// zeros of the Kharitonov even and odd parts (Hermite–Biehler) and, for positive coefficient
/// intervals, is equivalent to Kharitonov's theorem. The "−" roots are evaluated in the
/// cancellation-free form 2c / (b + √D) / (2d), algebraically identical to the printed formula.
/// Throws std::invalid_argument unless p has degree 5.
struct LambdaMargin {
  LambdaFormula formula = LambdaFormula::kPrinted;
  double r1 = 0, r2 = 0, r3 = 0, r4 = 0;         ///< λr1..4 (rad²/s²); NaN when not real
  double q1 = 0, q2 = 0, q3 = 0, q4 = 0;         ///< λq1..4 (rad²/s²); NaN when not real
  double lambda1 = 0, lambda2 = 0, lambda3 = 0;  ///< eq (60); NaN when an operand is NaN
  double margin = 0;                             ///< eq (60): min(λ1, λ2, λ3); NaN likewise
  LambdaStatus status = LambdaStatus::kConditionFails;
  /// (59) holds (status == kConditionHolds).
  bool condition_holds() const { return status == LambdaStatus::kConditionHolds; }
};

LambdaMargin fifth_order_lambda_margin(const IntervalPolynomial& p, LambdaFormula formula);

}  // namespace hevctl::robust
