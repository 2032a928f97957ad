// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study of `hevctl reduce` (docs/reduction.md): a controller reduced by one of three
// methods, the reduced and the full controller each verified in the closed loop with a plant,
// the reduced one on the paper's interval plant (eq 61), and, for eq (56) reduced by the Routh
// table, the paper Appendix's arrays and controllers beside ours.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/study/kharitonov_cases.h"

namespace hevctl::study {

enum class ReductionMethod {
  kRouth,            ///< Routh table (Krishnamurthy & Seshadri 1978), the paper's Appendix
  kHuttonFriedland,  ///< Routh approximation (Hutton & Friedland 1975), alpha-beta expansion
  kBalanced,         ///< balanced truncation (SLICOT AB09AD, stable part; unstable part kept)
};
inline constexpr core::NameTable<ReductionMethod, 3> kReductionMethodNames = {{
    {ReductionMethod::kRouth, "routh"},
    {ReductionMethod::kHuttonFriedland, "hutton-friedland"},
    {ReductionMethod::kBalanced, "balanced"},
}};

/// "routh" | "hutton-friedland" | "balanced" (kReductionMethodNames).
std::string_view to_string(ReductionMethod method);
/// Inverse of to_string; std::invalid_argument "unknown reduction method 'X'; valid names: ...".
ReductionMethod reduction_method_from_string(std::string_view text);
/// One line naming the method and its source, for a summary.
std::string_view reduction_method_title(ReductionMethod method);

/// What to reduce and the loop to verify it in. The specs are kept for the record only.
struct ReductionQuery {
  std::string controller_spec;
  std::string plant_spec;
  lti::TransferFunction controller;  ///< of order n >= 1
  lti::TransferFunction plant;
  ReductionMethod method = ReductionMethod::kRouth;
  int order = 0;  ///< 0 <= order < n
  /// The controller is the paper's eq (56): with the Routh table, the Appendix is compared.
  bool paper_controller = false;
};

/// The paper Appendix's printed Routh arrays of eq (56) and its reduced controller of the order
/// asked (data/paper.toml).
struct PaperAppendix {
  std::vector<std::vector<double>> numerator_rows;
  std::vector<std::vector<double>> denominator_rows;
  std::optional<lti::TransferFunction> reduced;  ///< C_hinf_r0 .. r2 (orders 0-2 only)
  double reduced_gain = 0.0;
};

struct ReductionStudy {
  ReductionQuery query;
  int controller_order = 0;
  lti::TransferFunction reduced;  ///< C_r(s): routh as read off the arrays; others normalized
  /// The reduced controller's state space: the method's own (balanced truncation,
  /// "as-synthesized") or lti::balanced_realization of `reduced` ("balanced"); `form` says which.
  lti::StateSpace realization;
  std::string form = "balanced";
  /// The method's own working, one of them set (the method's).
  std::optional<lti::RouthReduction> routh;
  std::optional<lti::HuttonFriedlandReduction> hutton_friedland;
  std::optional<lti::BalancedTruncation> balanced;
  lti::LoopAnalysis loop;              ///< unity feedback of C_r P
  lti::LoopAnalysis full_loop;         ///< unity feedback of C P
  IntervalPlantVerdict kharitonov;     ///< C_r on eq (61)'s interval plant
  std::optional<PaperAppendix> paper;  ///< eq (56) by the Routh table only
};

/// Reduces and verifies. Throws std::invalid_argument for an order outside [0, n) (quoting
/// it) and what the reductions and the loop analyses throw for an ill-posed loop.
ReductionStudy reduction_study(const ReductionQuery& query);

}  // namespace hevctl::study
