// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::sim {
namespace {

struct Loop {
  plant::HevModel model;
  control::PidController outer;
  control::PidController inner;
};

Loop paper_loop(const plant::Parameters& p, const plant::HevOptions& options = {}) {
  const control::PiTuning pi = control::tune_throttle_pi(p);
  return {plant::HevModel(p, options), control::PidController(control::paper_pid_parameters()),
          control::PidController(control::pi_parameters(pi))};
}

ClosedLoopOptions with_solver(IntegratorMethod method, double rk4_step = 1e-3, double rtol = 1e-6) {
  ClosedLoopOptions o;
  o.integrator.method = method;
  o.integrator.rk4.step = rk4_step;
  o.integrator.cvode.rtol = rtol;
  return o;
}

// `o` in the continuous realization (the laws integrated with the plant).
ClosedLoopOptions continuous_realization(ClosedLoopOptions o) {
  o.realization = LoopRealization::kContinuous;
  return o;
}

TEST(ClosedLoop, HoldsTrimWhenNothingChanges) {
  // Certificate: started at the trim of 20 m/s on a 10° grade with a constant reference, the
  // loop stays there (the trim is an equilibrium and the controllers start bumpless).
  Loop l = paper_loop(plant::nominal_parameters());
  const ReferenceProfile flat(PiecewiseLinear({0.0, 5.0}, {20.0, 20.0}), "flat");
  ClosedLoopOptions o = with_solver(IntegratorMethod::kRk4);
  o.t_final = 5.0;
  const ClosedLoopResult r =
      simulate(l.model, LoopLaws{&l.outer, &l.inner}, flat, GradeProfile::constant_deg(10.0), o);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  EXPECT_LT(std::abs(r.final_error), 1e-6);
  EXPECT_LT(r.integral.iae, 1e-5);
}

TEST(ClosedLoop, PaperScenarioIsTrackedAndSolversAgree) {
  // The paper's drive profile on a 10° grade with PID (Kp 9, Ki 0.1, Kd 0.3) and the tuned PI.
  // Reference: RK4 at h = 0.1 ms (fourth order: error ~1e-4 of the 1-ms run's).
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](const ClosedLoopOptions& o) {
    Loop l = paper_loop(p);
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0), o);
  };
  const ClosedLoopResult fine = run(with_solver(IntegratorMethod::kRk4, 1e-4));
  const ClosedLoopResult rk4 = run(with_solver(IntegratorMethod::kRk4, 1e-3));
  const ClosedLoopResult cvode = run(with_solver(IntegratorMethod::kCvodeBdf, 1e-3, 1e-6));
  for (const ClosedLoopResult* r : {&fine, &rk4, &cvode})
    ASSERT_EQ(r->status, RunStatus::kOk) << r->message;
  EXPECT_GT(fine.integral.iae, 0.0);
  EXPECT_NEAR(rk4.integral.iae, fine.integral.iae, 1e-3 * fine.integral.iae);
  EXPECT_NEAR(cvode.integral.iae, fine.integral.iae, 1e-3 * fine.integral.iae);
  EXPECT_NEAR(rk4.integral.ise, fine.integral.ise, 1e-3 * fine.integral.ise);
  EXPECT_NEAR(cvode.integral.ise, fine.integral.ise, 1e-3 * fine.integral.ise);
  // The log-based trapezoid cross-check agrees with the exact quadrature to the log's accuracy.
  EXPECT_NEAR(integral_metrics(fine.trajectory).iae, fine.integral.iae, 2e-2 * fine.integral.iae);
  // With the paper's Kp = 9 rad/(m/s) the outer loop saturates θ_ref between its limits (a
  // limit cycle of a few m/s around the reference, see docs/paper-notes.md); the speed still
  // stays within 3.5 m/s of the reference throughout.
  for (std::size_t i = 0; i < fine.trajectory.size(); ++i) {
    EXPECT_LT(std::abs(fine.trajectory.v[i] - fine.trajectory.v_ref[i]), 3.5)
        << fine.trajectory.t[i];
  }
  EXPECT_EQ(fine.trajectory.size(), 2001u);
}

