// SPDX-License-Identifier: GPL-3.0-or-later
// ErkIntegrator (Dormand–Prince 5(4) and Bogacki–Shampine 3(2)): accuracy against exact
// solutions, the dense output's order, event location against analytic roots, the sampled
// loop's one-step-a-sample work, the state types' padding, and the failure statuses.
#include "hevctl/sim/ode/erk.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <boost/array.hpp>
#include <boost/fusion/include/make_vector.hpp>
#include <boost/numeric/odeint/stepper/explicit_error_generic_rk.hpp>
#include <gtest/gtest.h>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/ode/test/stiff_test_system.h"

namespace hevctl::sim {
namespace {

constexpr std::array<ErkPair, 2> kPairs = {ErkPair::kDopri5, ErkPair::kBs32};
const char* name(ErkPair p) { return p == ErkPair::kDopri5 ? "dopri5" : "bs32"; }

// x'' = −ω² x over one period from (1, 0): exact (cos ωt, −ω sin ωt).
double oscillator_error(ErkPair pair, double rtol, long* steps = nullptr) {
  const double w = 2.0 * std::numbers::pi;
  const std::array<double, 2> x0 = {1.0, 0.0};
  ErkIntegrator erk(2, 0.0, x0, {.pair = pair, .rtol = rtol, .atol = rtol * 1e-3});
  const auto f = [w](double, const double* x, double* dx) {
    dx[0] = x[1];
    dx[1] = -w * w * x[0];
  };
  EXPECT_TRUE(erk.advance_to(f, 1.0).ok());
  if (steps) *steps = erk.counters().steps;
  return std::hypot(erk.state()[0] - 1.0, erk.state()[1] / w);
}

TEST(Erk, GlobalErrorFollowsTheTolerance) {
  // Tolerance proportionality (HNW I, Section II.4): the global error scales like
  // rtol^(p/(p+1)) and stays within a modest factor of the tolerance on a smooth problem.
  for (const ErkPair pair : kPairs) {
    for (const double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      const double e = oscillator_error(pair, rtol);
      EXPECT_LT(e, 50.0 * rtol) << name(pair) << " rtol " << rtol;
    }
    long loose = 0;
    long tight = 0;
    (void)oscillator_error(pair, 1e-5, &loose);
    (void)oscillator_error(pair, 1e-9, &tight);
    // Steps grow like rtol^(−1/(q+1)): 10⁴^(1/5) ≈ 6.3 for dopri5, 10⁴^(1/3) ≈ 21.5 for bs32.
    const double expected = pair == ErkPair::kDopri5 ? 6.3 : 21.5;
    const double ratio = static_cast<double>(tight) / static_cast<double>(loose);
    EXPECT_GT(ratio, 0.6 * expected) << name(pair);
    EXPECT_LT(ratio, 1.6 * expected) << name(pair);
  }
}

TEST(Erk, DenseOutputHasTheOrderOfItsContinuousExtension) {
  // x' = −x from 1 with one forced step [0, h] (max_step and t_out = h): the error at the
  // midpoint falls like h^(p+1) with p = 4 for dopri5's extension (32× per halving) and p = 3
  // for the cubic Hermite interpolant of bs32 (16×).
  const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
  for (const ErkPair pair : kPairs) {
    auto midpoint_error = [&](double h) {
      const double x0 = 1.0;
      ErkIntegrator erk(1, 0.0, {&x0, 1},
                        {.pair = pair, .rtol = 1.0, .atol = 1.0, .initial_step = h});
      const auto observe = [](double, double) {};  // keeps bs32's end derivative
      EXPECT_TRUE(erk.advance_to(f, h, observe).ok());
      EXPECT_EQ(erk.counters().steps, 1);
      double mid = 0.0;
      erk.dense(0.5 * h, {&mid, 1});
      return std::abs(mid - std::exp(-0.5 * h));
    };
    const double expected = pair == ErkPair::kDopri5 ? 32.0 : 16.0;
    for (const double h : {0.2, 0.1}) {
      const double ratio = midpoint_error(h) / midpoint_error(h / 2);
      EXPECT_GT(ratio, 0.8 * expected) << name(pair) << " h = " << h;
      EXPECT_LT(ratio, 1.25 * expected) << name(pair) << " h = " << h;
    }
  }
}

TEST(Erk, DenseOutputMatchesTheEndPointsAndRejectsTimesOutside) {
  const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
  const double x0 = 1.0;
  ErkIntegrator erk(1, 0.0, {&x0, 1}, {.rtol = 1e-8});
  const auto observe = [](double, double) {};
  ASSERT_TRUE(erk.advance_to(f, 0.3, observe).ok());
  const DenseInterval iv = erk.dense_interval();
  double v = 0.0;
  erk.dense(iv.end, {&v, 1});
  EXPECT_NEAR(v, erk.state()[0], 1e-15);
  EXPECT_THROW(erk.dense(iv.end + 0.1, {&v, 1}), std::invalid_argument);
  EXPECT_THROW(erk.dense(iv.end, {&v, 1}, 1), std::invalid_argument);
}

lti::StateSpace stiff_state_space() {
  const testing::StiffTestSystem sys;
  Eigen::MatrixXd a(5, 5), b(5, 1), c = Eigen::MatrixXd::Identity(5, 5),
                                    d = Eigen::MatrixXd::Zero(5, 1);
  for (int i = 0; i < 5; ++i) {
    b(i, 0) = sys.b[static_cast<std::size_t>(i)];
    for (int k = 0; k < 5; ++k)
      a(i, k) = sys.a[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
  }
  return {a, b, c, d};
}

TEST(Erk, SampledDataLoopMatchesTheExactZeroOrderHold) {
  // The stiff 5-state system (poles down to −661 rad/s) under a held input that moves at every
  // 1-ms sample: against lti::forced_response's exact ZOH discretization. The explicit pairs
  // are stable at h = 1 ms (h|λ| = 0.66); one step a sample suffices for bs32 at rtol 1e-3
  // almost everywhere.
  const double period = 1e-3;
  const int samples = 2000;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(samples + 1, 0.0, samples * period);
  Eigen::MatrixXd u(samples + 1, 1);
  for (int k = 0; k <= samples; ++k) u(k, 0) = testing::sampled_test_input(k * period);
  const lti::TimeResponse ref = lti::forced_response(stiff_state_space(), t, u, {}, true);
  const testing::StiffTestSystem sys;
  for (const ErkPair pair : kPairs) {
    for (const double rtol : {1e-3, 1e-9}) {
      const std::array<double, 5> x0{};
      ErkIntegrator erk(5, 0.0, x0, {.pair = pair, .rtol = rtol, .atol = 1e-12});
      double worst = 0.0;
      for (int k = 0; k < samples; ++k) {
        const double u_k = u(k, 0);
        const auto f = [&](double, const double* x, double* dx) { sys.rhs(u_k, x, dx); };
        ASSERT_TRUE(erk.advance_to(f, (k + 1) * period).ok());
        for (int i = 0; i < 5; ++i) {
          const double scale = ref.x.col(i).cwiseAbs().maxCoeff();
          worst = std::max(
              worst, std::abs(erk.state()[static_cast<std::size_t>(i)] - ref.x(k + 1, i)) / scale);
        }
      }
      // Global errors of a few rtol at the loose tolerance (the input's jumps excite the
      // −661 rad/s pole at every sample), far below at the tight one.
      const double bound = rtol > 1e-6 ? 5.0 * rtol : 1e-8;
      EXPECT_LT(worst, bound) << name(pair) << " rtol " << rtol;
      const OdeCounters c = erk.counters();
      EXPECT_GE(c.steps, samples);
      if (pair == ErkPair::kBs32 && rtol > 1e-6) {
        // 4 evaluations a one-step sample: f at the start and 3 stages.
        EXPECT_LT(c.steps, samples * 11 / 10);
        EXPECT_LE(c.rhs_evals, 4 * c.steps + c.error_test_failures * 3 + 1);
      }
    }
  }
}

TEST(Erk, Bs32StepIsOdeintsGenericStepperToTheBit) {
  // One Bogacki–Shampine step of ErkIntegrator (the initial and maximum step h and a tolerance
  // that accepts it: one step to h) against Odeint's explicit_error_generic_rk with the pair's
  // tableau (Bogacki & Shampine 1989) from the same state: the same arithmetic, so the same
  // doubles.
  using State = std::array<double, 5>;
  using Generic = boost::numeric::odeint::explicit_error_generic_rk<4, 3, 3, 2, State>;
  const boost::array<double, 1> a1 = {{1.0 / 2.0}};
  const boost::array<double, 2> a2 = {{0.0, 3.0 / 4.0}};
  const boost::array<double, 3> a3 = {{2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0}};
  const Generic::coef_b_type b = {{2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0}};
  const Generic::coef_b_type db = {
      {2.0 / 9.0 - 7.0 / 24.0, 1.0 / 3.0 - 1.0 / 4.0, 4.0 / 9.0 - 1.0 / 3.0, -1.0 / 8.0}};
  const Generic::coef_c_type c = {{0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0}};
  Generic generic(boost::fusion::make_vector(a1, a2, a3), b, db, c);
  const testing::StiffTestSystem sys;
  const double u = 3.0;
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(u, x, dx); };
  const State x0 = {0.3, -1.2, 0.05, 2.0, -0.7};
  for (const double h : {1e-4, 1e-3, 2.5e-3}) {
    ErkIntegrator erk(
        5, 0.0, x0,
        {.pair = ErkPair::kBs32, .rtol = 1.0, .atol = 1e3, .max_step = h, .initial_step = h});
    ASSERT_TRUE(erk.advance_to(f, h).ok());
    ASSERT_EQ(erk.counters().steps, 1) << "h = " << h;
    State dxdt{};
    sys.rhs(u, x0.data(), dxdt.data());
    State out{};
    State err{};
    generic.do_step([&](const State& x, State& dx, double) { sys.rhs(u, x.data(), dx.data()); }, x0,
                    dxdt, 0.0, out, h, err);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(erk.state()[i], out[i]) << "h = " << h;
  }
}

TEST(Erk, PaddedAndRunTimeSizedStatesGiveIdenticalResults) {
  // The same 5-state system embedded in n = 5 (compile-time capacity 12), 14 (16) and 20 (the
  // run-time sized state): the extra states are identically zero and the first five must
  // agree bit for bit (the padding and the run-time size change no arithmetic).
  const testing::StiffTestSystem sys;
  auto run = [&](int n, ErkPair pair) {
    std::vector<double> x0(static_cast<std::size_t>(n), 0.0);
    ErkIntegrator erk(n, 0.0, x0, {.pair = pair, .rtol = 1e-6, .atol = 1e-9});
    for (int k = 0; k < 300; ++k) {
      const double u_k = testing::sampled_test_input(k * 1e-3);
      const auto f = [&](double, const double* x, double* dx) {
        sys.rhs(u_k, x, dx);
        for (int i = 5; i < n; ++i) dx[i] = 0.0;
      };
      EXPECT_TRUE(erk.advance_to(f, (k + 1) * 1e-3).ok());
    }
    const std::span<const double> x = erk.state();
    EXPECT_EQ(x.size(), static_cast<std::size_t>(n));
    return std::vector<double>(x.begin(), x.begin() + 5);
  };
  for (const ErkPair pair : kPairs) {
    const std::vector<double> a = run(5, pair);
    EXPECT_EQ(run(14, pair), a) << name(pair);
    EXPECT_EQ(run(20, pair), a) << name(pair);
  }
}

TEST(Erk, EventsAreLocatedAtTheAnalyticRoots) {
  // x' = 1 from 0 and g = (x − 0.5, sin 10t): roots at t = 0.5 (rising) and t = kπ/10
  // (alternating); the run stops at each, in order, to within a few ulp.
  for (const ErkPair pair : kPairs) {
    const double x0 = 0.0;
    // x' = 1 is integrated exactly, so the step would grow without bound and one step could
    // hold two roots of sin 10t, which no sign test sees (CVODE's rule too): max_step bounds it.
    ErkIntegrator erk(1, 0.0, {&x0, 1},
                      {.pair = pair, .rtol = 1e-9, .max_step = 0.05, .root_count = 2});
    const auto f = [](double, const double*, double* dx) { dx[0] = 1.0; };
    const auto g = [](double t, const double* x, double* out) {
      out[0] = x[0] - 0.5;
      out[1] = std::sin(10.0 * t);
    };
    std::vector<double> expected = {0.1 * std::numbers::pi, 0.5, 0.2 * std::numbers::pi,
                                    0.3 * std::numbers::pi};
    std::vector<int> which = {1, 0, 1, 1};
    std::vector<int> direction = {-1, +1, +1, -1};
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const OdeResult r = erk.advance_to_event(f, {}, g, 1.0);
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_TRUE(r.root_found) << name(pair) << " root " << i;
      EXPECT_NEAR(erk.time(), expected[i], 1e-12) << name(pair) << " root " << i;
      const std::span<const int> d = erk.root_directions();
      EXPECT_EQ(d[static_cast<std::size_t>(which[i])], direction[i]) << name(pair);
      EXPECT_EQ(d[static_cast<std::size_t>(1 - which[i])], 0) << name(pair);
      EXPECT_NEAR(erk.state()[0], expected[i], 1e-9);
    }
    const OdeResult last = erk.advance_to_event(f, {}, g, 1.0);
    EXPECT_TRUE(last.ok());
    EXPECT_FALSE(last.root_found);
    EXPECT_EQ(erk.time(), 1.0);
    EXPECT_EQ(erk.root_returns(), 4);
  }
}

TEST(Erk, AnEventNotLocatedWithinTheCapIsAFailureStatus) {
  // g jumps from −1 to +1e6 at t = 0.3 + 1e-9: TOMS 748's secant steps land next to the low
  // end, so each iteration gains only its guaranteed halving and 60 evaluations leave a bracket
  // far wider than 4 ulp ([0.2999999945, 0.3000000144] for both pairs, a root 1.4e-8 s off
  // where the tolerance is 6e-16 s). That is kRootFindingFailure, not a root at its far end.
  for (const ErkPair pair : kPairs) {
    const double x0 = 0.0;
    ErkIntegrator erk(1, 0.0, {&x0, 1}, {.pair = pair, .rtol = 1e-9, .root_count = 1});
    const auto f = [](double, const double*, double* dx) { dx[0] = 1.0; };
    const auto g = [](double t, const double*, double* out) {
      out[0] = t < 0.3 + 1e-9 ? -1.0 : 1e6;
    };
    const OdeResult r = erk.advance_to_event(f, {}, g, 1.0);
    EXPECT_EQ(r.status, OdeStatus::kRootFindingFailure) << name(pair) << ": " << r.message;
    EXPECT_EQ(to_string(r.status), "root_finding_failure");
    EXPECT_FALSE(r.root_found) << name(pair);
    EXPECT_EQ(r.flag_name, "DOPRI5_ROOT_NOT_CONVERGED");
    EXPECT_NE(r.message.find("event function 0"), std::string::npos) << r.message;
    // The integrator stands at the end of the step that holds the jump.
    EXPECT_GT(r.t, 0.3) << name(pair);
    ASSERT_EQ(r.state.size(), 1U);
    EXPECT_NEAR(r.state[0], r.t, 1e-9);
  }
}

TEST(Erk, FailuresAreStatusesWithTheTimeAndState) {
  const double x0 = 1.0;
  {
    // f not finite at the start.
    ErkIntegrator erk(1, 0.0, {&x0, 1});
    const auto f = [](double, const double*, double* dx) {
      dx[0] = std::numeric_limits<double>::quiet_NaN();
    };
    const OdeResult r = erk.advance_to(f, 1.0);
    EXPECT_EQ(r.status, OdeStatus::kRhsFailure);
    EXPECT_EQ(r.t, 0.0);
    EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
  }
  {
    // f becomes NaN from t = 0.5 on: every step across it is rejected until h underflows.
    ErkIntegrator erk(1, 0.0, {&x0, 1});
    const auto f = [](double t, const double*, double* dx) {
      dx[0] = t < 0.5 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
    };
    const OdeResult r = erk.advance_to(f, 1.0);
    EXPECT_EQ(r.status, OdeStatus::kErrorTestFailure) << r.message;
    EXPECT_LE(r.t, 0.5);
    EXPECT_GT(r.t, 0.49);
    ASSERT_EQ(r.state.size(), 1U);
    EXPECT_NEAR(r.state[0], 1.0 + r.t, 1e-9);
  }
  {
    // Blow-up x' = x² from 1 (x = 1/(1 − t)) against a state limit of 1e3.
    ErkIntegrator erk(1, 0.0, {&x0, 1}, {.rtol = 1e-8, .state_limit = 1e3});
    const auto f = [](double, const double* x, double* dx) { dx[0] = x[0] * x[0]; };
    const OdeResult r = erk.advance_to(f, 2.0);
    EXPECT_EQ(r.status, OdeStatus::kStateLimit);
    EXPECT_LT(r.t, 1.0);
    EXPECT_GT(r.t, 0.99);
  }
  {
    ErkIntegrator erk(1, 0.0, {&x0, 1}, {.rtol = 1e-10, .max_steps = 5});
    const auto f = [](double, const double* x, double* dx) { dx[0] = -x[0]; };
    const OdeResult r = erk.advance_to(f, 10.0);
    EXPECT_EQ(r.status, OdeStatus::kTooMuchWork);
    EXPECT_GT(r.t, 0.0);
  }
}

TEST(Erk, BadInputThrowsNamingTheValue) {
  const std::array<double, 2> x0 = {0.0, 0.0};
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  std::vector<double> big(ErkIntegrator::kMaxSize + 1, 0.0);
  EXPECT_NE(
      message([&] { ErkIntegrator e(static_cast<int>(big.size()), 0.0, big); }).find("at most 48"),
      std::string::npos);
  EXPECT_NE(message([&] { ErkIntegrator e(2, 0.0, x0, {.rtol = -1.0}); }).find("rtol = -1"),
            std::string::npos);
  EXPECT_NE(message([&] { ErkIntegrator e(2, 0.0, x0, {.root_count = 17}); }).find("17"),
            std::string::npos);
  EXPECT_NE(message([&] { ErkIntegrator e(2, 0.0, x0, {.max_steps = 0}); }).find("max_steps"),
            std::string::npos);
  ErkIntegrator erk(2, 1.0, x0);
  const auto f = [](double, const double*, double* dx) { dx[0] = dx[1] = 0.0; };
  EXPECT_THROW((void)erk.advance_to(f, 0.5), std::invalid_argument);
  EXPECT_THROW((void)erk.advance_to_event(f, {}, {}, 2.0), std::invalid_argument);
}

TEST(Erk, IntegratorVariantRunsBothPairs) {
  // The run-time choice (`--solver dopri5|bs32`) reaches the pairs, and agrees with CVODE on
  // the stiff system to the tolerances.
  const testing::StiffTestSystem sys;
  const auto f = [&](double, const double* x, double* dx) { sys.rhs(1.0, x, dx); };
  const std::array<double, 5> x0{};
  std::vector<double> finals;
  for (const IntegratorMethod m :
       {IntegratorMethod::kCvodeBdf, IntegratorMethod::kDopri5, IntegratorMethod::kBs32}) {
    IntegratorOptions o;
    o.method = m;
    o.cvode.rtol = o.erk.rtol = 1e-9;
    o.cvode.atol = o.erk.atol = 1e-12;
    Integrator integ(5, 0.0, x0, o);
    EXPECT_EQ(integ.method(), m);
    ASSERT_TRUE(integ.advance_to(f, 2.0).ok());
    finals.push_back(integ.state()[4]);
  }
  EXPECT_NEAR(finals[1], finals[0], 1e-7 * std::abs(finals[0]));
  EXPECT_NEAR(finals[2], finals[0], 1e-7 * std::abs(finals[0]));
  EXPECT_EQ(integrator_method_from_string("bs32"), IntegratorMethod::kBs32);
  EXPECT_THROW((void)integrator_method_from_string("ode45"), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::sim
