// SPDX-License-Identifier: GPL-3.0-or-later
// The drive-quality figures of a nonlinear run (study::drive_metrics): present for the speed
// loops, absent for the throttle experiment; the closed-throttle limit against a profile whose
// braking no closed throttle can deliver (analytic a_min from the vehicle model's forces).
#include "hevctl/study/drive_metrics.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/plant/parameter_sets.h"
#include "hevctl/plant/vehicle_model.h"

namespace hevctl::study {
namespace {

TEST(DriveMetrics, PaperScenarioHasFiguresTheThrottleExperimentNone) {
  Scenario s;  // the PID cascade on the paper's profile at 10 deg
  const PreparedScenario prepared(s);
  const ScenarioRun run = prepared.run();
  const std::optional<DriveMetrics> d = drive_metrics(prepared, run, prepared.parameters());
  ASSERT_TRUE(d.has_value());
  // The paper's PID holds the profile within 2 mph (its limit cycle is about 0.4 m/s): no
  // excursion; the driven distance is within 1 % of the target's.
  EXPECT_EQ(d->quality.tolerance.violations, 0);
  EXPECT_LT(std::abs(d->quality.ratings.dr_pct), 1.0);
  EXPECT_GT(d->quality.ratings.rmsse_mps, 0.0);
  EXPECT_EQ(d->closed_throttle.unreachable_time_s, 0.0);  // its decelerations are gentle

  Scenario throttle;
  hevctl::study::set_option(throttle, "profile", "throttle-sine");
  const PreparedScenario p2(throttle);
  EXPECT_FALSE(drive_metrics(p2, p2.run(), p2.parameters()).has_value());
}

TEST(DriveMetrics, BrakingBeyondTheClosedThrottleIsReported) {
  // 20 m/s for 10 s, then to 0 in 2 s (-10 m/s^2), then standing. On a flat road the closed
  // throttle decelerates at most at a_min(V) = (F_e1(0, V) - F_res(V, 0))/m: -6.7 m/s^2 at
  // 20 m/s for Table 1's nominal car (idle-as-braking, F_i = 6400 N, m = 1000 kg), fading to
  // almost nothing at standstill.
  const std::filesystem::path csv = std::filesystem::temp_directory_path() /
                                    ("hevctl_drive_metrics_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(csv);
    out << "t,v_ref\n0,20\n10,20\n12,0\n20,0\n";
  }
  Scenario s;
  hevctl::study::set_option(s, "profile", csv.string());
  hevctl::study::set_option(s, "grade", "none");
  const PreparedScenario prepared(s);
  const ScenarioRun run = prepared.run();
  std::filesystem::remove(csv);
  ASSERT_EQ(run.result.status, sim::RunStatus::kOk) << run.result.message;
  const std::optional<DriveMetrics> d = drive_metrics(prepared, run, prepared.parameters());
  ASSERT_TRUE(d.has_value());
  const plant::Parameters& p = prepared.parameters();
  const plant::VehicleModel vehicle(p, {});
  const double a_min_20 = (vehicle.min_engine_force(20.0) - vehicle.resistance(20.0, 0.0)) / p.m;
  ASSERT_GT(a_min_20, -10.0);  // the closed throttle cannot brake at 10 m/s^2
  // The 2 s of -10 m/s^2 are beyond it, as one interval, on the 10 ms log grid; the largest
  // shortfall is where the fade has taken the braking force away, at the lowest v_ref of the
  // ramp's grid.
  EXPECT_EQ(d->closed_throttle.intervals, 1);
  EXPECT_NEAR(d->closed_throttle.unreachable_time_s, 2.0, 0.011);
  double shortfall = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double v = 20.0 - 10.0 * (0.01 * k);
    shortfall = std::max(shortfall,
                         (vehicle.min_engine_force(v) - vehicle.resistance(v, 0.0)) / p.m + 10.0);
  }
  EXPECT_NEAR(d->closed_throttle.max_shortfall_mps2, shortfall, 1e-9);
  EXPECT_LT(d->closed_throttle.min_speed_mps, 0.0);  // it rolls back a little at the stop
}

}  // namespace
}  // namespace hevctl::study
