// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Performance measures of a closed-loop run: the integral error indices of the paper's
// Tables 4–6 (IAE, ISE) and ITAE, control effort and throttle travel, and the time-domain
// characteristics of Table 5 (overshoot OS, rise time RT, settling time ST) plus the
// steady-state error E_ss, for the speed error e = v_ref − v.

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/sim/trajectory.h"

namespace hevctl::sim {

/// Integrals over a run [t0, t1], SI units.
struct IntegralMetrics {
  double iae = 0.0;              ///< ∫|e| dt, m
  double ise = 0.0;              ///< ∫e² dt, m²/s
  double itae = 0.0;             ///< ∫(t − t0)|e| dt, m s
  double effort_abs = 0.0;       ///< ∫|e_a| dt, V s
  double effort_sq = 0.0;        ///< ∫e_a² dt, V² s
  double throttle_travel = 0.0;  ///< ∫|dθ/dt| dt, rad (total variation of θ)
};

/// The integrals of IntegralMetrics as quadrature states q (kSize of them, starting at 0),
/// appended by the closed loop to its state vector and integrated with the plant, so that
/// they are as accurate as the integration itself rather than a quadrature of the log:
///   q̇ = (|e|, e², (t − t0)|e|, |e_a|, e_a², |dθ/dt|).
/// The |·| integrands are continuous but have kinks where their argument crosses zero: the
/// quadrature states stay C¹, and CVODE's error test sees the kink as a locally larger error
/// (a rejected step or a lower order near each crossing), not as a failure. Their tolerance:
/// they grow to O(10) for the paper's scenario, so rtol governs; no special atol is needed.
/// Pass q = the kSize states at the end of the run to metrics().
struct MetricQuadrature {
  static constexpr int kSize = 6;
  enum Index : int { kIae = 0, kIse, kItae, kEffortAbs, kEffortSq, kThrottleTravel };

  /// dq/dt into dq[0..kSize): t_since_start = t − t0 (s), speed_error e = v_ref − v (m/s),
  /// armature voltage e_a (V), throttle rate dθ/dt (rad/s). Allocates nothing.
  static void derivatives(double t_since_start, double speed_error, double e_a, double theta_rate,
                          double* dq) noexcept {
    const double abs_e = std::abs(speed_error);
    dq[kIae] = abs_e;
    dq[kIse] = speed_error * speed_error;
    dq[kItae] = t_since_start * abs_e;
    dq[kEffortAbs] = std::abs(e_a);
    dq[kEffortSq] = e_a * e_a;
    dq[kThrottleTravel] = std::abs(theta_rate);
  }
  /// The integrals from the quadrature states q[0..kSize).
  static IntegralMetrics metrics(const double* q) noexcept;
};

/// The same integrals from a log, over its whole span [t_0, t_{N−1}]: exact integrals of the
/// piecewise-linear interpolant of e (with its zero crossings inside an interval found
/// exactly), e_a held constant from each sample to the next (zero-order hold, so
/// Σ e_a,k² Δt_k is exact for a sampled controller logged at its sample instants), and the
/// throttle travel as Σ |θ_{k+1} − θ_k| (a lower bound of ∫|dθ/dt|, exact when θ is monotone
/// between samples). O(Δt²) for smooth e: a cross-check of the quadrature states, not a
/// substitute. Throws std::invalid_argument when the columns differ in length or t is not
/// increasing.
IntegralMetrics integral_metrics(const Trajectory& trajectory);

/// The span of one step of the output: from t_start (where the step or ramp of the
/// reference begins) to t_end (where the reference next changes), from y_initial to
/// y_final.
struct StepWindow {
  double t_start = 0.0;
  double t_end = std::numeric_limits<double>::infinity();
  double y_initial = 0.0;
  double y_final = 0.0;
};

/// The window of the run's first speed step, given the reference, the start time t0 and
/// the initial speed y0:
/// - standing (or any off-reference) start, y0 ≠ r(t0): the step from y0 to r(t0) at t0,
///   until the reference's first breakpoint (0–6 s, 0 → 20 m/s for the paper's profile);
///   the reference must be flat there;
/// - start on the reference: the first ramp or step of the reference, from its first
///   breakpoint to the end of the hold that follows (6–12 s, 20 → 32 m/s for the paper's).
/// The paper does not say which of these its Table 5 measured (OS 34.83 %, RT 0.47 s,
/// ST 1.69 s); a 0.47 s rise time cannot come from the 2-s ramp, which suggests the first.
/// Throws std::invalid_argument for a sine reference, or a reference that never changes
/// when y0 = r(t0).
StepWindow first_step_window(const ReferenceProfile& reference, double t0, double y0);

enum class StepMetricsStatus {
  kOk,
  kNoData,      ///< fewer than two samples inside the window
  kZeroStep,    ///< y_final = y_initial: percentages undefined
  kNotRisen,    ///< the output never reached rise_high of the step: rise time NaN
  kNotSettled,  ///< still outside the settling band at the window's end: settling time NaN
};
inline constexpr core::NameTable<StepMetricsStatus, 5> kStepMetricsStatusNames = {{
    {StepMetricsStatus::kOk, "ok"},
    {StepMetricsStatus::kNoData, "no_data"},
    {StepMetricsStatus::kZeroStep, "zero_step"},
    {StepMetricsStatus::kNotRisen, "not_risen"},
    {StepMetricsStatus::kNotSettled, "not_settled"},
}};
std::string_view to_string(StepMetricsStatus status);

/// Step characteristics with MATLAB's stepinfo(y, t, yfinal, yinit) definitions, measured
/// inside the window on a log linearly interpolated between samples (Δ = y_final − y_initial):
/// - overshoot_pct: 100 max(0, max sgn(Δ)(y − y_final)) / |Δ|; peak and peak_time: the
///   extreme value of sgn(Δ) y and when;
/// - rise_time: from the first crossing of y_initial + rise_low Δ to the first crossing of
///   y_initial + rise_high Δ (s);
/// - settling_time: from t_start to the last exit from |y − y_final| <= threshold |Δ|
///   (0 if the output never leaves it);
/// - steady_state_error: y_final − y(t_end) (the error left when the reference next moves).
struct StepMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double overshoot_pct = kNaN;
  double rise_time = kNaN;
  double settling_time = kNaN;
  double peak = kNaN;
  double peak_time = kNaN;
  double steady_state_error = kNaN;
  StepWindow window;
  StepMetricsStatus status = StepMetricsStatus::kOk;
  std::string message;
};

/// step_metrics()' thresholds: MATLAB stepinfo's, as lti::step_info() takes them.
using StepMetricsOptions = lti::StepThresholds;

/// Throws std::invalid_argument when t and y differ in size, t is not increasing, the window
/// has t_end <= t_start or non-finite levels, or the options are outside (0, 1) with
/// rise_low < rise_high. An infinite t_end means the end of the log.
StepMetrics step_metrics(std::span<const double> t, std::span<const double> y,
                         const StepWindow& window, const StepMetricsOptions& options = {});
/// Of the speed column v of a trajectory.
StepMetrics step_metrics(const Trajectory& trajectory, const StepWindow& window,
                         const StepMetricsOptions& options = {});

}  // namespace hevctl::sim
