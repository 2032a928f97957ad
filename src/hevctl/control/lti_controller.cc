// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/lti_controller.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/core/format.h"
#include "hevctl/core/name_table.h"

namespace hevctl::control {
namespace {

using core::format_ten_digits;

[[noreturn]] void reject(const std::string& message) {
  throw std::invalid_argument("LtiControllerParameters: " + message);
}

double clamp_output(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

std::string_view to_string(LtiAntiWindup method) {
  return core::name_of(kLtiAntiWindupNames, method);
}

LtiAntiWindup parse_lti_anti_windup(std::string_view text) {
  return core::parse_name(kLtiAntiWindupNames, text, "LTI anti-windup");
}

void validate(const LtiControllerParameters& p) {
  const lti::StateSpace& law = p.law;
  if (law.ninputs() != 1 || law.noutputs() != 1) {
    reject("the law must be SISO, got " + std::to_string(law.noutputs()) + " outputs and " +
           std::to_string(law.ninputs()) + " inputs");
  }
  if (law.nstates() > ContinuousLaw::kMaxStates - 1) {
    reject("the law has " + std::to_string(law.nstates()) + " states; at most " +
           std::to_string(ContinuousLaw::kMaxStates - 1) + " are supported");
  }
  if (!(p.sample_period > 0.0) || !std::isfinite(p.sample_period)) {
    reject("sample_period = " + format_ten_digits(p.sample_period) +
           "; must be positive and finite");
  }
  if (std::isnan(p.u_min) || std::isnan(p.u_max) || p.u_min > p.u_max) {
    reject("limits [" + format_ten_digits(p.u_min) + ", " + format_ten_digits(p.u_max) +
           "]; need u_min <= u_max");
  }
  if (!core::is_valid(kLtiAntiWindupNames, p.anti_windup)) reject("unknown anti-windup scheme");
  if (p.anti_windup == LtiAntiWindup::kHanus) {
    const double d = law.d()(0, 0);
    if (d == 0.0) {
      reject(
          "hanus anti-windup needs a controller with a direct feedthrough D != 0 (this one is "
          "strictly proper); use clamping or none");
    }
    if (law.nstates() > 0) {
      const Eigen::MatrixXd inverse_a = law.a() - law.b() * law.c() / d;
      const Eigen::VectorXcd zeros = inverse_a.eigenvalues();
      for (Eigen::Index i = 0; i < zeros.size(); ++i) {
        if (!(zeros(i).real() < 0.0)) {
          reject("hanus anti-windup needs a minimum-phase controller; it has a zero at " +
                 format_ten_digits(zeros(i).real()) + (zeros(i).imag() >= 0 ? "+" : "") +
                 format_ten_digits(zeros(i).imag()) + "j; use clamping or none");
        }
      }
    }
  }
}

LtiController::LtiController(LtiControllerParameters parameters)
    : parameters_(std::move(parameters)),
      discrete_((validate(parameters_), lti::c2d(parameters_.law, parameters_.sample_period,
                                                 parameters_.discretization))) {
  const int n = parameters_.law.nstates();
  bd_ = discrete_.b().col(0);
  cd_ = discrete_.c().row(0).transpose();
  dd_ = discrete_.d()(0, 0);
  b_ = parameters_.law.b().col(0);
  c_ = parameters_.law.c().row(0).transpose();
  d_ = parameters_.law.d()(0, 0);
  if (parameters_.anti_windup == LtiAntiWindup::kHanus) {
    if (dd_ == 0.0) {
      reject("hanus anti-windup needs D_d != 0 for the sampled law; the " +
             std::string(lti::to_string(parameters_.discretization.method)) +
             " discretization has D_d = 0; use tustin, or clamping or none");
    }
    hanus_d_ = bd_ / dd_;
    hanus_c_ = b_ / d_;
  } else {
    hanus_d_ = Eigen::VectorXd::Zero(n);
    hanus_c_ = Eigen::VectorXd::Zero(n);
  }
  // σ: the sign of the DC gain, or of D when the DC gain is 0 or infinite.
  const double dc = parameters_.law.dcgain()(0, 0);
  gain_sign_ = std::isfinite(dc) && dc != 0.0 ? (dc > 0.0 ? 1.0 : -1.0) : (d_ < 0.0 ? -1.0 : 1.0);
  x_ = Eigen::VectorXd::Zero(n);
  next_ = Eigen::VectorXd::Zero(n);
  reset({});
}

void LtiController::reset(const ControllerInit& init) {
  check_controller_init(init, parameters_.u_min, parameters_.u_max, "LtiController::reset");
  x_.setZero();
  bias_ = init.bumpless ? init.output - dd_ * (init.reference - init.measurement) : 0.0;
  diagnostics_ = Diagnostics{};
}

double LtiController::update(const ControllerInput& input) {
  check_controller_input(input, "LtiController::update");
  const double r = input.reference;
  const double y = input.measurement;
  const double e = r - y;
  const double v = cd_.dot(x_) + dd_ * e + bias_;
  const double u = clamp_output(v, parameters_.u_min, parameters_.u_max);
  const OutputMode mode = mode_of(v, e);
  if (!mode.holding) {
    next_.noalias() = discrete_.a() * x_;
    next_ += bd_ * e;
    if (parameters_.anti_windup == LtiAntiWindup::kHanus) next_ += hanus_d_ * (u - v);
    x_.swap(next_);
  }
  diagnostics_.error = e;
  diagnostics_.record_output(v, u);
  diagnostics_.integration_stopped = mode.holding;
  return u;
}

std::unique_ptr<Controller> LtiController::clone() const {
  return std::make_unique<LtiController>(*this);
}

void LtiController::continuous_initial_state(const ControllerInit& init,
                                             std::span<double> xc) const {
  check_controller_init(init, parameters_.u_min, parameters_.u_max,
                        "LtiController::continuous_initial_state");
  const int n = parameters_.law.nstates();
  for (int i = 0; i < n; ++i) xc[static_cast<std::size_t>(i)] = 0.0;
  // The continuous law's own D: v(0) = D e0 + b = u0.
  xc[static_cast<std::size_t>(n)] =
      init.bumpless ? init.output - d_ * (init.reference - init.measurement) : 0.0;
}

double LtiController::continuous_unsaturated(double r, double y, const double* xc) const {
  const int n = parameters_.law.nstates();
  const Eigen::Map<const Eigen::VectorXd> x(xc, n);
  return c_.dot(x) + d_ * (r - y) + xc[n];
}

double LtiController::continuous_evaluate(double r, double y, const double* xc, double v,
                                          OutputMode mode, double* dxc) const {
  const LtiControllerParameters& p = parameters_;
  const int n = p.law.nstates();
  const double u = mode.saturation > 0 ? p.u_max : (mode.saturation < 0 ? p.u_min : v);
  const Eigen::Map<const Eigen::VectorXd> x(xc, n);
  Eigen::Map<Eigen::VectorXd> dx(dxc, n);
  if (mode.holding) {
    dx.setZero();
  } else {
    dx.noalias() = p.law.a() * x;
    dx += b_ * (r - y);
    if (p.anti_windup == LtiAntiWindup::kHanus) dx += hanus_c_ * (u - v);
  }
  dxc[n] = 0.0;
  return u;
}

}  // namespace hevctl::control
