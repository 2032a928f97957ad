// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/trim.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hevctl::plant {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

HevModel model_with(TableColumn column, EngineMap map) {
  HevOptions options;
  options.vehicle.engine_map = map;
  return HevModel(table1_parameters(column), options);
}

const EngineMap kMaps[] = {EngineMap::kAsWritten, EngineMap::kIdleAsBraking,
                           EngineMap::kRegenerative};
const TableColumn kColumns[] = {TableColumn::kLower, TableColumn::kNominal, TableColumn::kUpper};
const char* column_name(TableColumn c) {
  return c == TableColumn::kLower ? "lower" : c == TableColumn::kUpper ? "upper" : "nominal";
}
// The paper's scenario (Section 6): 20, 32 and 24 m/s; grade 10° (Fig. 2) or random with
// variance π/10 rad² clipped to Table 1's ±30°, so every grade in [−30°, 30°] occurs.
const double kSpeeds[] = {20.0, 24.0, 32.0};
const double kGradesDeg[] = {-30.0, -10.0, 0.0, 10.0, 30.0};

TEST(Trim, ResidualCertificateAtTheScenario) {
  // At each feasible trim every derivative of the nonlinear model vanishes up to the rounding
  // of its largest term: |dx_i/dt| <= 64 ε · (largest term of row i). Row scales: eq (5)
  // e_a/L_a; eq (6) (spring torque ~1.3 N m)/J; eq (18) (m g + F_e)/m; eq (19) F_e/τ_e.
  for (TableColumn column : kColumns) {
    for (EngineMap map : kMaps) {
      const HevModel model = model_with(column, map);
      const Parameters& p = model.parameters();
      for (double v : kSpeeds) {
        for (double grade_deg : kGradesDeg) {
          const TrimResult r = trim(model, v, grade_deg * kDeg);
          if (!r.feasible()) continue;
          SCOPED_TRACE(r.message);
          HevModel::State dx;
          model.derivatives(r.state, r.input, dx);
          const double f_e = std::abs(r.state[HevModel::kForce]);
          const double j = model.throttle().lumped().J;
          EXPECT_LE(std::abs(dx[HevModel::kCurrent]), 64 * kEps * (1 + r.input.e_a) / p.L_a);
          EXPECT_EQ(dx[HevModel::kAngle], 0.0);
          EXPECT_LE(std::abs(dx[HevModel::kRate]), 64 * kEps * 2.0 / j);
          EXPECT_LE(std::abs(dx[HevModel::kSpeed]), 64 * kEps * (p.m * p.g + f_e) / p.m);
          EXPECT_LE(std::abs(dx[HevModel::kForce]), 64 * kEps * (p.gamma + f_e) / p.tau_e);
          const double theta = r.state[HevModel::kAngle];
          EXPECT_GE(theta, 0.0);
          EXPECT_LE(theta, kPi / 2.0);
        }
      }
    }
  }
}

TEST(Trim, NominalIdleAsBrakingHandValues) {
  // Reference, by hand (Table 1 nominal, idle-as-braking, V = 20 m/s, β = 10°):
  //   resistance = 107.8 cos 10° + 0.48·400 + 0.5·20 + 9800 sin 10° = 2009.9 N,
  //   θ* = ((2009.9 + 6400)/12500)² = 0.45265 rad,
  //   i_a* = (0.4 (θ* + π/2) + T_a(θ*))/0.4, e_a* = 2 i_a*.
  const HevModel model(nominal_parameters());
  const TrimResult r = trim(model, 20.0, 10.0 * kDeg);
  ASSERT_TRUE(r.feasible()) << r.message;
  const double resistance =
      107.8 * std::cos(10 * kDeg) + 192.0 + 10.0 + 9800.0 * std::sin(10 * kDeg);
  EXPECT_NEAR(r.required_force, resistance, 1e-9);
  EXPECT_NEAR(r.required_force, 2009.9, 0.05);
  const double theta = std::pow((resistance + 6400.0) / 12500.0, 2);
  EXPECT_NEAR(r.state[HevModel::kAngle], theta, 1e-13);
  EXPECT_NEAR(theta, 0.45265, 5e-6);
  const double i_a = (0.4 * (theta + kPi / 2.0) + model.throttle().airflow_torque(theta)) / 0.4;
  EXPECT_NEAR(r.state[HevModel::kCurrent], i_a, 1e-13);
  EXPECT_NEAR(r.input.e_a, 2.0 * i_a, 1e-12);
  EXPECT_EQ(r.state[HevModel::kRate], 0.0);
  EXPECT_EQ(r.state[HevModel::kSpeed], 20.0);
  EXPECT_THAT(r.message, HasSubstr("steady state at V = 20 m/s, grade = 10 deg"));
}

