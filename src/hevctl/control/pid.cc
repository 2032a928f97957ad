// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/pid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/core/format.h"
#include "hevctl/core/name_table.h"

namespace hevctl::control {
namespace {

using core::format_ten_digits;

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("PidParameters: " + message);
}

void check_gain(const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    fail(std::string(name) + " = " + format_ten_digits(value) + "; gains must be finite and >= 0");
  }
}

// Tf from the explicit value or from N and the gains; NaN when it cannot be formed.
double effective_filter_time_constant(const PidParameters& p) {
  if (!std::isnan(p.filter_time_constant)) return p.filter_time_constant;
  if (p.gains.kd == 0.0) return 0.0;
  if (p.gains.kp == 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(p.filter_n)) return 0.0;
  return p.gains.kd / (p.gains.kp * p.filter_n);
}

// Åström & Hägglund (2006, Ch. 3): Tt = sqrt(Ti Td) for a PID, Ti for a PI; never below h.
double effective_tracking_time_constant(const PidParameters& p) {
  if (!std::isnan(p.tracking_time_constant)) return p.tracking_time_constant;
  if (p.gains.ki == 0.0) return std::numeric_limits<double>::infinity();
  const double ti = p.gains.kp / p.gains.ki;
  const double rule =
      (p.gains.kd > 0.0 && p.gains.kp > 0.0) ? std::sqrt(p.gains.kd / p.gains.ki) : ti;
  return std::max(rule, p.sample_period);
}

double saturate(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// Conditional integration: the step would move v further beyond the limit it already exceeds.
bool pushes_outwards(double v, double increment, double lo, double hi) {
  return (v > hi && increment > 0.0) || (v < lo && increment < 0.0);
}

}  // namespace

std::string_view to_string(AntiWindup method) { return core::name_of(kAntiWindupNames, method); }
std::string_view to_string(Discretization method) {
  return core::name_of(kDiscretizationNames, method);
}
std::string_view to_string(DerivativeOn source) {
  return core::name_of(kDerivativeOnNames, source);
}

AntiWindup parse_anti_windup(std::string_view text) {
  return core::parse_name(kAntiWindupNames, text, "anti-windup method");
}
Discretization parse_discretization(std::string_view text) {
  return core::parse_name(kDiscretizationNames, text, "discretization");
}
DerivativeOn parse_derivative_on(std::string_view text) {
  return core::parse_name(kDerivativeOnNames, text, "derivative source");
}

