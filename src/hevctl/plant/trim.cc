// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/trim.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"

namespace hevctl::plant {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHalfPi = std::numbers::pi / 2.0;
constexpr double kDegree = std::numbers::pi / 180.0;

std::string format(const char* spec, double x) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, spec, x);
  return buffer;
}

using core::format_ten_digits;

void check_speed(double speed, const char* caller) {
  if (!std::isfinite(speed) || speed < 0.0) {
    throw std::invalid_argument(std::string(caller) + ": speed = " + format_ten_digits(speed) +
                                " m/s must be finite and >= 0");
  }
}

std::string grades_text(const GradeRange& range) {
  if (range.empty) return "no grade in (-90, 90) deg";
  return "grades from " + format("%.2f", range.lo / kDegree) + " to " +
         format("%.2f", range.hi / kDegree) + " deg";
}

}  // namespace

std::string to_string(TrimStatus status) {
  return std::string(core::name_of(kTrimStatusNames, status));
}

GradeRange feasible_grades(const HevModel& model, double speed) {
  check_speed(speed, "feasible_grades");
  const VehicleModel& vehicle = model.vehicle();
  const Parameters& p = model.parameters();
  const double mg = p.m * p.g;
  // resistance(V, β) = c cos β + mg sin β + rest(V) = H sin(β + φ) + rest(V).
  const double c = vehicle.rolling_force(speed, 0.0);
  const double rest = vehicle.resistance(speed, 0.0) - c;
  const double h = std::hypot(c, mg);
  const double phi = std::atan2(c, mg);
  const double q_lo = (vehicle.min_engine_force(speed) - rest) / h;
  const double q_hi = (vehicle.max_engine_force(speed) - rest) / h;
  // On −π/2 < β <= π/2 − φ, sin(β + φ) runs from −cos φ up to 1.
  const double floor = -std::cos(phi);
  if (q_lo > 1.0 || q_hi < floor) return {kNaN, kNaN, true};
  const double lo = q_lo <= floor ? -kHalfPi : std::asin(q_lo) - phi;
  const double hi = q_hi >= 1.0 ? kHalfPi : std::asin(q_hi) - phi;
  return {lo, hi, false};
}

TrimResult trim(const HevModel& model, double speed, double grade) {
  check_speed(speed, "trim");
  if (!std::isfinite(grade) || !(std::abs(grade) < kHalfPi)) {
    throw std::invalid_argument("trim: grade = " + format_ten_digits(grade) +
                                " rad must be finite with |grade| < pi/2");
  }
  const VehicleModel& vehicle = model.vehicle();
  TrimResult r;
  r.speed = speed;
  r.grade = grade;
  r.required_force = vehicle.resistance(speed, grade);
  r.min_force = vehicle.min_engine_force(speed);
  r.max_force = vehicle.max_engine_force(speed);
  r.grades = feasible_grades(model, speed);
  r.state.fill(kNaN);
  r.input = {kNaN, grade};

  const std::string where =
      "V = " + format("%.6g", speed) + " m/s, grade = " + format("%.6g", grade / kDegree) + " deg";
  const std::string map = "engine map '" + to_string(vehicle.options().engine_map) + "'";
  const double theta = vehicle.throttle_for_force(r.required_force, speed);
  if (std::isnan(theta)) {
    r.status = r.required_force < r.min_force ? TrimStatus::kClosedThrottleTooStrong
                                              : TrimStatus::kWideOpenTooWeak;
    const char* why = r.status == TrimStatus::kClosedThrottleTooStrong
                          ? "its closed-throttle force exceeds the resistance, so the car "
                            "accelerates with the throttle shut"
                          : "the resistance exceeds its wide-open force, so the car slows down "
                            "at full throttle";
    r.message = "no steady state at " + where + " with theta in [0, pi/2]: the road needs " +
                format("%.1f", r.required_force) + " N but the " + map + " delivers " +
                format("%.1f", r.min_force) + " N to " + format("%.1f", r.max_force) +
                " N at this speed (" + why + "); this speed can be held on " +
                grades_text(r.grades);
    return r;
  }

  const ThrottleModel::Hold hold = model.throttle().hold(theta);
  r.status = TrimStatus::kFeasible;
  r.state[HevModel::kCurrent] = hold.i_a;
  r.state[HevModel::kAngle] = theta;
  r.state[HevModel::kRate] = 0.0;
  r.state[HevModel::kSpeed] = speed;
  r.state[HevModel::kForce] = vehicle.engine_map(theta, speed);
  r.input.e_a = hold.e_a;
  r.message = "steady state at " + where + " (" + map + "): theta = " + format("%.6g", theta) +
              " rad, F_e = " + format("%.6g", r.state[HevModel::kForce]) +
              " N, i_a = " + format("%.6g", hold.i_a) + " A, e_a = " + format("%.6g", hold.e_a) +
              " V";
  return r;
}

}  // namespace hevctl::plant
