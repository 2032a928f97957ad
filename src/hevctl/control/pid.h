// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hevctl/control/continuous_law.h"
#include "hevctl/control/controller.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::control {

/// How the integrator is kept from winding up while the output is at a limit
/// (Åström & Hägglund, "Advanced PID Control", ISA 2006, Ch. 3, integrator windup; strings in
/// brackets are what to_string() gives and parse_anti_windup() reads).
enum class AntiWindup {
  /// ["none"] the integrator integrates e whatever the output does (the reference for tests).
  kNone,
  /// ["clamping"] conditional integration: the integration step of a sample is skipped when
  /// the output is beyond a limit and the step would push it further beyond that limit.
  kClamping,
  /// ["back-calculation"] tracking: the integrator is driven by (u − v)/Tt besides Ki e, so that
  /// in saturation the unsaturated output v settles at u_lim + Ki Tt e instead of drifting.
  kBackCalculation,
};
inline constexpr core::NameTable<AntiWindup, 3> kAntiWindupNames = {{
    {AntiWindup::kNone, "none"},
    {AntiWindup::kClamping, "clamping"},
    {AntiWindup::kBackCalculation, "back-calculation"},
}};

/// How a continuous-time operator is replaced by a difference equation at sample period h
/// (Franklin, Powell & Workman, "Digital Control of Dynamic Systems", 3rd ed., 1998, Ch. 6,
/// discrete equivalents; strings in brackets as to_string() / parse_discretization()).
enum class Discretization {
  /// ["forward-euler"] s ← (z − 1)/h.
  kForwardEuler,
  /// ["backward-euler"] s ← (z − 1)/(z h).
  kBackwardEuler,
  /// ["tustin"] s ← (2/h)(z − 1)/(z + 1), the trapezoidal rule.
  kTustin,
  /// ["zoh"] the step-invariant (zero-order-hold) equivalent, exact for piecewise-constant input.
  kZeroOrderHold,
};
inline constexpr core::NameTable<Discretization, 4> kDiscretizationNames = {{
    {Discretization::kForwardEuler, "forward-euler"},
    {Discretization::kBackwardEuler, "backward-euler"},
    {Discretization::kTustin, "tustin"},
    {Discretization::kZeroOrderHold, "zoh"},
}};

/// Which signal the derivative term differentiates (strings in brackets as to_string() /
/// parse_derivative_on()).
enum class DerivativeOn {
  /// ["error"] c r − y, the paper's C(s) = Kp + Ki/s + Kd s (eq 31) with c = 1. A step in r
  /// then reaches the output as a "derivative kick": Kd/(Tf + h) × step at the first sample for
  /// the backward-Euler filter, Kd/Tf × step for the ZOH one, i.e. huge for a small Tf.
  kError,
  /// ["measurement"] −y only (setpoint weight c = 0): no kick on reference steps; the
  /// feedback from y is the same as for kError.
  kMeasurement,
};
inline constexpr core::NameTable<DerivativeOn, 2> kDerivativeOnNames = {{
    {DerivativeOn::kError, "error"},
    {DerivativeOn::kMeasurement, "measurement"},
}};

std::string_view to_string(AntiWindup method);
std::string_view to_string(Discretization method);
std::string_view to_string(DerivativeOn source);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and listing the
/// accepted names.
AntiWindup parse_anti_windup(std::string_view text);
Discretization parse_discretization(std::string_view text);
DerivativeOn parse_derivative_on(std::string_view text);

/// Parallel-form PID gains, C(s) = Kp + Ki/s + Kd s (paper eq 31): Ti = Kp/Ki, Td = Kd/Kp.
/// Units: Kp in output/input units, Ki in output/(input s), Kd in output s/input.
struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

/// Gains of a PI law C(s) = Kp + Ki/s.
struct PiGains {
  double kp = 0.0;
  double ki = 0.0;
};