// The closed-form grade threshold of the map as written, written out independently:
// m g (μ cos β + sin β) = F_i − α V² − b_w V/r  ⇒  β = asin(q/√(1+μ²)) − atan μ,
// q = (F_i − α V² − b_w V/r)/(m g).
double as_written_threshold_deg(const Parameters& p, double v) {
  const double q = (p.F_i - p.alpha * v * v - p.b_w * v / p.r_tire) / (p.m * p.g);
  return (std::asin(q / std::sqrt(1 + p.mu * p.mu)) - std::atan(p.mu)) / kDeg;
}

// FINDING — the engine map as written (eq 20, F_i = 6400 N) cannot hold the paper's scenario:
// at closed throttle it already delivers more force than the road needs at every Table 1
// grade. The car can be held at 20/24/32 m/s only on grades of at least (nominal)
// 38.60°/37.95°/36.33°, (lower) 45.88°/45.07°/43.05°, (upper) 34.54°/33.97°/32.54°, all
// steeper than Table 1's 30°. The reference thresholds are the closed form above, to 0.01°.
TEST(Trim, AsWrittenMapIsInfeasibleForTheScenario) {
  const double printed[3][3] = {
      {45.88, 45.07, 43.05}, {38.60, 37.95, 36.33}, {34.54, 33.97, 32.54}};
  for (int c = 0; c < 3; ++c) {
    const HevModel model = model_with(kColumns[c], EngineMap::kAsWritten);
    for (int s = 0; s < 3; ++s) {
      const double v = kSpeeds[s];
      SCOPED_TRACE(std::string(column_name(kColumns[c])) + " " + std::to_string(v));
      const GradeRange range = feasible_grades(model, v);
      ASSERT_FALSE(range.empty);
      EXPECT_NEAR(range.lo / kDeg, as_written_threshold_deg(model.parameters(), v), 1e-9);
      EXPECT_NEAR(range.lo / kDeg, printed[c][s], 0.005);
      EXPECT_EQ(range.hi, kPi / 2.0);  // F_i + γ√(π/2) > m g: every uphill grade is reachable
      for (double grade_deg : kGradesDeg) {
        const TrimResult r = trim(model, v, grade_deg * kDeg);
        EXPECT_EQ(r.status, TrimStatus::kClosedThrottleTooStrong) << r.message;
        EXPECT_GT(r.min_force, r.required_force);
      }
      // Just past the threshold it becomes feasible (at θ ≈ 0).
      const TrimResult at = trim(model, v, range.lo + 1e-9);
      EXPECT_TRUE(at.feasible()) << at.message;
      EXPECT_LT(at.state[HevModel::kAngle], 1e-12);
    }
  }
  const TrimResult r = trim(model_with(TableColumn::kNominal, EngineMap::kAsWritten), 20.0, 0.0);
  EXPECT_EQ(to_string(r.status), "closed_throttle_too_strong");
  EXPECT_THAT(
      r.message,
      HasSubstr("no steady state at V = 20 m/s, grade = 0 deg with theta in [0, pi/2]: the road "
                "needs 309.8 N but the engine map 'as-written' delivers 6400.0 N to 22066.4 N"));
  EXPECT_THAT(r.message, HasSubstr("grades from 38.60 to 90.00 deg"));
}

