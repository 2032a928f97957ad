// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/throttle_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"

namespace hevctl::plant {
namespace {

using core::format_ten_digits;

[[noreturn]] void reject(const char* name, double value, const char* requirement) {
  throw std::invalid_argument(std::string("ThrottleOptions: ") + name + " = " +
                              format_ten_digits(value) + " " + requirement);
}

}  // namespace

std::string to_string(ManifoldPressureModel model) {
  return std::string(core::name_of(kManifoldPressureModelNames, model));
}

ManifoldPressureModel manifold_pressure_model_from_string(std::string_view name) {
  return core::parse_name(kManifoldPressureModelNames, name, "manifold-pressure model");
}

void validate(const ThrottleOptions& options) {
  if (!std::isfinite(options.atmospheric_pressure) || !(options.atmospheric_pressure > 0.0)) {
    reject("atmospheric_pressure", options.atmospheric_pressure, "must be finite and > 0 (Pa)");
  }
  if (!std::isfinite(options.idle_pressure_ratio) || options.idle_pressure_ratio < 0.0 ||
      options.idle_pressure_ratio > 1.0) {
    reject("idle_pressure_ratio", options.idle_pressure_ratio, "must be in [0, 1]");
  }
  if (!std::isfinite(options.stop_stiffness) || !(options.stop_stiffness > 0.0)) {
    reject("stop_stiffness", options.stop_stiffness, "must be finite and > 0 (N m/rad)");
  }
  if (!std::isfinite(options.stop_damping_ratio) || !(options.stop_damping_ratio >= 0.0)) {
    reject("stop_damping_ratio", options.stop_damping_ratio, "must be finite and >= 0");
  }
  if (options.lumped) {
    if (!std::isfinite(options.lumped->J) || !(options.lumped->J > 0.0)) {
      reject("lumped.J", options.lumped->J, "must be finite and > 0 (kg m^2)");
    }
    if (!std::isfinite(options.lumped->B) || !(options.lumped->B >= 0.0)) {
      reject("lumped.B", options.lumped->B, "must be finite and >= 0 (N m s/rad)");
    }
  }
}

ThrottleModel::ThrottleModel(const Parameters& p, const ThrottleOptions& options)
    : p_(p), options_(options) {
  validate(p_);
  validate(options_);
  const LumpedMechanics jb = options_.lumped ? *options_.lumped : derived_lumped_mechanics(p_);
  j_ = jb.J;
  b_ = jb.B;
  inv_l_a_ = 1.0 / p_.L_a;
  inv_j_ = 1.0 / j_;
  k_sp_ = p_.K_sp;
  theta_0_ = p_.theta_0;
  airflow_gain_ = options_.manifold == ManifoldPressureModel::kNone
                      ? 0.0
                      : p_.R_af * std::numbers::pi * p_.R_p * p_.R_p *
                            options_.atmospheric_pressure * (1.0 - options_.idle_pressure_ratio);
  stop_k_ = options_.stop_stiffness;
  stop_c_ = 2.0 * options_.stop_damping_ratio * std::sqrt(stop_k_ * j_);
}

double ThrottleModel::pressure_drop(double theta) const {
  if (options_.manifold == ManifoldPressureModel::kNone) return 0.0;
  return options_.atmospheric_pressure * (1.0 - options_.idle_pressure_ratio) *
         (1.0 - std::sin(theta));
}

double ThrottleModel::pressure_drop_slope(double theta) const {
  if (options_.manifold == ManifoldPressureModel::kNone) return 0.0;
  return -options_.atmospheric_pressure * (1.0 - options_.idle_pressure_ratio) * std::cos(theta);
}

double ThrottleModel::airflow_torque_slope(double theta) const {
  // d/dθ [(1 − sin θ) cos²θ] = −cos³θ − 2 sin θ cos θ (1 − sin θ)
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  return airflow_gain_ * (-c * c * c - 2.0 * s * c * (1.0 - s));
}

void ThrottleModel::stop_torque_slopes(double theta, double omega, double& d_theta,
                                       double& d_omega) const {
  d_theta = 0.0;
  d_omega = 0.0;
  if (theta < kClosedAngle) {
    if (stop_k_ * (kClosedAngle - theta) - stop_c_ * omega > 0.0) {
      d_theta = -stop_k_;
      d_omega = -stop_c_;
    }
  } else if (theta > kOpenAngle) {
    if (stop_k_ * (theta - kOpenAngle) + stop_c_ * omega > 0.0) {
      d_theta = -stop_k_;
      d_omega = -stop_c_;
    }
  }
}

StopContact ThrottleModel::stop_contact(double theta, double omega) const {
  if (theta < kClosedAngle && stop_k_ * (kClosedAngle - theta) - stop_c_ * omega > 0.0) {
    return StopContact::kClosed;
  }
  if (theta > kOpenAngle && stop_k_ * (theta - kOpenAngle) + stop_c_ * omega > 0.0) {
    return StopContact::kOpen;
  }
  return StopContact::kNone;
}

double ThrottleModel::stop_torque(double theta, double omega, StopContact contact) const {
  switch (contact) {
    case StopContact::kClosed:
      return stop_k_ * (kClosedAngle - theta) - stop_c_ * omega;
    case StopContact::kOpen:
      return -(stop_k_ * (theta - kOpenAngle) + stop_c_ * omega);
    case StopContact::kNone:
      break;
  }
  return 0.0;
}

std::array<double, 4> ThrottleModel::stop_surfaces(double theta, double omega) const {
  return {theta - kClosedAngle, stop_k_ * (kClosedAngle - theta) - stop_c_ * omega,
          theta - kOpenAngle, stop_k_ * (theta - kOpenAngle) + stop_c_ * omega};
}

void ThrottleModel::derivatives(const double* x, double e_a, StopContact contact,
                                double* dxdt) const {
  derivatives_with_stop(x, e_a, stop_torque(x[kAngle], x[kRate], contact), dxdt);
}

void ThrottleModel::derivatives(const State& x, double e_a, State& dxdt) const {
  const double in[kStateSize] = {x.i_a, x.theta, x.omega};
  double out[kStateSize];
  derivatives(in, e_a, out);
  dxdt.i_a = out[kCurrent];
  dxdt.theta = out[kAngle];
  dxdt.omega = out[kRate];
}

ThrottleModel::Hold ThrottleModel::hold(double theta) const {
  if (!std::isfinite(theta) || theta < kClosedAngle || theta > kOpenAngle) {
    throw std::invalid_argument("ThrottleModel::hold: theta = " + format_ten_digits(theta) +
                                " rad must be in [0, pi/2]");
  }
  const double i_a = (spring_torque(theta) + airflow_torque(theta)) / (p_.N * p_.K_t);
  return {i_a, p_.R_a * i_a};
}

}  // namespace hevctl::plant
