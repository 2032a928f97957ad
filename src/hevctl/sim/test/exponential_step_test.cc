// SPDX-License-Identifier: GPL-3.0-or-later
// ClosedLoopOptions::exponential_plant (sim/exponential_step.h) against a tight Dormand–Prince
// run of the same sampled loop, next to the default Bogacki–Shampine: the PID cascade with the
// friction brake on an excerpt of WLTC class 3b (HEVCTL_EXP_SECONDS=1800: the whole cycle).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/cycles.h"

namespace hevctl::sim {
namespace {

double excerpt_seconds() {
  const char* s = std::getenv("HEVCTL_EXP_SECONDS");
  return s != nullptr ? std::stod(s) : 300.0;
}

// The CLI's cycle run (BM_WltcPidCascade/1, /3): the PID cascade with the friction brake,
// standing start, every sample logged; the PI tuned on the nominal plant.
ClosedLoopResult wltc_run(const IntegratorOptions& integrator, bool exponential, double seconds,
                          const plant::Parameters& p = plant::nominal_parameters()) {
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(plant::nominal_parameters());
  ClosedLoopOptions o;
  o.integrator = integrator;
  o.start = StartMode::kStanding;
  o.t_final = seconds;
  o.brake.enabled = true;
  o.log_every = 1;
  o.exponential_plant = exponential;
  control::PidParameters speed = control::paper_pid_parameters();
  speed.u_min = -o.brake.demand_span;
  control::PidController outer(speed);
  control::PidController inner(control::pi_parameters(pi));
  return simulate(model, LoopLaws{&outer, &inner}, drive_cycle(DriveCycle::kWltc3b),
                  GradeProfile::none(), o);
}

struct Deviation {
  double iae_rel, ise_rel, travel_rel, rmsse_abs, speed_max, angle_max, t_speed, t_angle, speed_rms,
      angle_rms;
};

double rmsse(const ClosedLoopResult& r) {
  double s = 0.0;
  const Trajectory& tr = r.trajectory;
  for (std::size_t i = 0; i < tr.v.size(); ++i)
    s += (tr.v_ref[i] - tr.v[i]) * (tr.v_ref[i] - tr.v[i]);
  return std::sqrt(s / static_cast<double>(tr.v.size()));
}

Deviation deviation(const ClosedLoopResult& a, const ClosedLoopResult& ref) {
  Deviation d{};
  d.iae_rel = std::abs(a.integral.iae - ref.integral.iae) / ref.integral.iae;
  d.ise_rel = std::abs(a.integral.ise - ref.integral.ise) / ref.integral.ise;
  d.travel_rel = std::abs(a.integral.throttle_travel - ref.integral.throttle_travel) /
                 ref.integral.throttle_travel;
  d.rmsse_abs = std::abs(rmsse(a) - rmsse(ref));
  const Trajectory& ta = a.trajectory;
  const Trajectory& tr = ref.trajectory;
  EXPECT_EQ(ta.v.size(), tr.v.size());
  for (std::size_t i = 0; i < std::min(ta.v.size(), tr.v.size()); ++i) {
    d.speed_rms += (ta.v[i] - tr.v[i]) * (ta.v[i] - tr.v[i]);
    d.angle_rms += (ta.theta[i] - tr.theta[i]) * (ta.theta[i] - tr.theta[i]);
    if (std::abs(ta.v[i] - tr.v[i]) > d.speed_max) {
      d.speed_max = std::abs(ta.v[i] - tr.v[i]);
      d.t_speed = ta.t[i];
    }
    if (std::abs(ta.theta[i] - tr.theta[i]) > d.angle_max) {
      d.angle_max = std::abs(ta.theta[i] - tr.theta[i]);
      d.t_angle = ta.t[i];
    }
  }
  d.speed_rms = std::sqrt(d.speed_rms / static_cast<double>(ta.v.size()));
  d.angle_rms = std::sqrt(d.angle_rms / static_cast<double>(ta.v.size()));
  return d;
}

void print(const char* name, const ClosedLoopResult& r, const Deviation& d) {
  std::printf(
      "%-8s IAE %.9g rel %.2e, ISE rel %.2e, travel rel %.2e, RMSSE %.6g diff %.2e, max |dV| "
      "%.2e m/s (t %.3f), max |dtheta| %.2e rad (t %.3f); rms |dV| %.2e, |dtheta| %.2e; %ld steps "
      "(%ld exponential), %ld rhs\n",
      name, r.integral.iae, d.iae_rel, d.ise_rel, d.travel_rel, rmsse(r), d.rmsse_abs, d.speed_max,
      d.t_speed, d.angle_max, d.t_angle, d.speed_rms, d.angle_rms, r.counters.steps,
      r.exponential_steps, r.counters.rhs_evals);
}

TEST(ExponentialPlant, WltcExcerptAgreesWithATightRunAsWellAsTheDefault) {
  // Table 1's nominal, lower and upper plants (the PI tuned on the nominal one, as in the
  // Monte Carlo): against dopri5 at rtol 1e-10, the exponential step does as well as the
  // default bs32 (within a factor 2 and 1e-6; the lower column's loop amplifies either's
  // errors to 1e-4 of the IAE), and takes more than 90 % of the samples.
  const double seconds = excerpt_seconds();
  IntegratorOptions tight;
  tight.method = IntegratorMethod::kDopri5;
  tight.erk.rtol = 1e-10;
  tight.erk.atol = 1e-12;
  const std::array<const char*, 3> names = {"nominal", "lower", "upper"};
  const std::array<plant::Parameters, 3> params = {
      plant::nominal_parameters(), plant::lower_parameters(), plant::upper_parameters()};
  for (std::size_t i = 0; i < params.size(); ++i) {
    SCOPED_TRACE(names[i]);
    const ClosedLoopResult ref = wltc_run(tight, false, seconds, params[i]);
    const ClosedLoopResult bs32 = wltc_run(sampled_loop_integrator(), false, seconds, params[i]);
    const ClosedLoopResult expo = wltc_run(sampled_loop_integrator(), true, seconds, params[i]);
    ASSERT_EQ(ref.status, RunStatus::kOk) << ref.message;
    ASSERT_EQ(bs32.status, RunStatus::kOk) << bs32.message;
    ASSERT_EQ(expo.status, RunStatus::kOk) << expo.message;
    const Deviation db = deviation(bs32, ref);
    const Deviation de = deviation(expo, ref);
    std::printf("%s\n", names[i]);
    print("bs32", bs32, db);
    print("exp", expo, de);
    EXPECT_LT(de.iae_rel, 2.0 * db.iae_rel + 1e-6);
    EXPECT_LT(de.ise_rel, 2.0 * db.ise_rel + 1e-6);
    EXPECT_LT(de.rmsse_abs, 2.0 * db.rmsse_abs + 1e-6);
    EXPECT_LT(de.speed_rms, 2.0 * db.speed_rms + 1e-6);
    EXPECT_LT(de.angle_rms, 2.0 * db.angle_rms + 1e-6);
    EXPECT_GT(static_cast<double>(expo.exponential_steps), 0.9 * seconds / 1e-3);
    EXPECT_EQ(expo.brake_holds, bs32.brake_holds);
  }
}

TEST(ExponentialPlant, ConvergesToTheTightRunAsTheToleranceTightens) {
  // The exponential step's error estimate and the integrator that takes the samples it
  // rejects share rtol: both tighten together (below 1e-5 the difference reaches the loop's
  // own sensitivity, for bs32 too).
  const double seconds = std::min(excerpt_seconds(), 120.0);
  IntegratorOptions tight;
  tight.method = IntegratorMethod::kDopri5;
  tight.erk.rtol = 1e-10;
  tight.erk.atol = 1e-12;
  const ClosedLoopResult ref = wltc_run(tight, false, seconds);
  ASSERT_EQ(ref.status, RunStatus::kOk) << ref.message;
  double last_rms = 1.0;
  for (const double rtol : {1e-3, 1e-4, 1e-5}) {
    IntegratorOptions o = sampled_loop_integrator();
    o.erk.rtol = rtol;
    const ClosedLoopResult r = wltc_run(o, true, seconds);
    ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
    const Deviation d = deviation(r, ref);
    const std::string name = "exp " + std::to_string(rtol).substr(0, 7);
    print(name.c_str(), r, d);
    EXPECT_LT(d.speed_rms, 0.5 * last_rms);
    last_rms = d.speed_rms;
    if (rtol == 1e-5) {
      EXPECT_LT(d.iae_rel, 2e-7);
    }
  }
}

}  // namespace
}  // namespace hevctl::sim
