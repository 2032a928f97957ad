// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hevctl/lti/state_space.h"

namespace hevctl::control {

class ContinuousLaw;

/// The default controller sample period h, s (1 ms; issue 3: "controllers run at a fixed
/// period (default 1 ms, configurable) with zero-order hold").
inline constexpr double kDefaultSamplePeriod = 1e-3;

/// What the closed loop hands a controller at one sampling instant t_k = t_0 + k h.
/// Signals are in the units of the loop the controller closes: for the outer speed loop r and y
/// are speeds (m/s) and the output is a throttle-angle reference (rad); for the inner throttle
/// loop r and y are angles (rad) and the output is the armature voltage e_a (V).
struct ControllerInput {
  double t = 0.0;            ///< sampling instant t_k, s
  double reference = 0.0;    ///< r(t_k)
  double measurement = 0.0;  ///< y(t_k), the sampled plant output
  /// dr/dt at t_k when the reference generator knows it (a drive profile does), NaN otherwise.
  /// Controllers that do not need it ignore it.
  double reference_rate = std::numeric_limits<double>::quiet_NaN();
};

/// The state a controller starts from (reset). `output` is the control the loop is applying at
/// t0 — e.g. the trim throttle angle or armature voltage of a steady start — and controllers with
/// an integrator (or a bias) initialise it so that the first sample at (reference, measurement)
/// reproduces that output: a bumpless start. Zero everywhere is a start from rest.
struct ControllerInit {
  double t = 0.0;            ///< t0, s
  double reference = 0.0;    ///< r(t0)
  double measurement = 0.0;  ///< y(t0)
  double output = 0.0;       ///< u(t0)
  /// false: the controller is switched on with its internal states at zero (integrator 0)
  /// instead of reproducing `output` — the right start for a standing start, where the
  /// reference is far from the measurement and no control was being applied.
  bool bumpless = true;
};

/// The checks every reset() makes, named after `who` ("PidController::reset"): throws
/// std::invalid_argument quoting the values for a non-finite t, reference, measurement or
/// output, or a bumpless output outside [u_min, u_max].
void check_controller_init(const ControllerInit& init, double u_min, double u_max,
                           std::string_view who);

/// Throws std::invalid_argument "WHO: at t = T s, reference = R, measurement = Y; both must be
/// finite"; check_controller_input's failure, out of line.
[[noreturn]] void reject_controller_input(const ControllerInput& input, std::string_view who);

/// The check an update() makes before its law runs, named after `who`
/// ("PidController::update"): the reference and measurement must be finite
/// (reject_controller_input's message otherwise). Inline: it runs at every sample.
inline void check_controller_input(const ControllerInput& input, std::string_view who) {
  if (!std::isfinite(input.reference) || !std::isfinite(input.measurement)) [[unlikely]] {
    reject_controller_input(input, who);
  }
}

/// A fixed-size snapshot of a controller's internals after its last update(), for logging
/// (gains over time for the self-tuning fuzzy PID, the sliding variable and the reference-model
/// output for the sliding-mode MRAS). A field a controller does not have is NaN (false for the
/// flags). Copying it allocates nothing.
struct Diagnostics {
  static constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

  double error = kNotApplicable;         ///< e = r − y at the last sample
  double kp = kNotApplicable;            ///< proportional gain in use
  double ki = kNotApplicable;            ///< integral gain in use, 1/s × (output/input units)
  double kd = kNotApplicable;            ///< derivative gain in use, s × (output/input units)
  double proportional = kNotApplicable;  ///< P term of the last output
  double integral = kNotApplicable;      ///< I term (integrator state) of the last output
  double derivative = kNotApplicable;    ///< D term of the last output
  double unsaturated_output = kNotApplicable;  ///< v, the output before the limits
  double output = kNotApplicable;              ///< u = sat(v), what update() returned
  bool saturated = false;                      ///< u ≠ v at the last sample
  bool integration_stopped = false;            ///< anti-windup by clamping held the integrator
  double sliding_variable = kNotApplicable;    ///< s (SM-MRAS, paper eq 37)
  double model_output = kNotApplicable;        ///< y_m (reference model, paper eq 34)
  double adaptation_error = kNotApplicable;    ///< y_e = y_m − y (paper eq 36)
  double equivalent_control = kNotApplicable;  ///< u_eq (paper eq 50)
  double switching_control = kNotApplicable;   ///< u_s (paper eq 51)

  /// Records a sample's output stage: v before the limits, u = sat(v) what update() returns.
  void record_output(double v, double u) {
    unsaturated_output = v;
    output = u;
    saturated = u != v;
  }
};

/// A sampled-data control law. The simulator owns time and the plant's integrator; it calls
/// reset() once, then update() once per sample period h at t_k = t_0 + k h, and holds the
/// returned value constant until the next sample (zero-order hold). A control law never sees
/// the integrator: its state advances only in update().
///
/// Continuous-time realization. A law that has one (PID, LTI controllers) also returns a
/// ContinuousLaw from continuous_law(): its states are integrated by the simulator together
/// with the plant, from the same parameters as the sampled update() (one law, two
/// realizations, as Drake's PidController serves both). The sampled form is the default
/// because it is what a throttle ECU runs; the continuous one is there for analysis and for
/// checking the sampled loop against its h → 0 limit.
///
/// Implementations allocate nothing in update(); invalid parameters throw std::invalid_argument
/// from constructors and setters, quoting the offending values.
class Controller {
 public:
  virtual ~Controller();

  /// Restarts the law at `init` (clears filters and integrators, then applies the bumpless
  /// start described at ControllerInit). Throws std::invalid_argument for non-finite values or
  /// an output the law cannot produce (outside its limits).
  virtual void reset(const ControllerInit& init) = 0;

  /// One sample: consumes the input at t_k and returns u_k. Throws std::invalid_argument when
  /// the reference or the measurement is not finite (the message quotes t and the values).
  virtual double update(const ControllerInput& input) = 0;

  /// The sample period h the law was discretized for, s.
  virtual double sample_period() const = 0;

  /// Short lower-case name for tables and the CLI ("pid", "pi", "stf-pid", "sm-mras").
  virtual std::string name() const = 0;

  /// Internals after the last update() (all NaN before the first one).
  virtual Diagnostics diagnostics() const { return {}; }

  /// The linear law from e = r − y to u, ignoring output limits, when the law is linear and
  /// time-invariant; std::nullopt for nonlinear or adaptive laws.
  virtual std::optional<lti::StateSpace> continuous_state_space() const { return std::nullopt; }

  /// The law's continuous-time realization (states integrated with the plant; see
  /// ContinuousLaw), or null when it has none (adaptive and fuzzy laws, which run sampled).
  /// Owned by this controller.
  virtual const ContinuousLaw* continuous_law() const { return nullptr; }

  /// A copy of this controller in its current state (for Monte Carlo runs over one configured law).
  virtual std::unique_ptr<Controller> clone() const = 0;

 protected:
  Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
  Controller(Controller&&) = default;
  Controller& operator=(Controller&&) = default;
};

}  // namespace hevctl::control