void validate(const PidParameters& p) {
  check_gain("kp", p.gains.kp);
  check_gain("ki", p.gains.ki);
  check_gain("kd", p.gains.kd);
  const double h = p.sample_period;
  if (!std::isfinite(h) || h <= 0.0) {
    fail("sample_period h = " + format_ten_digits(h) + " s; it must be finite and > 0");
  }
  if (std::isnan(p.filter_n) || p.filter_n <= 0.0) {
    fail("filter_n N = " + format_ten_digits(p.filter_n) + "; N must be > 0 (+inf: no filter)");
  }
  if (std::isinf(p.filter_time_constant) || p.filter_time_constant < 0.0) {
    fail("filter_time_constant Tf = " + format_ten_digits(p.filter_time_constant) +
         " s; Tf must be finite and >= 0 (NaN: Tf = Td/N)");
  }
  if (std::isnan(p.u_min) || std::isnan(p.u_max) || p.u_min > p.u_max) {
    fail("output limits u_min = " + format_ten_digits(p.u_min) +
         ", u_max = " + format_ten_digits(p.u_max) + "; need u_min <= u_max");
  }
  if (!std::isfinite(p.setpoint_weight_b)) {
    fail("setpoint_weight_b = " + format_ten_digits(p.setpoint_weight_b) + "; it must be finite");
  }
  if (!std::isfinite(p.setpoint_weight_c)) {
    fail("setpoint_weight_c = " + format_ten_digits(p.setpoint_weight_c) + "; it must be finite");
  }
  if (!core::is_valid(kDerivativeOnNames, p.derivative_on)) {
    fail("derivative_on = " + std::to_string(static_cast<int>(p.derivative_on)) +
         " is not a DerivativeOn value");
  }
  if (p.derivative_on == DerivativeOn::kMeasurement && p.setpoint_weight_c != 1.0) {
    fail("setpoint_weight_c = " + format_ten_digits(p.setpoint_weight_c) +
         " has no effect with derivative_on = measurement (which is c = 0); leave c = 1");
  }
  if (!core::is_valid(kAntiWindupNames, p.anti_windup)) {
    fail("anti_windup = " + std::to_string(static_cast<int>(p.anti_windup)) +
         " is not an AntiWindup value");
  }
  if (!core::is_valid(kDiscretizationNames, p.integral_method)) {
    fail("integral_method = " + std::to_string(static_cast<int>(p.integral_method)) +
         " is not a Discretization value");
  }
  if (!core::is_valid(kDiscretizationNames, p.derivative_method)) {
    fail("derivative_method = " + std::to_string(static_cast<int>(p.derivative_method)) +
         " is not a Discretization value");
  }
  if (p.derivative_method == Discretization::kForwardEuler) {
    fail(
        "derivative_method = forward-euler is not offered: its filter pole 1 - h/Tf is unstable "
        "for h > 2 Tf; use backward-euler, tustin or zoh");
  }
  const double tt = p.tracking_time_constant;
  if (!std::isnan(tt) && !(tt >= h)) {
    fail("tracking_time_constant Tt = " + format_ten_digits(tt) +
         " s is below the sample period h = " + format_ten_digits(h) +
         " s; the discrete tracking I += (h/Tt)(u - v) overshoots for Tt < h");
  }
  if (p.gains.kd > 0.0) {
    const double tf = effective_filter_time_constant(p);
    if (std::isnan(tf)) {
      fail("Tf = Td/N with Td = kd/kp is undefined for kp = 0 (kd = " +
           format_ten_digits(p.gains.kd) + "); set filter_time_constant");
    }
    if (tf == 0.0 && p.derivative_method != Discretization::kBackwardEuler) {
      fail("derivative_method = " + std::string(to_string(p.derivative_method)) +
           " needs Tf > 0, got Tf = 0 (kd = " + format_ten_digits(p.gains.kd) +
           ", filter_n = " + format_ten_digits(p.filter_n) +
           "); with Tf = 0 Tustin's pole is at z = -1 and the ZOH " + "equivalent does not exist");
    }
  }
}

PidParameters pi_parameters(const PiGains& gains, double u_min, double u_max,
                            double sample_period) {
  PidParameters p;
  p.gains = {gains.kp, gains.ki, 0.0};
  p.u_min = u_min;
  p.u_max = u_max;
  p.sample_period = sample_period;
  p.anti_windup = AntiWindup::kBackCalculation;
  validate(p);
  return p;
}

PidController::PidController(const PidParameters& parameters) : parameters_(parameters) {
  validate(parameters_);
  constructed_with_derivative_ = parameters_.gains.kd > 0.0;
  derive_time_constants();
  reset({});
}

void PidController::derive_time_constants() {
  tf_ = effective_filter_time_constant(parameters_);
  tt_ = effective_tracking_time_constant(parameters_);
  zoh_pole_ = tf_ > 0.0 ? std::exp(-parameters_.sample_period / tf_) : 0.0;
  inverse_period_ = 1.0 / parameters_.sample_period;
  c_effective_ =
      parameters_.derivative_on == DerivativeOn::kMeasurement ? 0.0 : parameters_.setpoint_weight_c;
}

double PidController::start_integrator(const ControllerInit& init) const {
  return init.bumpless
             ? init.output - parameters_.gains.kp *
                                 (parameters_.setpoint_weight_b * init.reference - init.measurement)
             : 0.0;
}

void PidController::reset(const ControllerInit& init) {
  check_controller_init(init, parameters_.u_min, parameters_.u_max, "PidController::reset");
  const PidGains& g = parameters_.gains;
  const double r = init.reference;
  const double y = init.measurement;
  previous_e_ = r - y;
  previous_ed_ = c_effective_ * r - y;
  filter_ = 0.0;
  integrator_ = start_integrator(init);
  diagnostics_ = Diagnostics{};
  diagnostics_.kp = g.kp;
  diagnostics_.ki = g.ki;
  diagnostics_.kd = g.kd;
  diagnostics_.integral = integrator_;
}

