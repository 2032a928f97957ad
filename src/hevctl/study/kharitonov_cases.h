// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hevctl/lti/transfer_function.h"
#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/interval_polynomial.h"
#include "hevctl/robust/lambda_margin.h"

namespace hevctl::study {

/// The interval plant of eq (61), from data/paper.toml [interval_plant] (printed "[655.764]" and
/// "[5.5 · 200]" read as [655, 764] and [5.5, 200]).
robust::IntervalPlant paper_interval_plant();

/// The λ values and margin the paper prints after eq (66) (case 2) or eq (67) (case 3).
struct PaperLambda {
  double r1 = 0, r2 = 0, r3 = 0, r4 = 0;
  double q1 = 0, q2 = 0, q3 = 0, q4 = 0;
  double lambda1 = 0, lambda2 = 0, lambda3 = 0;
  double margin = 0;
};

/// The twelve numbers of eqs (59)-(60) in one list, for robust::LambdaMargin and PaperLambda
/// alike (the same member names): `key` names the number in JSON and in data/paper.toml (where
/// the margin is "stability_margin"), `row` in hevctl kharitonov's table.
template <typename T>
struct LambdaField {
  const char* key;
  const char* row;
  double T::*value;
};

template <typename T>
constexpr std::array<LambdaField<T>, 12> lambda_fields() {
  return {{{"r1", "lambda_r1", &T::r1},
           {"r2", "lambda_r2", &T::r2},
           {"r3", "lambda_r3", &T::r3},
           {"r4", "lambda_r4", &T::r4},
           {"q1", "lambda_q1", &T::q1},
           {"q2", "lambda_q2", &T::q2},
           {"q3", "lambda_q3", &T::q3},
           {"q4", "lambda_q4", &T::q4},
           {"lambda1", "lambda_1", &T::lambda1},
           {"lambda2", "lambda_2", &T::lambda2},
           {"lambda3", "lambda_3", &T::lambda3},
           {"margin", "margin", &T::margin}}};
}

/// One of the paper's Kharitonov cases (Sec. 5.3): the characteristic interval polynomial AS
/// PRINTED, our analysis of it, and the same loop recomputed from eq (61).
struct KharitonovCase {
  int number = 0;        ///< 1, 2, 3
  std::string equation;  ///< "63", "65", "67"
  double gain = 0.0;     ///< the proportional controller C = K of the case
  /// The characteristic interval polynomial as printed (eqs 63, 65, 67).
  robust::IntervalPolynomial characteristic;
  robust::KharitonovAnalysis kharitonov;    ///< on `characteristic`
  robust::LambdaMargin printed;             ///< eqs (59)-(60) with the printed λr3,4 (÷ 2α4)
  robust::LambdaMargin corrected;           ///< with λr3,4 ÷ 2β4 (the E_max zeros)
  bool paper_robustly_stable = false;       ///< the paper's verdict
  std::optional<PaperLambda> paper_lambda;  ///< cases 2 and 3
  /// closed_loop_interval(eq 61, gain): D + K N with the open-loop constant [5.5, 200] included.
  robust::IntervalPolynomial from_plant;
  bool from_plant_robustly_stable = false;
  /// The printed constant-term interval is K·N only (eq 63 omits the open-loop constant that
  /// eqs 65 and 67 add), to 1e-9 relative.
  bool constant_term_omits_open_loop = false;
  /// The paper's note (data/paper.toml) plus ours on the constant term.
  std::string note;
};

/// Case 1 (eq 63, C = 1), 2 (eq 65, C = 1e-4) or 3 (eq 67, C = 6.82e-5). Throws
/// std::invalid_argument naming the number otherwise.
KharitonovCase kharitonov_case(int number);

/// Cases 1, 2, 3.
std::vector<KharitonovCase> kharitonov_cases();

/// A controller's verdict on the paper's interval plant (eq 61) by the generalized Kharitonov
/// theorem (robust::generalized_kharitonov: 16 vertices, 32 segments); for the reduced
/// controllers (`hevctl reduce`) and for comparison with the physical-box search
/// (`hevctl montecarlo --worst-case`): the coefficient box over-bounds the physical one, so a
/// "not robust" verdict with a stable physical worst case means Kharitonov was conservative.
struct IntervalPlantVerdict {
  bool vertices_stable = false;
  bool robustly_stable = false;
  std::string method;  ///< what was tested, one line
};
/// Throws std::invalid_argument for an improper controller or one whose loop changes degree
/// over the family.
IntervalPlantVerdict verdict_on_paper_interval_plant(const lti::TransferFunction& controller);

}  // namespace hevctl::study
