// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/ode.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/sim/ode/test/stiff_test_system.h"
#include "hevctl/sim/profiles.h"

namespace hevctl::sim {
namespace {

using ::testing::HasSubstr;
using testing::StiffTestSystem;
using ::testing::ThrowsMessage;

// ---- RK4 convergence order ---------------------------------------------------------------
// The classical RK4 has global error C h⁴ + O(h⁵) (Hairer–Nørsett–Wanner I, Section II.3), so
// halving h divides the error by 2⁴ = 16 up to an O(h) relative correction; the ratios below
// are taken where that correction is under 10 %, hence the band [14.5, 17.5].

double rk4_decay_error(double h) {
  const double x0 = 1.0;
  Rk4Integrator rk4(1, 0.0, {&x0, 1}, {.step = h});
  const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
  EXPECT_TRUE(rk4.advance_to(f, 1.0).ok());
  return std::abs(rk4.state()[0] - std::exp(-1.0));  // exact: e^{-t}
}

TEST(Rk4, ConvergenceOrderFourOnExponentialDecay) {
  const std::vector<double> h = {0.1, 0.05, 0.025, 0.0125};
  for (std::size_t i = 0; i + 1 < h.size(); ++i) {
    const double ratio = rk4_decay_error(h[i]) / rk4_decay_error(h[i + 1]);
    EXPECT_GT(ratio, 14.5) << "h = " << h[i];
    EXPECT_LT(ratio, 17.5) << "h = " << h[i];
  }
}

double rk4_oscillator_error(double h) {
  // x'' = -ω² x, x(0) = 1, x'(0) = 0: x = cos ωt, x' = -ω sin ωt; one period.
  const double w = 2.0 * std::numbers::pi;
  const std::array<double, 2> x0 = {1.0, 0.0};
  Rk4Integrator rk4(2, 0.0, x0, {.step = h});
  const auto f = [w](double, const double* x, double* dx) {
    dx[0] = x[1];
    dx[1] = -w * w * x[0];
  };
  EXPECT_TRUE(rk4.advance_to(f, 1.0).ok());
  return std::hypot(rk4.state()[0] - 1.0, rk4.state()[1] / w);
}

TEST(Rk4, ConvergenceOrderFourOnLinearOscillator) {
  const std::vector<double> h = {1.0 / 40, 1.0 / 80, 1.0 / 160, 1.0 / 320};
  for (std::size_t i = 0; i + 1 < h.size(); ++i) {
    const double ratio = rk4_oscillator_error(h[i]) / rk4_oscillator_error(h[i + 1]);
    EXPECT_GT(ratio, 14.5) << "h = " << h[i];
    EXPECT_LT(ratio, 17.5) << "h = " << h[i];
  }
}

TEST(Rk4, DividesEachIntervalIntoEqualStepsAndCounts) {
  const double x0 = 1.0;
  Rk4Integrator rk4(1, 0.0, {&x0, 1}, {.step = 0.001});
  const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
  std::vector<double> ends;
  const auto observe = [&](double, double t_end) { ends.push_back(t_end); };
  ASSERT_TRUE(rk4.advance_to(f, 0.0025, observe).ok());
  ASSERT_EQ(ends.size(), 3u);  // ceil(2.5) = 3 steps of 0.8333 ms
  EXPECT_DOUBLE_EQ(ends[0], 0.0025 / 3);
  EXPECT_EQ(ends[2], 0.0025);                   // the last step lands exactly on t_out
  ASSERT_TRUE(rk4.advance_to(f, 0.0035).ok());  // exactly one step of 1 ms
  EXPECT_EQ(rk4.counters().steps, 4);
  EXPECT_EQ(rk4.counters().rhs_evals, 16);
  EXPECT_EQ(rk4.time(), 0.0035);
}

TEST(Rk4, DenseOutputIsThirdOrderContinuousExtension) {
  // Hairer–Nørsett–Wanner I §II.6: the continuous extension is of order 3, so its error at
  // a step's midpoint is O(h⁴) locally; over one step from the exact value the error ratio
  // when halving h is 16 (band as above), and the end points are reproduced exactly.
  const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
  const auto midpoint_error = [&](double h) {
    const double x0 = 1.0;
    Rk4Integrator rk4(1, 0.0, {&x0, 1}, {.step = h});
    EXPECT_TRUE(rk4.advance_to(f, h).ok());
    double mid = 0.0;
    rk4.dense(0.5 * h, {&mid, 1});
    double end = 0.0;
    rk4.dense(h, {&end, 1});
    EXPECT_EQ(end, rk4.state()[0]);
    double start = 0.0;
    rk4.dense(0.0, {&start, 1});
    EXPECT_EQ(start, 1.0);
    return std::abs(mid - std::exp(-0.5 * h));
  };
  for (const double h : {0.2, 0.1, 0.05}) {
    const double ratio = midpoint_error(h) / midpoint_error(h / 2);
    EXPECT_GT(ratio, 14.5) << h;
    EXPECT_LT(ratio, 17.5) << h;
  }
  // The derivative of the extension at the step's start is f(x_n) (b_i'(0) = (1, 0, 0, 0)).
  const double x0 = 2.0;
  Rk4Integrator rk4(1, 0.0, {&x0, 1}, {.step = 0.1});
  ASSERT_TRUE(rk4.advance_to(f, 0.1).ok());
  double d0 = 0.0;
  rk4.dense(0.0, {&d0, 1}, 1);
  EXPECT_DOUBLE_EQ(d0, -2.0);
  EXPECT_THROW(rk4.dense(0.2, {&d0, 1}), std::invalid_argument);
  EXPECT_THROW(rk4.dense(0.05, {&d0, 1}, 2), std::invalid_argument);
}

// ---- CVODE on stiff problems ---------------------------------------------------------------

lti::StateSpace stiff_state_space() {
  const StiffTestSystem sys;
  Eigen::MatrixXd a(5, 5), b(5, 1), c = Eigen::MatrixXd::Identity(5, 5),
                                    d = Eigen::MatrixXd::Zero(5, 1);
  for (int i = 0; i < 5; ++i) {
    b(i, 0) = sys.b[i];
    for (int k = 0; k < 5; ++k) a(i, k) = sys.a[i][k];
  }
  return {a, b, c, d};
}

TEST(Cvode, StiffLinearSystemMatchesMatrixExponential) {
  // Reference: hevctl::lti::forced_response, exact for a constant input (ZOH discretization
  // by the matrix exponential). CVODE at rtol = 1e-9 keeps the global error within a few
  // hundred rtol of the solution's scale; the check allows 1e-6 relative per component.
  const StiffTestSystem sys;
  const std::array<double, 5> x0{};
  CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-9, .atol = 1e-12, .max_steps = 100000});
  const double u = 1.0;
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(u, x, dx); };
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(21, 0.0, 20.0);
  const Eigen::MatrixXd uu = Eigen::MatrixXd::Ones(21, 1);
  const lti::TimeResponse ref = lti::forced_response(stiff_state_space(), t, uu, {}, true);
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    ASSERT_TRUE(cv.advance_to(f, t(k)).ok());
    for (int i = 0; i < 5; ++i) {
      const double scale = ref.x.col(i).cwiseAbs().maxCoeff();
      EXPECT_NEAR(cv.state()[i], ref.x(k, i), 1e-6 * scale) << "t = " << t(k) << ", x" << i;
    }
  }
  const OdeCounters c = cv.counters();
  EXPECT_GT(c.steps, 0);
  EXPECT_GT(c.jacobian_evals, 0);
  // BDF is not limited by the −661 rad/s pole: far fewer steps than an explicit method's
  // 20 s / (2.78 / 661 rad/s) ≈ 4800 stability-limited steps at this accuracy.
  EXPECT_LT(c.steps, 3000);
}

