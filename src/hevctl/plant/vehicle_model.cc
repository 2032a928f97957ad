// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/vehicle_model.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"

namespace hevctl::plant {
namespace {

using core::format_ten_digits;

constexpr double kOpenAngle = std::numbers::pi / 2.0;

}  // namespace

std::string to_string(EngineMap map) { return std::string(core::name_of(kEngineMapNames, map)); }

EngineMap engine_map_from_string(std::string_view name) {
  return core::parse_name(kEngineMapNames, name, "engine map");
}

std::string to_string(RollingResistance model) {
  return std::string(core::name_of(kRollingResistanceNames, model));
}

RollingResistance rolling_resistance_from_string(std::string_view name) {
  return core::parse_name(kRollingResistanceNames, name, "rolling-resistance model");
}

void validate(const VehicleOptions& options) {
  if (!std::isfinite(options.v_eps) || !(options.v_eps > 0.0)) {
    throw std::invalid_argument("VehicleOptions: v_eps = " + format_ten_digits(options.v_eps) +
                                " must be finite and > 0 (m/s)");
  }
  if (!std::isfinite(options.regen_force) || !(options.regen_force >= 0.0)) {
    throw std::invalid_argument(
        "VehicleOptions: regen_force = " + format_ten_digits(options.regen_force) +
        " must be finite and >= 0 (N)");
  }
}

VehicleModel::VehicleModel(const Parameters& p, const VehicleOptions& options)
    : p_(p), options_(options) {
  validate(p_);
  validate(options_);
  inv_m_ = 1.0 / p_.m;
  inv_tau_e_ = 1.0 / p_.tau_e;
  mg_ = p_.m * p_.g;
  damp_ = p_.b_w / p_.r_tire;
}

double VehicleModel::fade_slope(double v) const {
  const double t = std::tanh(v / options_.v_eps);
  return 3.0 * t * t * (1.0 - t * t) / options_.v_eps;
}

double VehicleModel::engine_offset(double v) const {
  switch (options_.engine_map) {
    case EngineMap::kAsWritten:
      return p_.F_i;
    case EngineMap::kIdleAsBraking:
      return -p_.F_i * fade(v);
    case EngineMap::kRegenerative:
      return p_.F_i - options_.regen_force * fade(v);
  }
  return p_.F_i;
}

double VehicleModel::engine_offset_slope(double v) const {
  switch (options_.engine_map) {
    case EngineMap::kAsWritten:
      return 0.0;
    case EngineMap::kIdleAsBraking:
      return -p_.F_i * fade_slope(v);
    case EngineMap::kRegenerative:
      return -options_.regen_force * fade_slope(v);
  }
  return 0.0;
}

double VehicleModel::engine_map(double theta, double v) const {
  return engine_offset(v) + p_.gamma * std::sqrt(theta > 0.0 ? theta : 0.0);
}

double VehicleModel::engine_map_slope(double theta) const {
  if (theta < 0.0) return 0.0;
  if (!(theta > 0.0)) return std::numeric_limits<double>::infinity();
  return 0.5 * p_.gamma / std::sqrt(theta);
}

double VehicleModel::max_engine_force(double v) const {
  return engine_offset(v) + p_.gamma * std::sqrt(kOpenAngle);
}

double VehicleModel::throttle_for_force(double force, double v) const {
  const double root = (force - engine_offset(v)) / p_.gamma;
  if (!(root >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double theta = root * root;
  if (theta > kOpenAngle) {
    // Accept the rounding of force = max_engine_force(v).
    if (force <= max_engine_force(v)) return kOpenAngle;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return theta;
}

double VehicleModel::rolling_force(double v, double beta) const {
  const double base = p_.mu * mg_ * std::cos(beta);
  return options_.rolling == RollingResistance::kSmooth ? base * fade(v) : base;
}

double VehicleModel::resistance(double v, double beta) const {
  return rolling_force(v, beta) + p_.alpha * v * std::abs(v) + damp_ * v + mg_ * std::sin(beta);
}

double VehicleModel::resistance_speed_slope(double v, double beta) const {
  const double rolling = options_.rolling == RollingResistance::kSmooth
                             ? p_.mu * mg_ * std::cos(beta) * fade_slope(v)
                             : 0.0;
  return rolling + 2.0 * p_.alpha * std::abs(v) + damp_;
}

double VehicleModel::resistance_grade_slope(double v, double beta) const {
  const double rolling_factor = options_.rolling == RollingResistance::kSmooth ? fade(v) : 1.0;
  return -p_.mu * mg_ * std::sin(beta) * rolling_factor + mg_ * std::cos(beta);
}

void VehicleModel::derivatives(const double* x, double theta, double beta, double* dxdt) const {
  GradeTrig grade;
  grade.set(beta);
  derivatives(x, theta, grade, dxdt);
}

void VehicleModel::derivatives(const State& x, double theta, double beta, State& dxdt) const {
  const double in[kStateSize] = {x.v, x.f_e};
  double out[kStateSize];
  derivatives(in, theta, beta, out);
  dxdt.v = out[kSpeed];
  dxdt.f_e = out[kForce];
}

}  // namespace hevctl::plant