double PidController::update(const ControllerInput& input) {
  check_controller_input(input, "PidController::update");
  const double r = input.reference;
  const double y = input.measurement;
  const PidParameters& p = parameters_;
  const PidGains& g = p.gains;
  const double h = p.sample_period;

  const double e = r - y;
  const double ed = c_effective_ * r - y;
  const double delta = ed - previous_ed_;
  switch (p.derivative_method) {
    case Discretization::kTustin:
      // As for ZOH: Tf = 0 only when Kd = 0 (validate()), and then the filter is unused.
      filter_ = tf_ > 0.0 ? ((2.0 * tf_ - h) * filter_ + 2.0 * delta) / (2.0 * tf_ + h) : 0.0;
      break;
    case Discretization::kZeroOrderHold:
      // With Kd = 0 and no explicit Tf the filter is unused and Tf = 0: keep it at rest.
      filter_ = tf_ > 0.0 ? zoh_pole_ * filter_ + delta / tf_ : 0.0;
      break;
    default:  // backward Euler (validate() rejects forward Euler)
      // Tf = 0 only when Kd = 0 (validate()): the filter is then the backward difference
      // delta/h, times Kd = 0 in the output, kept for a later set_gains() with Kd > 0 (the
      // reciprocal spares a division each sample; the value may differ from delta/h in the
      // last bit).
      filter_ = tf_ > 0.0 ? (tf_ * filter_ + delta) / (tf_ + h) : delta * inverse_period_;
      break;
  }
  previous_ed_ = ed;

  const double proportional = g.kp * (p.setpoint_weight_b * r - y);
  const double derivative = g.kd * filter_;
  const bool clamping = p.anti_windup == AntiWindup::kClamping && g.ki > 0.0;
  const bool tracking = p.anti_windup == AntiWindup::kBackCalculation && g.ki > 0.0;
  bool stopped = false;
  double integral = 0.0;
  double v = 0.0;
  double u = 0.0;
  if (p.integral_method == Discretization::kForwardEuler ||
      p.integral_method == Discretization::kZeroOrderHold) {
    integral = integrator_;
    v = proportional + integral + derivative;
    u = saturate(v, p.u_min, p.u_max);
    double increment = g.ki * h * e;
    if (clamping && pushes_outwards(v, increment, p.u_min, p.u_max)) {
      increment = 0.0;
      stopped = true;
    }
    integrator_ += increment;
  } else {
    double increment = p.integral_method == Discretization::kTustin
                           ? g.ki * h * 0.5 * (e + previous_e_)
                           : g.ki * h * e;
    if (clamping && pushes_outwards(proportional + integrator_ + increment + derivative, increment,
                                    p.u_min, p.u_max)) {
      increment = 0.0;
      stopped = true;
    }
    integrator_ += increment;
    integral = integrator_;
    v = proportional + integral + derivative;
    u = saturate(v, p.u_min, p.u_max);
  }
  // (u = v, unsaturated, adds (h/Tt) 0 = 0: skipped, with its division.)
  if (tracking && u != v && std::isfinite(tt_)) integrator_ += (h / tt_) * (u - v);
  previous_e_ = e;

  diagnostics_.error = e;
  diagnostics_.kp = g.kp;
  diagnostics_.ki = g.ki;
  diagnostics_.kd = g.kd;
  diagnostics_.proportional = proportional;
  diagnostics_.integral = integral;
  diagnostics_.derivative = derivative;
  diagnostics_.record_output(v, u);
  diagnostics_.integration_stopped = stopped;
  return u;
}

std::string PidController::name() const { return constructed_with_derivative_ ? "pid" : "pi"; }

std::unique_ptr<Controller> PidController::clone() const {
  return std::make_unique<PidController>(*this);
}

const ContinuousLaw* PidController::continuous_law() const {
  // Kd > 0 with Tf = 0 is an unfiltered derivative: improper, no continuous realization.
  const bool improper = parameters_.gains.kd > 0.0 && !(tf_ > 0.0);
  return improper ? nullptr : this;
}

void PidController::continuous_initial_state(const ControllerInit& init,
                                             std::span<double> xc) const {
  check_controller_init(init, parameters_.u_min, parameters_.u_max,
                        "PidController::continuous_initial_state");
  xc[0] = start_integrator(init);
  if (has_filter_state()) xc[1] = c_effective_ * init.reference - init.measurement;
}