TEST(Cvode, UserJacobianGivesSameSolutionWithFewerRhsEvaluations) {
  const StiffTestSystem sys;
  const std::array<double, 5> x0{};
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(1.0, x, dx); };
  const auto jac = [&](double, const double*, double* j) { sys.jacobian(j); };
  CvodeIntegrator fd(5, 0.0, x0, {.rtol = 1e-8, .atol = 1e-12});
  CvodeIntegrator exact(5, 0.0, x0, {.rtol = 1e-8, .atol = 1e-12});
  ASSERT_TRUE(fd.advance_to(f, 5.0).ok());
  ASSERT_TRUE(exact.advance_to(f, jac, 5.0).ok());
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(fd.state()[i], exact.state()[i], 1e-6 * (1.0 + std::abs(exact.state()[i])));
  }
  // A difference-quotient Jacobian costs n = 5 evaluations of f, counted in rhs_evals.
  EXPECT_GE(fd.counters().rhs_evals, 5 * fd.counters().jacobian_evals + fd.counters().steps);
  EXPECT_LT(exact.counters().rhs_evals, fd.counters().rhs_evals);
}

TEST(Cvode, RobertsonChemicalKinetics) {
  // The stiff Robertson problem (Robertson 1966; CVODE example cvRoberts_dns.c):
  //   y1' = −0.04 y1 + 1e4 y2 y3, y2' = 0.04 y1 − 1e4 y2 y3 − 3e7 y2², y3' = 3e7 y2²,
  // y(0) = (1, 0, 0). Reference at t = 1e11: the Bari IVP test set (Mazzia & Magherini),
  // (0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050). At rtol = 1e-10
  // over 11 decades of time we check 1e-5 relative (y1, y2) and 1e-12 absolute (y3), and
  // the conservation law y1 + y2 + y3 = 1 (a certificate, exact for the ODE).
  const auto f = [](double, const double* y, double* d) {
    d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    d[2] = 3e7 * y[1] * y[1];
    d[1] = -d[0] - d[2];
  };
  const std::array<double, 3> y0 = {1.0, 0.0, 0.0};
  CvodeIntegrator cv(3, 0.0, y0,
                     {.rtol = 1e-10, .atol_per_state = {1e-20, 1e-24, 1e-16}, .max_steps = 100000});
  // Intermediate values: SUNDIALS examples/cvode/serial/cvRoberts_dns.out (computed at
  // rtol = 1e-4, printed to 7 digits): compared to 1e-3 relative.
  const struct {
    double t, y1, y2, y3;
  } answers[] = {{0.4, 9.851641e-01, 3.386242e-05, 1.480205e-02},
                 {4.0, 9.055097e-01, 2.240338e-05, 9.446793e-02},
                 {40.0, 7.158017e-01, 9.185037e-06, 2.841892e-01},
                 {400.0, 4.505360e-01, 3.223271e-06, 5.494608e-01}};
  for (const auto& a : answers) {
    ASSERT_TRUE(cv.advance_to(f, a.t).ok());
    EXPECT_NEAR(cv.state()[0], a.y1, 1e-3 * a.y1) << a.t;
    EXPECT_NEAR(cv.state()[1], a.y2, 1e-3 * a.y2) << a.t;
    EXPECT_NEAR(cv.state()[2], a.y3, 1e-3 * a.y3) << a.t;
  }
  const OdeResult r = cv.advance_to(f, 1e11);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(cv.state()[0], 0.2083340149701255e-07, 1e-5 * 0.2083340149701255e-07);
  EXPECT_NEAR(cv.state()[1], 0.8333360770334713e-13, 1e-5 * 0.8333360770334713e-13);
  EXPECT_NEAR(cv.state()[2], 0.9999999791665050, 1e-12);
  EXPECT_NEAR(cv.state()[0] + cv.state()[1] + cv.state()[2], 1.0, 1e-12);
}