TEST(ClosedLoop, DefaultSampledIntegratorMatchesATightRunOfTheSameLoop) {
  // Issue 14's accuracy target for the default: the sampled 1-ms loop integrated by
  // sim::sampled_loop_integrator() (Bogacki–Shampine at rtol 1e-3) gives IAE and ISE within
  // 1e-6 relative of the same sampled loop integrated by Dormand–Prince at rtol 1e-11
  // (measured 2e-7), at about one step and 4.3 right-hand sides a sample.
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](const IntegratorOptions& integrator) {
    Loop l = paper_loop(p);
    ClosedLoopOptions o;
    o.integrator = integrator;
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0), o);
  };
  IntegratorOptions tight;
  tight.method = IntegratorMethod::kDopri5;
  tight.erk.rtol = 1e-11;
  tight.erk.atol = 1e-13;
  const ClosedLoopResult reference = run(tight);
  const ClosedLoopResult fast = run(sampled_loop_integrator());
  ASSERT_EQ(reference.status, RunStatus::kOk) << reference.message;
  ASSERT_EQ(fast.status, RunStatus::kOk) << fast.message;
  EXPECT_NEAR(fast.integral.iae, reference.integral.iae, 1e-6 * reference.integral.iae);
  EXPECT_NEAR(fast.integral.ise, reference.integral.ise, 1e-6 * reference.integral.ise);
  EXPECT_NEAR(fast.step.overshoot_pct, reference.step.overshoot_pct, 1e-3);
  EXPECT_LT(fast.counters.steps, 22'000);  // 20 000 samples
  EXPECT_LT(fast.counters.rhs_evals, 4.5 * 20'000);
  // The tight run is of the same loop: its IAE differs from the continuous realization's
  // (20.40) by the zero-order hold's effect, not by the integrator's error.
  EXPECT_NEAR(reference.integral.iae, 20.4288342, 1e-6 * 20.43);
}

TEST(ClosedLoop, SteadyStartBeyondTheControllersReachIsAnInfeasibleStart) {
  // A spring four times as stiff needs about 14 V to hold the trim angle, beyond the inner
  // PI's ±12 V: the bumpless start cannot exist, which is a status (a Monte Carlo sample that
  // draws such a corner is counted, not fatal), in both realizations.
  plant::Parameters p = plant::nominal_parameters();
  p.K_sp *= 4.0;
  Loop l = paper_loop(p);
  for (const bool continuous : {false, true}) {
    ClosedLoopOptions o;
    o.integrator = continuous ? continuous_loop_integrator() : sampled_loop_integrator();
    const ClosedLoopResult r =
        continuous ? simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                              GradeProfile::constant_deg(10.0), continuous_realization(o))
                   : simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                              GradeProfile::constant_deg(10.0), o);
    EXPECT_EQ(r.status, RunStatus::kInfeasibleStart) << continuous;
    EXPECT_NE(r.message.find("outside the limits"), std::string::npos) << r.message;
  }
}

TEST(ClosedLoop, ContinuousRealizationApproachesTheSampledLoop) {
  // The 1-ms sampled PID/PI differ from their continuous realization by O(h): the continuous
  // run (CVODE, tight) and the sampled run agree on IAE to a few per cent, and the continuous
  // run is solver-independent (CVODE rtol 1e-6 vs 1e-9 to 0.1 %).
  const plant::Parameters p = plant::nominal_parameters();
  auto continuous = [&](double rtol) {
    Loop l = paper_loop(p);
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0),
                    continuous_realization(with_solver(IntegratorMethod::kCvodeBdf, 1e-3, rtol)));
  };
  const ClosedLoopResult c6 = continuous(1e-6);
  const ClosedLoopResult c9 = continuous(1e-9);
  ASSERT_EQ(c6.status, RunStatus::kOk) << c6.message;
  ASSERT_EQ(c9.status, RunStatus::kOk) << c9.message;
  EXPECT_NEAR(c6.integral.iae, c9.integral.iae, 1e-3 * c9.integral.iae);
  Loop l = paper_loop(p);
  const ClosedLoopResult sampled =
      simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
               GradeProfile::constant_deg(10.0), with_solver(IntegratorMethod::kRk4, 2.5e-4));
  ASSERT_EQ(sampled.status, RunStatus::kOk) << sampled.message;
  EXPECT_NEAR(c9.integral.iae, sampled.integral.iae, 0.05 * sampled.integral.iae);
  // Far fewer right-hand-side evaluations than the sampled loop's restarts every millisecond.
  EXPECT_LT(c6.counters.rhs_evals, 100000);
}