// FINDING — the feasibility table of the scenario (speeds 20/24/32 m/s × grades −30°…30°) per
// engine map and Table 1 column, from the closed-form grade windows (feasible_grades, which
// the trims above certify):
//   as-written:       infeasible everywhere (closed throttle too strong, see above).
//   idle-as-braking:  feasible everywhere; windows (nominal) [−42.98°, 67.02°] at 20 m/s,
//                     [−43.67°, 65.73°] at 24, [−45.44°, 62.71°] at 32; (lower) from
//                     [−51.08°, 68.40°]; (upper) [−38.63°, 66.19°] … [−40.77°, 62.28°].
//   regenerative (F_regen = 12800 N): nominal = idle-as-braking; lower feasible up to
//                     42.9°…40.2°; UPPER infeasible at −30° for 20 and 24 m/s (window starts
//                     at −28.59° and −29.12°), because 7300 − 12800 = −5500 N is not enough
//                     braking for the 1250 kg car downhill.
// Hence the default: idle-as-braking.
TEST(Trim, ScenarioFeasibilityTable) {
  struct Window {
    double lo, hi;
  };
  // [column][speed] windows in degrees, from the closed form, to 0.01°.
  const Window idle[3][3] = {{{-51.08, 68.40}, {-51.98, 66.88}, {-54.34, 63.39}},
                             {{-42.98, 67.02}, {-43.67, 65.73}, {-45.44, 62.71}},
                             {{-38.63, 66.19}, {-39.23, 65.02}, {-40.77, 62.28}}};
  const Window regen[3][3] = {{{-90.0, 42.94}, {-90.0, 42.17}, {-90.0, 40.24}},
                              {{-42.98, 67.02}, {-43.67, 65.73}, {-45.44, 62.71}},
                              {{-28.59, 90.0}, {-29.12, 90.0}, {-30.48, 90.0}}};
  std::string table =
      "map              column   V[m/s]  feasible grades [deg]   at -30 -10 0 10 30\n";
  for (EngineMap map : kMaps) {
    for (int c = 0; c < 3; ++c) {
      const HevModel model = model_with(kColumns[c], map);
      for (int s = 0; s < 3; ++s) {
        const double v = kSpeeds[s];
        const GradeRange range = feasible_grades(model, v);
        char line[160];
        std::snprintf(line, sizeof line, "%-16s %-8s %6.0f  [%7.2f, %6.2f]        ",
                      to_string(map).c_str(), column_name(kColumns[c]), v, range.lo / kDeg,
                      range.hi / kDeg);
        table += line;
        for (double grade_deg : kGradesDeg) {
          const TrimResult r = trim(model, v, grade_deg * kDeg);
          table += r.feasible() ? "  ok" : "  --";
          // The trim agrees with the window.
          const bool inside = grade_deg * kDeg >= range.lo && grade_deg * kDeg <= range.hi;
          EXPECT_EQ(r.feasible(), inside) << r.message;
          if (map == EngineMap::kIdleAsBraking) {
            EXPECT_TRUE(r.feasible()) << r.message;
          }
        }
        table += "\n";
        if (map == EngineMap::kIdleAsBraking) {
          EXPECT_NEAR(range.lo / kDeg, idle[c][s].lo, 0.005);
          EXPECT_NEAR(range.hi / kDeg, idle[c][s].hi, 0.005);
        } else if (map == EngineMap::kRegenerative) {
          EXPECT_NEAR(range.lo / kDeg, regen[c][s].lo, 0.005);
          EXPECT_NEAR(range.hi / kDeg, regen[c][s].hi, 0.005);
        }
      }
    }
  }
  std::printf("%s", table.c_str());
  // The default map is the one under which the scenario is feasible.
  EXPECT_EQ(HevOptions{}.vehicle.engine_map, EngineMap::kIdleAsBraking);
  const TrimResult r =
      trim(model_with(TableColumn::kUpper, EngineMap::kRegenerative), 20.0, -30.0 * kDeg);
  EXPECT_EQ(r.status, TrimStatus::kClosedThrottleTooStrong);
}

// FINDING — inside Table 1's parameter BOX (not just its three columns) the scenario is not
// always feasible even with idle-as-braking: the corner m = 1250 kg, μ = 0.012, α = 0.56,
// b_w = 0.04, r_tire = 0.05 m, γ = 10000, F_i = 7300 needs 6851 N at 32 m/s up 30° but gets at
// most −7300 + 10000 √(π/2) = 5233 N; and m = 1250 with F_i = 5500 cannot brake enough down
// 30°. A Monte Carlo over the box must expect infeasible samples on steep grades.
TEST(Trim, BoxCornersCanBeInfeasible) {
  Parameters p = upper_parameters();
  p.r_tire = 0.05;
  p.gamma = 10000.0;
  const TrimResult up = trim(HevModel(p), 32.0, 30.0 * kDeg);
  EXPECT_EQ(up.status, TrimStatus::kWideOpenTooWeak);
  EXPECT_NEAR(up.required_force, 6851.1, 0.5);
  EXPECT_NEAR(up.max_force, -7300.0 + 10000.0 * std::sqrt(kPi / 2.0), 1e-9);
  EXPECT_THAT(up.message, HasSubstr("the resistance exceeds its wide-open force"));
  p = upper_parameters();
  p.F_i = 5500.0;
  p.mu = 0.010;
  p.alpha = 0.40;
  p.b_w = 0.03;
  const TrimResult down = trim(HevModel(p), 20.0, -30.0 * kDeg);
  EXPECT_EQ(down.status, TrimStatus::kClosedThrottleTooStrong) << down.message;
}

TEST(Trim, BadRequestsThrowWithTheValue) {
  const HevModel model(nominal_parameters());
  auto message = [&](double v, double grade) {
    try {
      (void)trim(model, v, grade);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_THAT(message(-1.0, 0.0), HasSubstr("trim: speed = -1 m/s must be finite and >= 0"));
  EXPECT_THAT(message(std::nan(""), 0.0), HasSubstr("speed = nan"));
  EXPECT_THAT(message(20.0, 95.0 * kDeg), HasSubstr("grade = 1.658062789 rad must be finite"));
  EXPECT_THAT(message(20.0, kPi / 2.0), HasSubstr("|grade| < pi/2"));
  EXPECT_THROW((void)feasible_grades(model, -3.0), std::invalid_argument);
  // Standstill is a valid request: with the faded braking F_e1(0, 0) = 0 and the smooth
  // rolling resistance zero, the car stands on a level road with the throttle closed.
  const TrimResult r = trim(model, 0.0, 0.0);
  ASSERT_TRUE(r.feasible()) << r.message;
  EXPECT_EQ(r.state[HevModel::kAngle], 0.0);
}

}  // namespace
}  // namespace hevctl::plant