// ---- Sampled data and restarts --------------------------------------------------------------

// Drives the stiff system with the piecewise-constant test input sampled every `period`
// over [0, t_final] and returns the states at the sample instants (one row per instant).
template <class Integ>
std::vector<std::array<double, 5>> run_sampled(Integ& integ, RestartPolicy policy, double period,
                                               int samples) {
  const StiffTestSystem sys;
  InputHold hold(1);
  std::vector<std::array<double, 5>> out;
  for (int k = 0; k < samples; ++k) {
    const double t_k = k * period;
    const double u_k = testing::sampled_test_input(t_k);
    const bool changed = hold.update({&u_k, 1});
    if (k > 0 && InputHold::needs_restart(policy, changed)) integ.restart();
    const double u = hold.value()[0];
    const OdeResult r = integ.advance_to(
        [&](double, const double* x, double* dx) { sys.rhs(u, x, dx); }, (k + 1) * period);
    EXPECT_TRUE(r.ok()) << r.message;
    std::array<double, 5> x{};
    std::copy(integ.state().begin(), integ.state().end(), x.begin());
    out.push_back(x);
  }
  return out;
}

TEST(SampledData, ZeroOrderHoldMatchesExactDiscretization) {
  // Reference: lti::forced_response, the exact ZOH discretization exp([A B; 0 0] T).
  const double period = 0.01;
  const int samples = 300;  // 3 s, input moving at every sample and jumping every 0.65 s
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(samples + 1, 0.0, samples * period);
  Eigen::MatrixXd u(samples + 1, 1);
  for (int k = 0; k <= samples; ++k) u(k, 0) = testing::sampled_test_input(k * period);
  const lti::TimeResponse ref = lti::forced_response(stiff_state_space(), t, u, {}, true);
  Eigen::VectorXd scale(5);
  for (int i = 0; i < 5; ++i) scale(i) = ref.x.col(i).cwiseAbs().maxCoeff();

  const std::array<double, 5> x0{};
  const auto check = [&](const std::vector<std::array<double, 5>>& x, double rel,
                         const char* what) {
    double worst = 0.0;
    for (int k = 0; k < samples; ++k) {
      for (int i = 0; i < 5; ++i)
        worst = std::max(worst, std::abs(x[k][i] - ref.x(k + 1, i)) / scale(i));
    }
    EXPECT_LT(worst, rel) << what;
  };
  {
    CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-9, .atol = 1e-12});
    check(run_sampled(cv, RestartPolicy::kEverySample, period, samples), 1e-6, "CVODE, restart");
    EXPECT_EQ(cv.counters().restarts, samples - 1);
  }
  {
    // Without restarts the BDF history still holds the old input's derivative after each
    // jump: the first step's predictor is off by h Δf, so h must shrink to about tol/|Δf|
    // before the error test passes. That works at rtol = 1e-6 (less accurately than with
    // restarts); at rtol = 1e-9 CVODE gives up with CV_ERR_FAILURE (h ≈ 1e-9 s) — the reason
    // RestartPolicy::kNever is not the default.
    CvodeIntegrator cv(5, 0.0, x0, {.rtol = 1e-6, .atol = 1e-9});
    check(run_sampled(cv, RestartPolicy::kNever, period, samples), 1e-3, "CVODE, no restart");
    EXPECT_EQ(cv.counters().restarts, 0);
  }
  {
    // RK4 at h = 0.1 ms: h λ = 0.066 for the fastest pole, local error (hλ)⁵/120 ≈ 1e-8.
    Rk4Integrator rk4(5, 0.0, x0, {.step = 1e-4});
    check(run_sampled(rk4, RestartPolicy::kEverySample, period, samples), 1e-7, "RK4");
  }
}