TEST(ClosedLoop, ContinuousRowsComeFromDenseOutputOnTheLogGrid) {
  // The continuous realization logs from CVODE's dense output without stopping at the rows:
  // the rows lie on the grid k·h·log_every up to t_final, and a row's speed agrees with a run
  // whose t_final is that row's time (where the solver does stop) to the tolerance.
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](double t_final) {
    Loop l = paper_loop(p);
    ClosedLoopOptions o = with_solver(IntegratorMethod::kCvodeBdf, 1e-3, 1e-8);
    o.t_final = t_final;
    o.log_every = 7;  // 7 ms: the rows do not coincide with the reference's breakpoints
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0), continuous_realization(o));
  };
  const ClosedLoopResult full = run(9.0);
  ASSERT_EQ(full.status, RunStatus::kOk) << full.message;
  const std::size_t rows = full.trajectory.size();
  ASSERT_EQ(rows, 1287U);  // t = 0, 7 ms, ..., 8.995 s (1286 rows), then t_final = 9 s
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    EXPECT_NEAR(full.trajectory.t[i], 0.007 * static_cast<double>(i), 1e-12);
  }
  EXPECT_DOUBLE_EQ(full.trajectory.t.back(), 9.0);
  EXPECT_DOUBLE_EQ(full.t_end, 9.0);
  const std::size_t probe = 1000;  // t = 7.0 s, inside the hold at 32 m/s
  const ClosedLoopResult stopped = run(full.trajectory.t[probe]);
  ASSERT_EQ(stopped.status, RunStatus::kOk) << stopped.message;
  EXPECT_NEAR(full.trajectory.v[probe], stopped.trajectory.v.back(), 1e-5);
  EXPECT_NEAR(full.trajectory.theta[probe], stopped.trajectory.theta.back(), 1e-5);
}

TEST(ClosedLoop, EventLocatedContinuousRunAgreesWithIntegrationAcrossTheSwitches) {
  // The continuous realization integrated piecewise with its switches located as events
  // (the default) and across the switches (locate_events = false) is the same model: the
  // metrics agree to the tolerance's level, with the tight event-located run (rtol 1e-10) as
  // the reference. The event sequence is the model's, not the solver's: the same number of
  // mode changes at rtol 1e-6 and 1e-10 (the paper's PID drives θ_ref bang-bang between
  // its limits: about 12 switches per 2.2-s cycle of the limit cycle).
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](double rtol, bool events) {
    Loop l = paper_loop(p);
    ClosedLoopOptions o = with_solver(IntegratorMethod::kCvodeBdf, 1e-3, rtol);
    o.locate_events = events;
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0), continuous_realization(o));
  };
  const ClosedLoopResult tight = run(1e-10, true);
  const ClosedLoopResult located = run(1e-6, true);
  const ClosedLoopResult across = run(1e-6, false);
  for (const ClosedLoopResult* r : {&tight, &located, &across})
    ASSERT_EQ(r->status, RunStatus::kOk) << r->message;
  const IntegralMetrics& ref = tight.integral;
  for (const ClosedLoopResult* r : {&located, &across}) {
    EXPECT_NEAR(r->integral.iae, ref.iae, 2e-5 * ref.iae);
    EXPECT_NEAR(r->integral.ise, ref.ise, 2e-5 * ref.ise);
    EXPECT_NEAR(r->integral.itae, ref.itae, 2e-5 * ref.itae);
    EXPECT_NEAR(r->integral.effort_abs, ref.effort_abs, 2e-5 * ref.effort_abs);
    EXPECT_NEAR(r->integral.effort_sq, ref.effort_sq, 2e-5 * ref.effort_sq);
    EXPECT_NEAR(r->integral.throttle_travel, ref.throttle_travel, 2e-5 * ref.throttle_travel);
    EXPECT_NEAR(r->final_error, tight.final_error, 1e-4);
  }
  EXPECT_EQ(located.events, tight.events);
  EXPECT_GT(located.events, 100);
  EXPECT_LT(located.events, 160);
  EXPECT_EQ(across.events, 0);
  EXPECT_EQ(located.trajectory.size(), across.trajectory.size());
  // The rows agree too: to 5e-4 m/s, i.e. 1.6e-5 of 30 m/s, rtol 1e-6's error accumulated over
  // 20 s of a loop that is never at rest.
  double worst = 0.0;
  for (std::size_t i = 0; i < located.trajectory.size(); ++i) {
    worst = std::max(worst, std::abs(located.trajectory.v[i] - tight.trajectory.v[i]));
  }
  EXPECT_LT(worst, 5e-4);
}

