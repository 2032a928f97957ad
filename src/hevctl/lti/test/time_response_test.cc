// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/time_response.h"

#include <cmath>

#include <gtest/gtest.h>

#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {
namespace {

StateSpace first_order(double tau) {  // 1/(tau s + 1)
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d(1, 1);
  a << -1.0 / tau;
  b << 1.0;
  c << 1.0 / tau;
  d << 0.0;
  return {a, b, c, d};
}

TEST(TimeResponse, StepOfFirstOrderIsExactAtEverySample) {
  // Analytic: y(t) = 1 - exp(-t/tau); ZOH of a constant input is exact.
  const double tau = 0.5;
  const TimeResponse r = step_response(first_order(tau), 4.0, 0, 401);
  ASSERT_EQ(r.t.size(), 401);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y(k, 0), 1.0 - std::exp(-r.t(k) / tau), 1e-13);
  }
  EXPECT_NEAR(step_value(first_order(tau), 1.3), 1.0 - std::exp(-1.3 / tau), 1e-14);
}

TEST(TimeResponse, ImpulseOfFirstOrder) {
  // 1/(s + 2): h(t) = exp(-2 t).
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d(1, 1);
  a << -2.0;
  b << 1.0;
  c << 1.0;
  d << 0.0;
  const TimeResponse r = impulse_response(StateSpace(a, b, c, d), 3.0, 0, 301);
  for (Eigen::Index k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.y(k, 0), std::exp(-2.0 * r.t(k)), 1e-13);
}

TEST(TimeResponse, PiecewiseConstantInputIsExact) {
  // Input 1 on [0, 1), then 0: y = 1 - e^{-t} then (e - 1) e^{-t} for t >= 1 (tau = 1).
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(301, 0.0, 3.0);
  Eigen::MatrixXd u(301, 1);
  for (int k = 0; k < 301; ++k) u(k, 0) = t(k) < 1.0 - 1e-12 ? 1.0 : 0.0;
  const TimeResponse r = forced_response(first_order(1.0), t, u, {}, true);
  for (int k = 0; k < 301; ++k) {
    const double expected =
        t(k) <= 1.0 ? 1.0 - std::exp(-t(k)) : (std::exp(1.0) - 1.0) * std::exp(-t(k));
    EXPECT_NEAR(r.y(k, 0), expected, 1e-12) << t(k);
    EXPECT_NEAR(r.x(k, 0), expected, 1e-12);
  }
}

TEST(TimeResponse, InitialConditionDecay) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(11, 1);
  Eigen::VectorXd x0(1);
  x0 << 2.0;
  const TimeResponse r = forced_response(first_order(1.0), t, u, x0);
  for (int k = 0; k < 11; ++k) EXPECT_NEAR(r.y(k, 0), 2.0 * std::exp(-t(k)), 1e-13);
}

TEST(TimeResponse, RejectsBadGrids) {
  const StateSpace g = first_order(1.0);
  Eigen::VectorXd t(3);
  t << 0.0, 0.1, 0.3;
  EXPECT_THROW(forced_response(g, t, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  t << 0.0, -0.1, -0.2;
  EXPECT_THROW(forced_response(g, t, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  t << 0.0, 0.1, 0.2;
  EXPECT_THROW(forced_response(g, t, Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  EXPECT_THROW(step_response(g, 1.0, 1), std::invalid_argument);
}

TEST(TimeResponse, DefaultHorizonCoversSlowestPole) {
  // Poles -0.1 and -100: tfinal = 7 / 0.1 = 70 s; dt limited by the point budget.
  Eigen::MatrixXd a(2, 2);
  a << -0.1, 0.0, 0.0, -100.0;
  const StateSpace g(a, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2),
                     Eigen::MatrixXd::Zero(1, 1));
  const Horizon h = default_horizon(g);
  EXPECT_DOUBLE_EQ(h.tfinal, 70.0);
  EXPECT_GE(h.tfinal / h.dt, 1000.0 - 1e-9);
  EXPECT_LE(h.tfinal / h.dt, 100000.0 + 1e-9);
}

TEST(TimeResponse, FinalValueEqualsDcGain) {
  // Certificate: a stable system's step response settles to dcgain (paper eq 28 in loop with 1e-4).
  const TransferFunction l(Polynomial{5e3}, Polynomial{1, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4});
  const TransferFunction t = feedback(l);
  const StateSpace sys = ss(t);
  const TimeResponse r = step_response(sys);
  EXPECT_NEAR(r.y(r.t.size() - 1, 0), t.dcgain(), 2e-3 * t.dcgain());
  EXPECT_NEAR(step_value(sys, 400.0), t.dcgain(), 1e-9 * t.dcgain());
}

}  // namespace
}  // namespace hevctl::lti

namespace hevctl::lti {
namespace {

TEST(TimeResponse, GradedStepIsExactAndResolvesEveryLiveMode) {
  // The paper's nominal loop G_N·1e-4 closed (eq 28): poles from about −660 rad/s (electrical)
  // to about −0.1 rad/s. Every sample equals the exact step value (step_value, one matrix
  // exponential per time); the grid is fine near t = 0 (≥ 20 samples per 1/660 s while that
  // mode lives) and coarse later, with far fewer samples than a uniform grid at the fast step.
  const TransferFunction loop = feedback(
      TransferFunction::parse("5e3/(s^5 + 691.7s^4 + 1.95e4s^3 + 6.17e4s^2 + 5.08e4s + 25.4)"),
      TransferFunction(1.0));
  const StateSpace sys = ss(loop);
  const double tfinal = 120.0;
  const TimeResponse r = step_response_graded(sys, tfinal);
  ASSERT_GT(r.t.size(), 1000);
  EXPECT_LT(r.t.size(), 20000);  // a uniform 1/(20·660) s grid would need 1.6 million
  EXPECT_DOUBLE_EQ(r.t(0), 0.0);
  EXPECT_DOUBLE_EQ(r.t(r.t.size() - 1), tfinal);
  for (Eigen::Index k = 1; k < r.t.size(); ++k) ASSERT_GT(r.t(k), r.t(k - 1));
  EXPECT_LE(r.t(1), 1.0 / (20.0 * 600.0));
  for (Eigen::Index k = 0; k < r.t.size(); k += 97) {
    EXPECT_NEAR(r.y(k, 0), step_value(sys, r.t(k)), 1e-9) << r.t(k);
  }
  EXPECT_THROW(step_response_graded(sys, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::lti