TEST(SampledData, RestartAtProfileBreakpointsGivesExactPiecewiseSolution) {
  // x' = a (v_ref(t) − x), a first-order lag driven by the paper's drive profile. On a
  // segment where v_ref = u0 + s (t − t0) the exact solution is
  //   x(t) = u(t) − s/a + (x(t0) − u0 + s/a) e^{−a (t − t0)}.
  // Integrating segment by segment with a restart at each breakpoint (6, 8, 12, 14 s) must
  // reproduce it to the tolerance.
  const ReferenceProfile profile = paper_drive_profile();
  const double a = 3.0;
  const auto f = [&](double t, const double* x, double* dx) {
    dx[0] = a * (profile.value(t) - x[0]);
  };
  const auto exact = [&](double t_end) {
    double x = 20.0;
    double t0 = 0.0;
    for (double tb : {6.0, 8.0, 12.0, 14.0, 20.0}) {
      const double t1 = std::min(tb, t_end);
      const double s = profile.derivative(t0);
      const double u0 = profile.value(t0);
      x = profile.value(t1) - s / a + (x - u0 + s / a) * std::exp(-a * (t1 - t0));
      t0 = t1;
      if (t1 == t_end) break;
    }
    return x;
  };
  const double x0 = 20.0;
  CvodeIntegrator cv(1, 0.0, {&x0, 1}, {.rtol = 1e-10, .atol = 1e-10});
  double t = 0.0;
  while (t < 20.0) {
    const double t_next = std::min(20.0, profile.next_breakpoint(t));
    ASSERT_TRUE(cv.advance_to(f, t_next).ok());
    EXPECT_NEAR(cv.state()[0], exact(t_next), 1e-7) << "t = " << t_next;
    cv.restart();
    t = t_next;
  }
  EXPECT_EQ(cv.counters().restarts, 5);
}