// A route's grade by distance (an elevation profile with a knot every 40 m): the continuous
// realization restarts where the vehicle reaches each knot (the distance travelled is a state;
// the knot is a root of x − x_i), once per knot passed, on Dormand–Prince and CVODE. The runs
// at rtol 1e-7 agree with a tight one (1e-10) to 1e-3: this loop's metrics converge slowly
// with the tolerance on a hilly road (measured 7e-4 at 1e-7, 5e-5 at 1e-8 and 2e-6 at 1e-9 for
// Dormand–Prince, the same with and without the restarts: β is continuous at the knots and
// only its slope jumps, which the error control also absorbs).
TEST(ClosedLoop, ContinuousRunRestartsAtTheKnotsOfAGradeByDistance) {
  std::string csv = "x,altitude_m\n";
  for (int i = 0; i <= 20; ++i) {
    const double x = 40.0 * i;
    csv += std::to_string(x) + "," + std::to_string(15.0 * std::sin(x / 150.0)) + "\n";
  }
  const GradeProfile route = parse_grade_csv(csv, "route.csv");
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](IntegratorMethod method, double rtol) {
    Loop l = paper_loop(p);
    ClosedLoopOptions o = with_solver(method, 1e-3, rtol);
    o.integrator.erk.rtol = rtol;
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(), route,
                    continuous_realization(o));
  };
  const ClosedLoopResult tight = run(IntegratorMethod::kDopri5, 1e-10);
  ASSERT_EQ(tight.status, RunStatus::kOk) << tight.message;
  const double travelled = [&] {
    double x = 0.0;  // the trapezoidal distance of the logged speed, to find the knots passed
    for (std::size_t i = 1; i < tight.trajectory.size(); ++i)
      x += 0.5 * (tight.trajectory.v[i] + tight.trajectory.v[i - 1]) *
           (tight.trajectory.t[i] - tight.trajectory.t[i - 1]);
    return x;
  }();
  const long knots_passed = static_cast<long>(std::floor(travelled / 40.0));
  ASSERT_GT(knots_passed, 5);
  EXPECT_EQ(tight.grade_restarts, knots_passed);
  for (const IntegratorMethod method : {IntegratorMethod::kDopri5, IntegratorMethod::kCvodeBdf}) {
    const ClosedLoopResult r = run(method, 1e-7);
    ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
    EXPECT_EQ(r.grade_restarts, knots_passed) << to_string(method);
    EXPECT_NEAR(r.integral.iae, tight.integral.iae, 1e-3 * tight.integral.iae) << to_string(method);
    EXPECT_NEAR(r.integral.ise, tight.integral.ise, 2e-3 * tight.integral.ise) << to_string(method);
  }
}

TEST(ClosedLoop, EventLocatedStandingStartFindsTheClosedStop) {
  // From rest (θ = ω = 0, on the closed stop's boundary, where the spring pushes the plate
  // into the stop at once) the event-located run starts in contact and agrees with the run
  // across the switches.
  const plant::Parameters p = plant::nominal_parameters();
  auto run = [&](bool events) {
    Loop l = paper_loop(p);
    ClosedLoopOptions o = with_solver(IntegratorMethod::kCvodeBdf, 1e-3, 1e-8);
    o.start = StartMode::kStanding;
    o.t_final = 8.0;
    o.locate_events = events;
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                    GradeProfile::constant_deg(10.0), continuous_realization(o));
  };
  const ClosedLoopResult located = run(true);
  const ClosedLoopResult across = run(false);
  ASSERT_EQ(located.status, RunStatus::kOk) << located.message;
  ASSERT_EQ(across.status, RunStatus::kOk) << across.message;
  EXPECT_NEAR(located.integral.iae, across.integral.iae, 1e-4 * across.integral.iae);
  // Never deeper in the closed stop than its resting penetration under the spring.
  for (double theta : located.trajectory.theta) EXPECT_GT(theta, -1e-3);
}

TEST(ClosedLoop, SampleObserverSeesEverySampleAndTheOuterController) {
  // 2 s at 1 ms: the hook runs at t_k = 0, 1 ms, ..., 2 s (2001 samples), after the outer PID's
  // update, so its diagnostics carry the gains of the paper's PID (Kp 9, Ki 0.1, Kd 0.3).
  const plant::Parameters p = plant::nominal_parameters();
  Loop l = paper_loop(p);
  ClosedLoopOptions o = with_solver(IntegratorMethod::kRk4, 2.5e-4);
  o.t_final = 2.0;
  long calls = 0;
  double last_t = -1.0;
  double kp = 0.0;
  o.on_sample = [&](double t, std::span<const double> x, const control::Controller* outer) {
    ++calls;
    last_t = t;
    EXPECT_EQ(x.size() >= static_cast<std::size_t>(plant::HevModel::kStateSize), true);
    ASSERT_NE(outer, nullptr);
    kp = outer->diagnostics().kp;
  };
  const ClosedLoopResult r = simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                                      GradeProfile::constant_deg(10.0), o);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  EXPECT_EQ(calls, 2001);
  EXPECT_DOUBLE_EQ(last_t, 2.0);
  EXPECT_DOUBLE_EQ(kp, 9.0);
}

