// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <functional>
#include <span>
#include <string>

#include "hevctl/control/controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/core/name_table.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/trim.h"
#include "hevctl/sim/metrics.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/sim/trajectory.h"

namespace hevctl::sim {

/// How the run starts: at the trim point of the reference's initial speed and the initial
/// grade (fails with kInfeasibleStart when no trim exists), or from rest with the throttle at
/// its closed stop and every state zero.
enum class StartMode { kSteady, kStanding };
inline constexpr core::NameTable<StartMode, 2> kStartModeNames = {{
    {StartMode::kSteady, "steady"},
    {StartMode::kStanding, "standing"},
}};
std::string_view to_string(StartMode mode);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
StartMode start_mode_from_string(std::string_view name);

/// A friction brake and a standstill hold, which the paper's model does not have (its only
/// deceleration is the closed throttle's engine drag and the road load). Sampled loop only.
///
/// The brake force is a Coulomb friction of capacity F_b = m a_b u_b, u_b ∈ [0, 1], regularized
/// as a saturated stiff damper: with a_0 = dV/dt of the plant without the brake,
///
///   dV/dt = a_0 − a_f,   a_f = clamp(a_0 + V/τ_s, −a_b u_b, a_b u_b).
///
/// While the capacity suffices, a_f cancels a_0 and the speed decays as dV/dt = −V/τ_s, so a
/// stopped car stays stopped on any grade the brake can hold; otherwise a_f = ±a_b u_b opposes
/// the motion (kinetic friction). a_f is continuous in (V, a_0), so an error-controlled step
/// sees kinks, not jumps (Karnopp's stick/slip logic without its switching; the stiff damper's
/// rate 1/τ_s = 20 s⁻¹ is slow next to the throttle's modes).
///
/// Who commands it (every sample):
/// - the standstill hold: when v_ref(t_k) = 0 and |V| < hold_speed, u_b = 1 and the throttle is
///   closed (θ_ref = 0 to the inner loop in the cascade, e_a = 0 in the single loop); the speed
///   law is not updated. When v_ref rises above 0 the law is reset as for a standing start
///   (states zero) and drives off;
/// - in the cascade, the speed law's output below the closed throttle: the law's lower limit
///   becomes −demand_span, the inner loop tracks max(θ_ref, 0), and u_b = min(1, −θ_ref/span).
///   The trajectory's theta_ref column holds the law's output, so a negative value is the brake
///   demand (−span during a hold).
struct BrakeOptions {
  bool enabled = false;
  double max_deceleration = 8.0;                ///< a_b, m/s²: the full brake force is m a_b
  double hold_speed = 0.5;                      ///< m/s
  double stiction_time = 0.05;                  ///< τ_s, s
  double demand_span = 1.57079632679489661923;  ///< rad: θ_ref = −span is the full brake
};

/// Throws std::invalid_argument naming the field and its value unless every BrakeOptions
/// number is finite and positive.
void validate(const BrakeOptions& brake);

/// a_f of BrakeOptions for the plant's acceleration a_0 = dV/dt without the brake, the speed v
/// and the commanded deceleration capacity a_cmd = a_b u_b (m/s²).
inline double brake_deceleration(double a0, double v, double a_cmd, double stiction_time) {
  const double a = a0 + v / stiction_time;
  return a > a_cmd ? a_cmd : (a < -a_cmd ? -a_cmd : a);
}

/// How the laws run (ClosedLoopOptions::realization): sampled — every law updated every
/// sample period h, e_a held (zero-order hold) in between; continuous — every law realized in
/// continuous time (control::ContinuousLaw: PID and LTI controllers) and integrated with the
/// plant, the sample period setting only the log grid.
enum class LoopRealization { kSampled, kContinuous };
inline constexpr core::NameTable<LoopRealization, 2> kLoopRealizationNames = {{
    {LoopRealization::kSampled, "sampled"},
    {LoopRealization::kContinuous, "continuous"},
}};
std::string_view to_string(LoopRealization realization);

/// The sampled-data cascade of the paper's Fig. 3. Every `sample_period` h, at t_k = k h:
/// the outer controller maps the speed error to θ_ref (its own limits, [0, π/2] for the paper's
/// PID), the inner PI maps θ_ref − θ to the armature voltage e_a (±supply), and e_a is held
/// (zero-order hold) while the plant, the metric quadratures (sim::MetricQuadrature) and the
/// travelled distance are integrated to t_{k+1}. The road grade acts continuously inside the
/// right-hand side (by time or by distance). With no outer controller the reference profile
/// is θ_ref itself (the throttle-tracking experiment of Fig. 7), the integral metrics are on θ
/// and the trajectory's v_ref column is 0.
struct ClosedLoopOptions {
  /// Which realization simulate() runs (LoopRealization).
  LoopRealization realization = LoopRealization::kSampled;
  double sample_period = 1e-3;  ///< s
  double t_final = 20.0;        ///< s; the paper's horizon, [drive_profile] duration (tested)
  StartMode start = StartMode::kSteady;
  IntegratorOptions integrator{};
  RestartPolicy restart = RestartPolicy::kOnInputChange;
  /// Trajectory rows are logged every `log_every` samples (1 = every sample).
  int log_every = 10;
  /// The continuous realization with Dormand–Prince or CVODE: locate the switches of the laws
  /// and the plant (saturations, clamping, the stops' contact and release, θ = 0) as events
  /// and integrate each smooth piece between them with the switches frozen, restarting the
  /// integrator at each (docs/simulator.md). false: integrate across the switches, read off
  /// the state in the right-hand side (the same model, several times slower). Ignored by RK4
  /// and by the sampled loop.
  bool locate_events = true;
  /// |V| above this (m/s) or a non-finite state stops the run as diverged.
  double divergence_speed = 1000.0;
  /// Called at every sampling instant t_k of the sampled realization (not the continuous one),
  /// after every law's update(), with the plant state x(t_k) (HevModel's five states first)
  /// and the speed law (LoopLaws::speed, null in the throttle-only experiment): the hook for
  /// logging a controller's diagnostics() over time (fuzzy gains, the sliding variable) and
  /// for metrics on controller-internal signals; the speed law is null too while the brake's
  /// standstill hold keeps it idle. Must not throw; may be empty.
  std::function<void(double t, std::span<const double> x, const control::Controller* outer)>
      on_sample;
  /// The friction brake and standstill hold (disabled: the paper's plant). The sampled
  /// realization only; the continuous one refuses it.
  BrakeOptions brake{};
  /// The sampled realization (speed loops on a constant grade): step the plant over each sample
  /// with the third-order exponential Adams step of sim/exponential_step.h (the linear throttle and
  /// engine lag exact, the nonlinear rest from its values at the last three samples, one
  /// evaluation a sample) wherever its error estimate passes the integrator's rtol and atol
  /// (`integrator.erk`) and no stop contact begins or ends; the metric quadratures from the
  /// samples' cubic Hermite interpolants with the zero crossings located. Every other sample
  /// is integrated by `integrator` as before. Ignored elsewhere.
  bool exponential_plant = false;
};

enum class RunStatus { kOk, kInfeasibleStart, kSolverFailure, kDiverged };
inline constexpr core::NameTable<RunStatus, 4> kRunStatusNames = {{
    {RunStatus::kOk, "ok"},
    {RunStatus::kInfeasibleStart, "infeasible_start"},
    {RunStatus::kSolverFailure, "solver_failure"},
    {RunStatus::kDiverged, "diverged"},
}};
std::string_view to_string(RunStatus status);

struct ClosedLoopResult {
  RunStatus status = RunStatus::kOk;
  std::string message;
  Trajectory trajectory;
  IntegralMetrics integral;  ///< from the quadrature states, exact to the solver tolerance
  StepMetrics step;          ///< first step of the reference (sim::first_step_window)
  double final_error = 0.0;  ///< reference − output at t_final
  OdeCounters counters;
  double elapsed_s = 0.0;        ///< wall time of the integration loop alone
  plant::TrimResult start_trim;  ///< the trim used for a steady start
  double t_end = 0.0;            ///< where the run stopped (t_final when ok)
  /// Mode changes located as events (the continuous realization with locate_events).
  long events = 0;
  /// Restarts at the knots of a grade by distance (the continuous realization with
  /// locate_events: the distance travelled reaching a knot is located as a root).
  long grade_restarts = 0;
  /// With ClosedLoopOptions::brake: how many times the standstill hold engaged, and the time
  /// with the brake applied (u_b > 0, the holds included), s.
  long brake_holds = 0;
  double braking_time_s = 0.0;
  /// With ClosedLoopOptions::exponential_plant: the samples taken by the exponential step (the
  /// others by the integrator; counters has both).
  long exponential_steps = 0;
};

/// The control laws of a closed loop, which also fix its topology (Fig. 3 and Table 7):
/// - speed and throttle: the cascade — speed maps (v_ref, V) to θ_ref, throttle maps
///   (θ_ref, θ) to the armature voltage e_a;
/// - speed only: the single loop of Table 7 — speed maps (v_ref, V) straight to e_a (the
///   loop the P and H∞ controllers were designed for on G_N = eq 28). For a steady start the
///   law is reset bumplessly to the trim's e_a* (LtiController: a bias b = e_a*, so it acts on
///   deviations from the trim, e_a = e_a* + u), and e_a is what it outputs, saturated by its
///   own limits (the supply voltage); the trajectory's θ_ref column is NaN (there is none);
/// - throttle only: the throttle-tracking experiment of Fig. 7 — the reference profile is
///   θ_ref itself, the integral metrics are on θ and the trajectory's v_ref column is 0.
/// The laws are not owned; the simulator resets them at the start.
struct LoopLaws {
  control::Controller* speed = nullptr;
  control::Controller* throttle = nullptr;
};

enum class LoopTopology { kCascade, kSingle, kThrottleOnly };
inline constexpr core::NameTable<LoopTopology, 3> kLoopTopologyNames = {{
    {LoopTopology::kCascade, "cascade"},
    {LoopTopology::kSingle, "single"},
    {LoopTopology::kThrottleOnly, "throttle-only"},
}};
std::string_view to_string(LoopTopology topology);
/// The topology the laws present (see LoopLaws); throws std::invalid_argument when both are
/// null.
LoopTopology topology_of(const control::Controller* speed, const control::Controller* throttle);

/// The closed loop of `laws` (which fix its topology, see LoopLaws) on `model`, in the
/// realization options.realization names:
/// - sampled: every law updated every sample period h (each law's own sample_period() must
///   equal options.sample_period), e_a held (zero-order hold) in between; the laws are reset
///   at the start (bumpless to the trim for a steady start);
/// - continuous: every law realized in continuous time (control::ContinuousLaw: PID and LTI
///   controllers) and integrated with the plant: no zero-order hold; the laws' states are ODE
///   states. With CVODE and options.locate_events, the switches of the laws (saturation,
///   clamping) and of the plant (the stops, θ = 0) are located as events and each smooth
///   piece is integrated with its mode frozen (docs/simulator.md); the sample period sets only
///   the log grid. The laws are only read (their parameters); their sampled state is not
///   touched.
/// Throws std::invalid_argument for bad options (non-positive period, t_final < period,
/// log_every < 1, the brake in the continuous realization), no law, a sampled law whose period
/// differs, or a law without a continuous realization in the continuous one (the self-tuning
/// fuzzy PID and the SM-MRAS run sampled only), naming it. A numerical failure is the result's
/// status.
ClosedLoopResult simulate(const plant::HevModel& model, const LoopLaws& laws,
                          const ReferenceProfile& reference, const GradeProfile& grade,
                          const ClosedLoopOptions& options);

}  // namespace hevctl::sim