TEST(Cvode, DenseOutputBetweenStepsMatchesExactSolution) {
  // y' = −y: CVODE's interpolant of the Nordsieck array at each internal step's midpoint,
  // against e^{-t}. At rtol = 1e-10 the interpolant is as accurate as the steps (global
  // error within a few hundred rtol): 1e-7 absolute.
  const double y0 = 1.0;
  CvodeIntegrator cv(1, 0.0, {&y0, 1}, {.rtol = 1e-10, .atol = 1e-14});
  const auto f = [](double, const double* y, double* d) { d[0] = -y[0]; };
  int checked = 0;
  double worst = 0.0;
  const auto observe = [&](double t0, double t1) {
    const DenseInterval iv = cv.dense_interval();
    EXPECT_NEAR(iv.begin, t0, 1e-12 * (1 + t1));
    double mid = 0.0;
    cv.dense(0.5 * (t0 + t1), {&mid, 1});
    worst = std::max(worst, std::abs(mid - std::exp(-0.5 * (t0 + t1))));
    double slope = 0.0;
    cv.dense(0.5 * (t0 + t1), {&slope, 1}, 1);
    EXPECT_NEAR(slope, -mid, 1e-5);  // the derivative is one order less accurate
    ++checked;
  };
  ASSERT_TRUE(cv.advance_to(f, 5.0, observe).ok());
  EXPECT_GT(checked, 20);
  EXPECT_LT(worst, 1e-7);
  double y = 0.0;
  EXPECT_THROW(cv.dense(6.0, {&y, 1}), std::invalid_argument);
  EXPECT_THROW(cv.dense(5.0, {&y, 1}, 9), std::invalid_argument);
}

// ---- Failures ------------------------------------------------------------------------------

TEST(Cvode, StepLimitReportsTimeAndState) {
  const double y0 = 1.0;
  CvodeIntegrator cv(1, 0.0, {&y0, 1}, {.rtol = 1e-10, .atol = 1e-14, .max_steps = 10});
  const auto f = [](double t, const double*, double* d) { d[0] = std::cos(50.0 * t); };
  const OdeResult r = cv.advance_to(f, 10.0);
  EXPECT_EQ(r.status, OdeStatus::kTooMuchWork);
  EXPECT_EQ(r.flag_name, "CV_TOO_MUCH_WORK");
  EXPECT_GT(r.t, 0.0);
  EXPECT_LT(r.t, 10.0);
  ASSERT_EQ(r.state.size(), 1u);
  EXPECT_EQ(r.state[0], cv.state()[0]);
  EXPECT_EQ(r.t, cv.time());
  EXPECT_NE(r.message.find("max_steps"), std::string::npos) << r.message;
  // The integrator is still usable: continue in further calls.
  OdeResult more = r;
  for (int i = 0; i < 10000 && !more.ok(); ++i) more = cv.advance_to(f, 10.0);
  EXPECT_TRUE(more.ok());
  EXPECT_NEAR(cv.state()[0], 1.0 + std::sin(500.0) / 50.0, 1e-7);
}