TEST(ClosedLoop, InfeasibleStartIsAStatus) {
  // Engine map as written: 6400 N at closed throttle exceeds the resistance at 20 m/s on 10°.
  plant::HevOptions options;
  options.vehicle.engine_map = plant::EngineMap::kAsWritten;
  Loop l = paper_loop(plant::nominal_parameters(), options);
  const ClosedLoopResult r = simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                                      GradeProfile::constant_deg(10.0), ClosedLoopOptions{});
  EXPECT_EQ(r.status, RunStatus::kInfeasibleStart);
  EXPECT_NE(r.message.find("steady"), std::string::npos) << r.message;
}

TEST(ClosedLoop, ThrottleTracksTheSineOfFig7) {
  const plant::Parameters p = plant::nominal_parameters();
  Loop l = paper_loop(p);
  ClosedLoopOptions o = with_solver(IntegratorMethod::kRk4);
  o.t_final = 10.0;
  const ReferenceProfile sine = throttle_sine_reference();
  const ClosedLoopResult r =
      simulate(l.model, LoopLaws{nullptr, &l.inner}, sine, GradeProfile::none(), o);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  // Independent linear check: after the transient the tracking error of the 0.5 Hz, 0.7 rad sine
  // is |S(jw)| times the amplitude, S = 1/(1 + C G) of the tuned PI on eq (16) (lti). The
  // nonlinear throttle's stiffness is K_sp + dT_a/dθ rather than eq (16)'s 2 K_sp, so agreement
  // is expected to ~20 %, not exactly.
  double worst = 0.0;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    if (r.trajectory.t[i] < 4.0) continue;
    worst = std::max(worst, std::abs(r.trajectory.theta[i] - r.trajectory.theta_ref[i]));
  }
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const double w = 2.0 * M_PI * 0.5;
  const double linear = 0.7 * std::abs(1.0 / (1.0 + pi.loop.freqresp(w)));
  EXPECT_NEAR(worst, linear, 0.2 * linear);
}

