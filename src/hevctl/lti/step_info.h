// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"

namespace hevctl::lti {

enum class StepStatus {
  kOk,
  kUnstable,        ///< a pole with Re >= 0 (other than a non-excited one): no final value
  kNotSettled,      ///< the response did not enter the settling band within the horizon
  kZeroFinalValue,  ///< dcgain is 0: percentages are undefined
  kSolverFailure,   ///< a crossing or extremum refinement did not converge; message says which
};

/// The one name table of StepStatus (snake_case, as every status hevctl writes).
inline constexpr core::NameTable<StepStatus, 5> kStepStatusNames = {{
    {StepStatus::kOk, "ok"},
    {StepStatus::kUnstable, "unstable"},
    {StepStatus::kNotSettled, "not_settled"},
    {StepStatus::kZeroFinalValue, "zero_final_value"},
    {StepStatus::kSolverFailure, "solver_failure"},
}};

/// "ok", "unstable", "not_settled", "zero_final_value", "solver_failure".
constexpr std::string_view to_string(StepStatus status) {
  return core::name_of(kStepStatusNames, status);
}

/// Step-response characteristics of a SISO system from rest, with MATLAB's stepinfo
/// definitions (yinit = 0, yfinal = dcgain):
/// - rise_time: time from 10 % to 90 % of yfinal (first crossings);
/// - settling_time: first time after which |y(t) - yfinal| <= 2 % of |yfinal| for good;
/// - settling_min / settling_max: min / max of y after the rise (from the 90 % crossing on);
/// - overshoot: 100 max(0, max z - 1) and undershoot: 100 max(0, -min z), on the response
///   normalized by its final value, z = y / yfinal (so the sign of yfinal is taken out: for
///   yfinal > 0 overshoot is 100 (max y - yfinal)/yfinal). A non-minimum-phase dip below zero
///   is undershoot, never overshoot, however deep;
/// - peak: max |y|, attained at peak_time (+inf when the supremum is the final value,
///   approached only as t → ∞).
/// Unlike sample-based stepinfo, every crossing and the peak are refined on the exact
/// response (step_value) — crossings by TOMS 748 (Boost.Math toms748_solve) to 1e-13 relative,
/// an extremum by a root of dy/dt the same way, or by Brent's method (brent_find_minima, to
/// ~3e-8 relative in t) where dy/dt does not change sign — so the result does not depend on
/// the sampling grid. Non-ok status: all fields NaN except those still meaningful, message
/// says why.
struct StepInfo {
  double rise_time = 0.0;
  double settling_time = 0.0;
  double settling_min = 0.0;
  double settling_max = 0.0;
  double overshoot = 0.0;
  double undershoot = 0.0;
  double peak = 0.0;
  double peak_time = 0.0;
  double final_value = 0.0;
  StepStatus status = StepStatus::kOk;
  std::string message;
};

/// The thresholds of MATLAB's stepinfo (SettlingTimeThreshold, RiseTimeLimits = [rise_low,
/// rise_high]), fractions of the step: those of step_info() here and of sim::step_metrics() on
/// a simulated log.
struct StepThresholds {
  double settling_threshold = 0.02;
  double rise_low = 0.1;
  double rise_high = 0.9;
};

/// step_info()'s options: the thresholds, and how far and how hard to look.
struct StepInfoOptions : StepThresholds {
  /// Horizon; <= 0 uses default_horizon (extended until the response settles).
  double tfinal = 0.0;
  /// Evaluations each refinement may make (>= 1); one that does not converge within them
  /// gives StepStatus::kSolverFailure. Each evaluation is a matrix exponential.
  int max_iterations = 100;
};

StepInfo step_info(const StateSpace& sys, const StepInfoOptions& options = {});
StepInfo step_info(const TransferFunction& sys, const StepInfoOptions& options = {});

}  // namespace hevctl::lti