TEST(Cvode, BlowUpStopsAtStateLimit) {
  // y' = y², y(0) = 1: y = 1/(1 − t), infinite at t = 1.
  const double y0 = 1.0;
  const auto f = [](double, const double* y, double* d) { d[0] = y[0] * y[0]; };
  CvodeIntegrator cv(1, 0.0, {&y0, 1}, {.rtol = 1e-8, .atol = 1e-10, .state_limit = 1e6});
  const OdeResult r = cv.advance_to(f, 2.0);
  EXPECT_EQ(r.status, OdeStatus::kStateLimit);
  EXPECT_EQ(r.flag_name, "STATE_LIMIT");
  EXPECT_LT(r.t, 1.0);
  EXPECT_GT(r.t, 1.0 - 1e-5);
  EXPECT_GT(r.state[0], 1e6);
  Rk4Integrator rk4(1, 0.0, {&y0, 1}, {.step = 1e-3, .state_limit = 1e6});
  const OdeResult q = rk4.advance_to(f, 2.0);
  EXPECT_EQ(q.status, OdeStatus::kStateLimit);
  EXPECT_LT(q.t, 2.0);         // RK4 does not see the pole: it steps over t = 1 and blows up later
  EXPECT_LE(q.state[0], 1e6);  // RK4 reports the last state within the limit
}

TEST(Cvode, NonFiniteRightHandSideIsAStatusWithTheTime) {
  const double y0 = 1.0;
  const auto f = [](double t, const double* y, double* d) {
    d[0] = t < 0.5 ? -y[0] : std::numeric_limits<double>::quiet_NaN();
  };
  // CVODE treats a non-finite f as a recoverable error and retries with smaller steps; at a
  // domain boundary like this one its steps then creep towards t = 0.5 until max_steps.
  CvodeIntegrator cv(1, 0.0, {&y0, 1}, {.max_steps = 2000});
  const OdeResult r = cv.advance_to(f, 1.0);
  EXPECT_TRUE(r.status == OdeStatus::kRhsFailure || r.status == OdeStatus::kTooMuchWork)
      << to_string(r.status);
  EXPECT_LE(r.t, 0.5);
  EXPECT_GT(r.t, 0.49);
  EXPECT_NEAR(r.state[0], std::exp(-r.t), 1e-4);
  EXPECT_NE(r.message.find("not finite at t = 0.5"), std::string::npos) << r.message;

  Rk4Integrator rk4(1, 0.0, {&y0, 1}, {.step = 0.1});
  const OdeResult q = rk4.advance_to(f, 1.0);
  EXPECT_EQ(q.status, OdeStatus::kNonFiniteState);
  EXPECT_EQ(q.flag_name, "RK4_NON_FINITE");
  EXPECT_NEAR(q.t, 0.4, 1e-12);  // the step [0.4, 0.5] evaluates f at 0.5
  EXPECT_NEAR(q.state[0], std::exp(-0.4), 1e-5);
}

TEST(Cvode, ExceptionFromRightHandSideCrossesCvodeAndLeavesItUsable) {
  const double y0 = 1.0;
  CvodeIntegrator cv(1, 0.0, {&y0, 1});
  const auto throwing = [](double t, const double* y, double* d) {
    if (t > 0.3) throw std::domain_error("plant left its domain");
    d[0] = -y[0];
  };
  EXPECT_THROW(cv.advance_to(throwing, 1.0), std::domain_error);
  EXPECT_LE(cv.time(), 0.3 + 1e-9);
  const double t_now = cv.time();
  const auto f = [](double, const double* y, double* d) { d[0] = -y[0]; };
  cv.restart();
  ASSERT_TRUE(cv.advance_to(f, 1.0).ok());
  EXPECT_NEAR(cv.state()[0], std::exp(-1.0), 1e-5);
  EXPECT_GE(cv.counters().restarts, 1);
  (void)t_now;
}