TEST(ClosedLoop, BrakeFrictionSticksWhileItsCapacitySufficesAndSlipsBeyond) {
  // Analytic: a_f = clamp(a_0 + V/τ, ±a_cmd) (BrakeOptions). At rest with a_0 inside the
  // capacity the brake cancels a_0 (dV/dt = 0); just off rest the speed decays as −V/τ; moving
  // or overloaded it is kinetic friction of the full capacity, opposing the motion.
  constexpr double tau = 0.05;
  EXPECT_DOUBLE_EQ(brake_deceleration(-1.6, 0.0, 8.0, tau), -1.6);
  EXPECT_DOUBLE_EQ(-0.0 - brake_deceleration(0.0, 0.01, 8.0, tau), -0.01 / tau);
  EXPECT_DOUBLE_EQ(brake_deceleration(0.3, 10.0, 8.0, tau), 8.0);
  EXPECT_DOUBLE_EQ(brake_deceleration(-0.3, -10.0, 8.0, tau), -8.0);
  EXPECT_DOUBLE_EQ(brake_deceleration(-9.0, 0.0, 8.0, tau), -8.0);  // a grade it cannot hold
  EXPECT_DOUBLE_EQ(brake_deceleration(5.0, 0.0, 0.0, tau), 0.0);    // released
  BrakeOptions bad;
  bad.max_deceleration = -1.0;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

TEST(ClosedLoop, FrictionBrakeHoldsTheStandstillWithoutThrottleChatter) {
  // Idle 3 s, up to 8 m/s, cruise, down to rest at 15 s, idle to 25 s, on a 5° climb, with the
  // paper's PID cascade from standstill. Without a brake the car rolls back at the start and
  // cannot come to rest after the stop (the closed throttle's force fades at standstill); with
  // the friction brake and its standstill hold it does not move during either idle and the
  // throttle stays on its closed stop there.
  const ReferenceProfile cycle(
      PiecewiseLinear({0.0, 3.0, 8.0, 12.0, 15.0, 25.0}, {0.0, 0.0, 8.0, 8.0, 0.0, 0.0}), "stop");
  const GradeProfile climb = GradeProfile::constant_deg(5.0);
  auto run = [&](bool brake) {
    const plant::Parameters p = plant::nominal_parameters();
    control::PidParameters outer = control::paper_pid_parameters();
    if (brake) outer.u_min = -BrakeOptions{}.demand_span;
    Loop l{plant::HevModel(p), control::PidController(outer),
           control::PidController(control::pi_parameters(control::tune_throttle_pi(p)))};
    ClosedLoopOptions o;
    o.start = StartMode::kStanding;
    o.t_final = 25.0;
    o.log_every = 1;
    o.brake.enabled = brake;
    return simulate(l.model, LoopLaws{&l.outer, &l.inner}, cycle, climb, o);
  };
  auto extremes = [](const ClosedLoopResult& r, double t0, double t1, const auto& column) {
    double lo = INFINITY;
    double hi = -INFINITY;
    for (std::size_t i = 0; i < r.trajectory.t.size(); ++i) {
      if (r.trajectory.t[i] < t0 || r.trajectory.t[i] > t1) continue;
      lo = std::min(lo, column[i]);
      hi = std::max(hi, column[i]);
    }
    return std::pair{lo, hi};
  };
  const ClosedLoopResult braked = run(true);
  ASSERT_EQ(braked.status, RunStatus::kOk) << braked.message;
  EXPECT_EQ(braked.brake_holds, 2);
  const auto [v_lo0, v_hi0] = extremes(braked, 0.0, 3.0, braked.trajectory.v);
  EXPECT_GT(v_lo0, -1e-9);
  EXPECT_LT(v_hi0, 1e-9);
  const auto [v_lo, v_hi] = extremes(braked, 18.0, 25.0, braked.trajectory.v);
  EXPECT_GT(v_lo, -1e-4);
  EXPECT_LT(v_hi, 1e-4);
  const auto [th_lo, th_hi] = extremes(braked, 18.0, 25.0, braked.trajectory.theta);
  EXPECT_LT(th_hi, 1e-3);  // on the closed stop: no chatter
  // e_a's total variation: the inner PI holds the plate at its stop (2.44 V against the
  // return spring's preload) and creeps by 4 mV over 7 s as it integrates the stop's 14 µrad
  // penetration; a chattering throttle would add volts per reversal.
  double variation = 0.0;
  for (std::size_t i = 1; i < braked.trajectory.t.size(); ++i) {
    if (braked.trajectory.t[i - 1] >= 18.0) {
      variation += std::abs(braked.trajectory.e_a[i] - braked.trajectory.e_a[i - 1]);
    }
  }
  EXPECT_LT(variation, 0.01);
  // The cycle is still followed: the drive between the idles tracks within 1 m/s.
  const auto [cruise_lo, cruise_hi] = extremes(braked, 11.0, 12.0, braked.trajectory.v);
  EXPECT_NEAR(cruise_lo, 8.0, 1.0);
  EXPECT_NEAR(cruise_hi, 8.0, 1.0);
  EXPECT_GT(braked.braking_time_s, 10.0);  // both idles, at least

  const ClosedLoopResult free = run(false);
  ASSERT_EQ(free.status, RunStatus::kOk) << free.message;
  EXPECT_EQ(free.brake_holds, 0);
  EXPECT_EQ(free.braking_time_s, 0.0);
  EXPECT_LT(extremes(free, 0.0, 3.0, free.trajectory.v).first, -0.1);  // rolls back
  const auto [f_lo, f_hi] = extremes(free, 18.0, 25.0, free.trajectory.v);
  EXPECT_GT(f_hi - f_lo, 0.1);  // does not come to rest
}

TEST(ClosedLoop, TheContinuousRealizationRefusesTheBrake) {
  Loop l = paper_loop(plant::nominal_parameters());
  ClosedLoopOptions o;
  o.brake.enabled = true;
  EXPECT_THROW(simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                        GradeProfile::none(), continuous_realization(o)),
               std::invalid_argument);
}

TEST(ClosedLoop, RejectsBadOptions) {
  Loop l = paper_loop(plant::nominal_parameters());
  ClosedLoopOptions o;
  o.sample_period = 0.0;
  EXPECT_THROW(simulate(l.model, LoopLaws{&l.outer, &l.inner}, paper_drive_profile(),
                        GradeProfile::none(), o),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::sim