/// Everything that defines a PidController. The law, at sample k with h the sample period:
///
///   P_k = Kp (b r_k − y_k)
///   D_k = Kd d_k,  d = filtered derivative of (c r − y):  d(s) = s/(Tf s + 1) (c r − y)(s)
///   I   = ∫ Ki (r − y) dt   (the integrator holds the I term itself, so a change of Ki is
///                            bumpless; Åström & Hägglund 2006, Ch. 3)
///   v_k = P_k + I_k + D_k,  u_k = min(max(v_k, u_min), u_max)
///
/// Derivative filter d_k, given e_d,k = c r_k − y_k and Δ_k = e_d,k − e_d,k−1:
///   backward Euler: d_k = (Tf d_k−1 + Δ_k)/(Tf + h)            (stable for all Tf >= 0; Tf = 0
///                                                               is the plain difference Δ_k/h)
///   Tustin:         d_k = ((2Tf − h) d_k−1 + 2 Δ_k)/(2Tf + h)   (needs Tf > 0; for Tf < h/2 its
///                                                               pole is negative: ringing)
///   ZOH:            d_k = a d_k−1 + Δ_k/Tf,  a = exp(−h/Tf)       (step invariant: a step in e_d
///                                                               gives exactly (1/Tf) e^{−t_k/Tf})
/// Åström & Hägglund (2006, Ch. 3, computer implementation) recommend backward Euler for the
/// derivative.
///
/// Integrator, increment ΔI_k (forward Euler = the ZOH equivalent of Ki/s):
///   forward Euler:  I_k+1 = I_k + Ki h e_k  (u_k uses I_k: no direct term, A–H's choice)
///   backward Euler: I_k = I_k−1 + Ki h e_k
///   Tustin:         I_k = I_k−1 + Ki h (e_k + e_k−1)/2
/// Anti-windup: clamping skips ΔI_k when v is beyond a limit and ΔI_k points outwards;
/// back-calculation adds (h/Tt)(u_k − v_k) to the integrator after the output is formed (the
/// forward-Euler tracking term of A–H Ch. 3), which needs Tt >= h.
struct PidParameters {
  PidGains gains;
  double sample_period = kDefaultSamplePeriod;  ///< h, s; > 0
  /// N of the derivative filter: Tf = Td/N = Kd/(Kp N) when filter_time_constant is NaN.
  /// > 0; +inf means no filter (Tf = 0). A–H: N is typically 8 … 20.
  double filter_n = 10.0;
  /// Tf, s, overriding N; >= 0 (0: unfiltered difference). NaN (default): Tf from N and the
  /// current gains; required when Kd > 0 and Kp = 0 (Td is then undefined).
  double filter_time_constant = std::numeric_limits<double>::quiet_NaN();
  DerivativeOn derivative_on = DerivativeOn::kError;
  double setpoint_weight_b = 1.0;  ///< b of the P term; finite
  /// c of the D term with derivative_on = kError; finite. Must stay 1 with kMeasurement.
  double setpoint_weight_c = 1.0;
  double u_min = -std::numeric_limits<double>::infinity();  ///< output lower limit
  double u_max = std::numeric_limits<double>::infinity();   ///< output upper limit; >= u_min
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  /// Tt, s, for back-calculation; >= h (+inf: no tracking). NaN (default): Åström & Hägglund's
  /// rule Tt = √(Ti Td) = √(Kd/Ki) for a PID, Tt = Ti = Kp/Ki for a PI (Kd = 0), never below h.
  double tracking_time_constant = std::numeric_limits<double>::quiet_NaN();
  Discretization integral_method = Discretization::kForwardEuler;
  /// Backward Euler, Tustin or ZOH (forward Euler is unstable for h > 2 Tf and is rejected).
  Discretization derivative_method = Discretization::kBackwardEuler;
};

/// Throws std::invalid_argument, naming the field and quoting its value (and the values it is
/// compared with), when a gain is negative or not finite, h <= 0, N <= 0, Tf < 0, u_min > u_max,
/// a limit or weight is NaN, Tt < h, Tf cannot be formed (Kd > 0 with Kp = 0 and no Tf), the
/// derivative method is forward Euler or needs Tf > 0 (Tustin, ZOH) and Tf = 0, or c ≠ 1 with
/// derivative_on = kMeasurement.
void validate(const PidParameters& parameters);

/// A PI law with output limits [u_min, u_max], back-calculation anti-windup (Tt = Ti) and the
/// default discretization.
PidParameters pi_parameters(const PiGains& gains, double u_min, double u_max,
                            double sample_period = kDefaultSamplePeriod);

/// The sampled PID (or PI, with Kd = 0) of PidParameters. A regular value type: copy it to
/// duplicate a law with its state. update() allocates nothing.
///
/// Continuous-time realization (continuous_law(), defined unless Kd > 0 with Tf = 0): states
/// x_c = [I, x_f] (x_f only with a derivative term), the two-degree-of-freedom law of
/// continuous_state_space_two_dof() with the same b, c, derivative source, limits and
/// anti-windup as the sampled law:
///   v = Kp (b r − y) + I + (Kd/Tf)((c r − y) − x_f),  u = sat(v),
///   dI/dt = Ki (r − y) (+ (u − v)/Tt for back-calculation; 0 while clamping holds),
///   dx_f/dt = ((c r − y) − x_f)/Tf.
/// The start matches reset(): I = u0 − Kp (b r0 − y0) when bumpless (else 0), x_f = c r0 − y0.
class PidController final : public Controller, public ContinuousLaw {
 public:
  /// Validates (see validate()) and starts from rest, reset({}).
  explicit PidController(const PidParameters& parameters);