// ---- Root finding ---------------------------------------------------------------------------
// The relay oscillator x'' = −sgn(x), x(0) = 1, x'(0) = 0, integrated with the relay's sign
// frozen between its switches (x = 0) and a restart at each: exact solution piecewise
// parabolic, x = 1 − t²/2 until t = √2, where x' = −√2; the switches are at (2k + 1) √2 and
// the motion repeats with period 4√2. Each piece is a quadratic, which BDF integrates to
// roundoff, so the located switching times are limited by the root finder alone.
TEST(Cvode, RootFindingLocatesTheSwitchesOfAFrozenModeRelay) {
  const std::array<double, 2> x0 = {1.0, 0.0};
  CvodeIntegrator cv(2, 0.0, x0, {.rtol = 1e-10, .atol = 1e-12, .root_count = 1});
  double relay = -1.0;  // −sgn(x), frozen
  const auto f = [&](double, const double* x, double* dx) {
    dx[0] = x[1];
    dx[1] = relay;
  };
  const auto g = [](double, const double* x, double* out) { out[0] = x[0]; };
  std::vector<double> switches;
  const double period = 4.0 * std::numbers::sqrt2;
  while (cv.time() < period) {
    const OdeResult r = cv.advance_to_event(f, {}, g, period);
    ASSERT_TRUE(r.ok()) << r.message;
    if (!r.root_found) break;
    EXPECT_EQ(cv.root_directions()[0], relay < 0.0 ? -1 : 1);
    switches.push_back(r.t);
    relay = -relay;
    cv.restart();
  }
  ASSERT_EQ(switches.size(), 2U);
  EXPECT_NEAR(switches[0], std::numbers::sqrt2, 1e-9);
  EXPECT_NEAR(switches[1], 3.0 * std::numbers::sqrt2, 1e-9);
  EXPECT_NEAR(cv.state()[0], 1.0, 1e-8);  // back to the start after one period
  EXPECT_NEAR(cv.state()[1], 0.0, 1e-8);
  EXPECT_EQ(cv.root_returns(), 2);
}

TEST(Cvode, RootThatChangesNothingCanBeIntegratedPast) {
  // x' = 1 from x = −1 with g = x: the root at t = 1 is reported, and a second call carries on
  // (no restart) to t_out with the same solution.
  const double x0 = -1.0;
  CvodeIntegrator cv(1, 0.0, {&x0, 1}, {.rtol = 1e-8, .atol = 1e-10, .root_count = 1});
  const auto f = [](double, const double*, double* dx) { dx[0] = 1.0; };
  const auto g = [](double, const double* x, double* out) { out[0] = x[0]; };
  OdeResult r = cv.advance_to_event(f, {}, g, 3.0);
  ASSERT_TRUE(r.ok() && r.root_found);
  EXPECT_NEAR(r.t, 1.0, 1e-10);
  EXPECT_EQ(cv.root_directions()[0], 1);
  r = cv.advance_to_event(f, {}, g, 3.0);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.root_found);
  EXPECT_DOUBLE_EQ(cv.time(), 3.0);
  EXPECT_NEAR(cv.state()[0], 2.0, 1e-9);
  // Without root functions, advance_to_event() is a usage error.
  CvodeIntegrator plain(1, 0.0, {&x0, 1});
  EXPECT_THROW(plain.advance_to_event(f, {}, g, 1.0), std::invalid_argument);
}

