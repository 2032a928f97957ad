// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <span>

#include "hevctl/control/controller.h"

namespace hevctl::control {

/// The switches of a law's output, which a hybrid simulator freezes between two events: the
/// limit the output is held at (−1 lower, +1 upper, 0 none), and whether the anti-windup has
/// stopped the law's states (clamping: the error drives the output further beyond the limit).
struct OutputMode {
  int saturation = 0;
  bool holding = false;
  bool operator==(const OutputMode&) const = default;
};

/// The continuous-time realization of a control law: states x_c integrated by the simulator
/// together with the plant, the unsaturated output v = v(r, y, x_c), the output
/// u = sat(v) and the derivatives dx_c/dt with the law's anti-windup. A controller that has
/// one returns it from Controller::continuous_law(); the same object (its parameters) serves
/// the sampled update() and this realization, so the law is written once.
///
/// For event location the law's switches are the surfaces v − u_max, v − u_min and, for
/// clamping anti-windup while saturated, the error e = r − y (the law stops its states while
/// saturation·σ·e > 0, σ = clamping_sign()). Between two events the mode is frozen, so
/// evaluate() is smooth in (r, y, x_c); mode_of() reads the mode off the signals.
///
/// Implementations allocate nothing in these functions.
class ContinuousLaw {
 public:
  /// The largest state a law may have (the simulator's fixed-size state vectors).
  static constexpr int kMaxStates = 16;

  virtual ~ContinuousLaw();

  /// Number of states, 0 … kMaxStates.
  virtual int continuous_state_size() const = 0;
  /// x_c at t0 for the start `init` (bumpless: v(r0, y0, x_c) = init.output with the states
  /// at rest; otherwise the integrators at zero). Throws std::invalid_argument as reset().
  virtual void continuous_initial_state(const ControllerInit& init, std::span<double> xc) const = 0;
  /// v, the output before the limits.
  virtual double continuous_unsaturated(double r, double y, const double* xc) const = 0;
  /// u in `mode` (the limit when saturated, else v) and writes dx_c/dt with the anti-windup
  /// of the law in that mode. v must be continuous_unsaturated(r, y, xc).
  virtual double continuous_evaluate(double r, double y, const double* xc, double v,
                                     OutputMode mode, double* dxc) const = 0;

  virtual double lower_limit() const = 0;
  virtual double upper_limit() const = 0;
  /// True when the anti-windup stops the states (clamping) and the error surface matters.
  virtual bool clamping() const = 0;
  /// σ in the clamping condition saturation·σ·e > 0: the sign of the law's low-frequency gain
  /// (+1 for a PID with Ki > 0).
  virtual double clamping_sign() const { return 1.0; }

  /// The mode at unsaturated output v and error e.
  OutputMode mode_of(double v, double e) const {
    OutputMode m;
    m.saturation = v > upper_limit() ? 1 : (v < lower_limit() ? -1 : 0);
    m.holding = clamping() && m.saturation != 0 &&
                static_cast<double>(m.saturation) * clamping_sign() * e > 0.0;
    return m;
  }
  /// u = sat(v) and dx_c/dt in the mode read off the signals.
  double continuous_output(double r, double y, const double* xc, double* dxc) const {
    const double v = continuous_unsaturated(r, y, xc);
    return continuous_evaluate(r, y, xc, v, mode_of(v, r - y), dxc);
  }

 protected:
  ContinuousLaw() = default;
  ContinuousLaw(const ContinuousLaw&) = default;
  ContinuousLaw& operator=(const ContinuousLaw&) = default;
  ContinuousLaw(ContinuousLaw&&) = default;
  ContinuousLaw& operator=(ContinuousLaw&&) = default;
};

}  // namespace hevctl::control