  /// Clears the filter, sets e_k−1 = r0 − y0 and the integrator to
  /// I = output − Kp (b r0 − y0), so that an update at (r0, y0) returns `output` before any
  /// integration step (a bumpless start; with Ki = 0 this I is a constant bias).
  /// Throws std::invalid_argument for non-finite values or an output outside [u_min, u_max].
  void reset(const ControllerInit& init) override;
  /// t is not used (the law assumes the samples are h apart).
  double update(const ControllerInput& input) override;
  double sample_period() const override { return parameters_.sample_period; }
  /// "pid", or "pi" when constructed with Kd = 0.
  std::string name() const override;
  Diagnostics diagnostics() const override { return diagnostics_; }
  /// The feedback law from e to u: C(s) = Kp + Ki/s + Kd s/(Tf s + 1), with states
  /// x = [I, x_f] (each only when Ki > 0, Kd > 0): dI/dt = Ki e, Tf dx_f/dt = e − x_f,
  /// u = I + (Kd/Tf)(e − x_f) + Kp e. b and c act on the reference path only (see the two-DOF
  /// form). Throws std::domain_error when Kd > 0 and Tf = 0 (C is then improper).
  std::optional<lti::StateSpace> continuous_state_space() const override;
  std::unique_ptr<Controller> clone() const override;
  /// This controller, or null when Kd > 0 and Tf = 0 (the law is then improper).
  const ContinuousLaw* continuous_law() const override;

  int continuous_state_size() const override { return has_filter_state() ? 2 : 1; }
  void continuous_initial_state(const ControllerInit& init, std::span<double> xc) const override;
  double continuous_unsaturated(double r, double y, const double* xc) const override;
  double continuous_evaluate(double r, double y, const double* xc, double v, OutputMode mode,
                             double* dxc) const override;
  double lower_limit() const override { return parameters_.u_min; }
  double upper_limit() const override { return parameters_.u_max; }
  bool clamping() const override {
    return parameters_.anti_windup == AntiWindup::kClamping && parameters_.gains.ki > 0.0;
  }

  /// The two-degree-of-freedom law, inputs [r, y], one output:
  ///   u = Kp (b r − y) + I + (Kd/Tf)((c r − y) − x_f),  dI/dt = Ki (r − y),
  ///   Tf dx_f/dt = (c r − y) − x_f,
  /// i.e. A = diag(0, −1/Tf), B = [Ki −Ki; c/Tf −1/Tf], C = [1, −Kd/Tf],
  /// D = [Kp b + Kd c/Tf, −(Kp + Kd/Tf)] (c = 0 for derivative on measurement; rows and columns
  /// of absent terms dropped). A simulator that integrates the law in continuous time appends
  /// these states to the plant and forms u = sat(v) from v = C x + D [r; y]; anti-windup is then
  /// dI/dt += (u − v)/Tt (back-calculation) or dI/dt = 0 while v is beyond a limit and Ki e
  /// points outwards (clamping). Throws std::domain_error when Kd > 0 and Tf = 0.
  lti::StateSpace continuous_state_space_two_dof() const;
  /// C(s) = Kp + Ki/s + Kd s/(Tf s + 1) as a transfer function (improper Kp + Ki/s + Kd s when
  /// Tf = 0), without cancellation.
  lti::TransferFunction continuous_transfer_function() const;

  /// Changes the gains from the next sample on, keeping the integrator (the I term, so a change
  /// of Ki does not bump the output), the filter and e_k−1 — for gain-scheduled and self-tuning
  /// laws. Tf and Tt, when not given explicitly, are recomputed from the new gains. Allocates
  /// nothing unless it throws, so it may be called every sample. Throws
  /// std::invalid_argument like validate() and then leaves the controller unchanged.
  void set_gains(const PidGains& gains);
  const PidGains& gains() const { return parameters_.gains; }
  const PidParameters& parameters() const { return parameters_; }
  /// The Tf in use, s (0: unfiltered difference; 0 as well when Kd = 0 and none is given).
  double filter_time_constant() const { return tf_; }
  /// The Tt in use, s (+inf when there is no integral action or tracking is switched off).
  double tracking_time_constant() const { return tt_; }
  /// The integrator state after the last sample: the I term the next sample starts from (before
  /// its own increment, for backward Euler and Tustin).
  double integrator() const { return integrator_; }

 private:
  void derive_time_constants();
  bool has_filter_state() const { return parameters_.gains.kd > 0.0 && tf_ > 0.0; }
  // I at the start: output − Kp (b r0 − y0) for a bumpless start, else 0 (reset() and the
  // continuous realization's initial state).
  double start_integrator(const ControllerInit& init) const;

  PidParameters parameters_;
  bool constructed_with_derivative_ = false;
  // Derived from parameters_ (derive_time_constants()).
  double tf_ = 0.0;
  double tt_ = std::numeric_limits<double>::infinity();
  double zoh_pole_ = 0.0;        // exp(−h/Tf)
  double inverse_period_ = 0.0;  // 1/h
  double c_effective_ = 1.0;
  // State.
  double integrator_ = 0.0;
  double filter_ = 0.0;       // d_k−1
  double previous_e_ = 0.0;   // e_k−1 = r − y
  double previous_ed_ = 0.0;  // e_d,k−1 = c r − y
  Diagnostics diagnostics_;
};

}  // namespace hevctl::control