double PidController::continuous_unsaturated(double r, double y, const double* xc) const {
  const PidGains& g = parameters_.gains;
  double v = g.kp * (parameters_.setpoint_weight_b * r - y) + xc[0];
  if (has_filter_state()) v += g.kd / tf_ * ((c_effective_ * r - y) - xc[1]);
  return v;
}

double PidController::continuous_evaluate(double r, double y, const double* xc, double v,
                                          OutputMode mode, double* dxc) const {
  const PidParameters& p = parameters_;
  const double u = mode.saturation > 0 ? p.u_max : (mode.saturation < 0 ? p.u_min : v);
  const double e = r - y;
  if (clamping()) {
    dxc[0] = mode.holding ? 0.0 : p.gains.ki * e;
  } else if (p.anti_windup == AntiWindup::kBackCalculation && p.gains.ki > 0.0 &&
             std::isfinite(tt_)) {
    dxc[0] = p.gains.ki * e + (u - v) / tt_;
  } else {
    dxc[0] = p.gains.ki * e;
  }
  if (has_filter_state()) dxc[1] = ((c_effective_ * r - y) - xc[1]) / tf_;
  return u;
}

void PidController::set_gains(const PidGains& gains) {
  PidParameters candidate = parameters_;
  candidate.gains = gains;
  validate(candidate);
  parameters_ = candidate;
  derive_time_constants();
}

namespace {

void check_proper(const PidGains& g, double tf) {
  if (g.kd > 0.0 && tf == 0.0) {
    throw std::domain_error("PidController: kd = " + format_ten_digits(g.kd) +
                            " without a derivative filter (Tf = 0) is improper; no state-space "
                            "realization exists");
  }
}

}  // namespace

lti::StateSpace PidController::continuous_state_space_two_dof() const {
  const PidGains& g = parameters_.gains;
  check_proper(g, tf_);
  const bool has_i = g.ki > 0.0;
  const bool has_d = g.kd > 0.0;
  const int n = (has_i ? 1 : 0) + (has_d ? 1 : 0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 2);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, n);
  Eigen::MatrixXd d(1, 2);
  const double bw = parameters_.setpoint_weight_b;
  const double cw = c_effective_;
  d(0, 0) = g.kp * bw;
  d(0, 1) = -g.kp;
  int k = 0;
  if (has_i) {
    b(k, 0) = g.ki;
    b(k, 1) = -g.ki;
    c(0, k) = 1.0;
    ++k;
  }
  if (has_d) {
    a(k, k) = -1.0 / tf_;
    b(k, 0) = cw / tf_;
    b(k, 1) = -1.0 / tf_;
    c(0, k) = -g.kd / tf_;
    d(0, 0) += g.kd * cw / tf_;
    d(0, 1) -= g.kd / tf_;
  }
  return lti::StateSpace(a, b, c, d);
}

std::optional<lti::StateSpace> PidController::continuous_state_space() const {
  // The feedback path: e drives the law as −y does in the two-DOF form (b and c only touch r).
  const lti::StateSpace two_dof = continuous_state_space_two_dof();
  return lti::StateSpace(two_dof.a(), -two_dof.b().col(1), two_dof.c(), -two_dof.d().col(1));
}

lti::TransferFunction PidController::continuous_transfer_function() const {
  const PidGains& g = parameters_.gains;
  using lti::Polynomial;
  // Kp + Ki/s + Kd s/(Tf s + 1) over the common denominator s^[Ki>0] (Tf s + 1)^[Kd>0].
  Polynomial num = Polynomial::constant(g.kp);
  Polynomial den = Polynomial::constant(1.0);
  if (g.ki > 0.0) {
    num = num * Polynomial{1.0, 0.0} + Polynomial::constant(g.ki);
    den = Polynomial{1.0, 0.0};
  }
  if (g.kd > 0.0) {
    const Polynomial filter{tf_, 1.0};
    num = num * filter + Polynomial{g.kd, 0.0} * den;
    den = den * filter;
  }
  return lti::TransferFunction(num, den);
}

}  // namespace hevctl::control