TEST(Ode, BadInputThrowsNamingTheValue) {
  const double y0 = 1.0;
  const std::array<double, 2> two = {1.0, 2.0};
  const auto f = [](double, const double* y, double* d) { d[0] = -y[0]; };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CvodeIntegrator cv(1, 1.0, {&y0, 1});
  Rk4Integrator rk4(1, 1.0, {&y0, 1});
  const std::span<const double> one{&y0, 1};
  const CvodeOptions negative_rtol{.rtol = -1.0};
  const CvodeOptions order_7{.max_order = 7};
  const CvodeOptions two_atols{.atol_per_state = {1.0, 2.0}};
  const Rk4Options zero_step{.step = 0.0};
  // What each call's std::invalid_argument says, and the call.
  const std::pair<const char*, std::function<void()>> cases[] = {
      {"got 0", [&] { CvodeIntegrator(0, 0.0, {}); }},
      {"2 entries", [&] { CvodeIntegrator(1, 0.0, two); }},
      {"rtol = -1", [&] { CvodeIntegrator(1, 0.0, one, negative_rtol); }},
      {"max_order = 7", [&] { CvodeIntegrator(1, 0.0, one, order_7); }},
      {"atol_per_state has 2", [&] { CvodeIntegrator(1, 0.0, one, two_atols); }},
      {"step = 0", [&] { Rk4Integrator(1, 0.0, one, zero_step); }},
      {"not finite", [&] { Rk4Integrator(1, 0.0, std::span<const double>(&nan, 1)); }},
      {"t_out = 0.5", [&] { (void)cv.advance_to(f, 0.5); }},
      {"before the current time 1", [&] { (void)rk4.advance_to(f, 0.5); }},
  };
  for (const auto& [fragment, call] : cases) {
    EXPECT_THAT(call, ThrowsMessage<std::invalid_argument>(HasSubstr(fragment))) << fragment;
  }
  EXPECT_TRUE(cv.advance_to(f, 1.0).ok());  // an empty interval is fine
}

TEST(Integrator, RunTimeChoiceGivesTheSameAnswer) {
  const StiffTestSystem sys;
  const std::array<double, 5> x0{};
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(1.0, x, dx); };
  Integrator cv(5, 0.0, x0,
                {.method = IntegratorMethod::kCvodeBdf, .cvode = {.rtol = 1e-10, .atol = 1e-12}});
  Integrator rk(5, 0.0, x0, {.method = IntegratorMethod::kRk4, .rk4 = {.step = 1e-4}});
  EXPECT_EQ(cv.method(), IntegratorMethod::kCvodeBdf);
  EXPECT_EQ(rk.method(), IntegratorMethod::kRk4);
  EXPECT_EQ(to_string(rk.method()), "rk4");
  ASSERT_TRUE(cv.advance_to(f, 2.0).ok());
  ASSERT_TRUE(rk.advance_to(f, 2.0).ok());
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(cv.state()[i], rk.state()[i], 1e-7 * (1.0 + std::abs(rk.state()[i]))) << i;
  }
  std::array<double, 5> mid{};
  const DenseInterval iv = cv.dense_interval();
  cv.dense(0.5 * (iv.begin + iv.end), mid);
  EXPECT_EQ(cv.size(), 5);
  EXPECT_EQ(cv.time(), 2.0);
}

TEST(InputHold, DetectsChangesExactly) {
  InputHold hold(2);
  const std::array<double, 2> a = {1.0, 2.0};
  const std::array<double, 2> b = {1.0, 2.5};
  EXPECT_TRUE(hold.update(a));  // first value
  EXPECT_FALSE(hold.update(a));
  EXPECT_TRUE(hold.update(b));
  EXPECT_EQ(hold.value()[1], 2.5);
  EXPECT_TRUE(InputHold::needs_restart(RestartPolicy::kEverySample, false));
  EXPECT_TRUE(InputHold::needs_restart(RestartPolicy::kOnInputChange, true));
  EXPECT_FALSE(InputHold::needs_restart(RestartPolicy::kOnInputChange, false));
  EXPECT_FALSE(InputHold::needs_restart(RestartPolicy::kNever, true));
  const std::array<double, 3> wrong{};
  EXPECT_THROW(hold.update(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::sim
