// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/lti_controller.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hevctl/lti/discretize.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::control {
namespace {

LtiControllerParameters first_order(double h, lti::C2dMethod method = lti::C2dMethod::kZoh) {
  // C(s) = 1/(s + 1): a = −1, b = 1, c = 1, d = 0.
  LtiControllerParameters p;
  p.law = lti::StateSpace(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1),
                          Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  p.sample_period = h;
  p.discretization.method = method;
  return p;
}

TEST(LtiController, StaticGainIsProportional) {
  LtiControllerParameters p;
  p.law = lti::StateSpace(Eigen::MatrixXd::Constant(1, 1, 1e-4));
  LtiController c(p);
  c.reset({0.0, 20.0, 20.0, 0.0, true});
  EXPECT_DOUBLE_EQ(c.update({0.0, 21.0, 20.0}), 1e-4);
  EXPECT_DOUBLE_EQ(c.update({0.001, 20.0, 22.0}), -2e-4);
  EXPECT_EQ(c.continuous_state_size(), 1);  // the bias only
}

TEST(LtiController, ZohStepResponseIsExactAtTheSamples) {
  // Analytic: the unit-step response of 1/(s+1) is 1 − e^{−t}; the ZOH equivalent is exact at
  // t_k for a piecewise-constant input (Franklin, Powell & Workman 1998, §6.3).
  const double h = 0.01;
  LtiController c(first_order(h));
  c.reset({0.0, 0.0, 0.0, 0.0, false});
  for (int k = 0; k <= 200; ++k) {
    const double u = c.update({k * h, 1.0, 0.0});
    EXPECT_NEAR(u, 1.0 - std::exp(-k * h), 1e-13) << k;
  }
}

TEST(LtiController, BumplessStartReproducesTheOutput) {
  // A steady start with an error e0: the first output is u0 (bias b = u0 − D_d e0).
  LtiControllerParameters p;
  p.law = lti::balanced_realization(lti::TransferFunction::parse("2(s+0.5)/(s+5)"));
  LtiController c(p);
  c.reset({0.0, 20.3, 20.0, 3.7, true});
  EXPECT_NEAR(c.update({0.0, 20.3, 20.0}), 3.7, 1e-12);
  // The continuous start does the same with the continuous D.
  std::array<double, 2> xc{};
  c.continuous_initial_state({0.0, 20.3, 20.0, 3.7, true}, xc);
  EXPECT_NEAR(c.continuous_unsaturated(20.3, 20.0, xc.data()), 3.7, 1e-12);
}

TEST(LtiController, DcGainOfTheSampledLawMatchesTheContinuousOne) {
  // At steady state e constant, u = dcgain · e + b for every method (c2d keeps the DC gain).
  for (lti::C2dMethod m : {lti::C2dMethod::kZoh, lti::C2dMethod::kTustin,
                           lti::C2dMethod::kBackwardEuler, lti::C2dMethod::kFoh}) {
    LtiController c(first_order(0.01, m));
    c.reset({0.0, 0.0, 0.0, 0.0, false});
    double u = 0.0;
    for (int k = 0; k < 5000; ++k) u = c.update({k * 0.01, 0.5, 0.0});
    EXPECT_NEAR(u, 0.5, 1e-9) << lti::to_string(m);
  }
}

TEST(LtiController, HanusKeepsTheStatesFromWindingUp) {
  // A PI-like law (s + 1)/s (D = 1, zero at −1: minimum phase) saturated at ±1 under a
  // constant error of 2: without anti-windup v grows without bound; with Hanus's form the
  // state follows the realizable output and v stays at the limit plus D e.
  auto run = [](LtiAntiWindup aw) {
    LtiControllerParameters p;
    p.law = lti::balanced_realization(lti::TransferFunction::parse("(s+1)/s"));
    p.u_min = -1.0;
    p.u_max = 1.0;
    p.anti_windup = aw;
    LtiController c(p);
    c.reset({0.0, 0.0, 0.0, 0.0, false});
    for (int k = 0; k < 2000; ++k) (void)c.update({k * 1e-3, 2.0, 0.0});
    return c.diagnostics().unsaturated_output;
  };
  EXPECT_GT(run(LtiAntiWindup::kNone), 4.0);  // ~2 + 2·2 s of integration
  EXPECT_LT(run(LtiAntiWindup::kHanus), 1.0 + 2.0 + 1e-6);
  EXPECT_LT(run(LtiAntiWindup::kClamping), 2.0 + 2.0 * 1e-3 + 1.0);
}

TEST(LtiController, ContinuousDerivativesAreTheStateSpaceLaw) {
  LtiControllerParameters p = first_order(1e-3);
  LtiController c(p);
  const std::array<double, 2> xc = {0.3, 0.1};  // x, bias
  std::array<double, 2> dx{};
  const double u = c.continuous_output(1.0, 0.25, xc.data(), dx.data());
  EXPECT_DOUBLE_EQ(u, 0.3 + 0.1);        // C x + D e + b
  EXPECT_DOUBLE_EQ(dx[0], -0.3 + 0.75);  // A x + B e
  EXPECT_DOUBLE_EQ(dx[1], 0.0);          // the bias is constant
}

TEST(LtiController, InvalidParametersThrow) {
  LtiControllerParameters strictly_proper = first_order(1e-3);
  strictly_proper.anti_windup = LtiAntiWindup::kHanus;
  EXPECT_THROW(LtiController{strictly_proper}, std::invalid_argument);
  LtiControllerParameters bad_period = first_order(0.0);
  EXPECT_THROW(LtiController{bad_period}, std::invalid_argument);
  LtiControllerParameters bad_limits = first_order(1e-3);
  bad_limits.u_min = 1.0;
  bad_limits.u_max = 0.0;
  EXPECT_THROW(LtiController{bad_limits}, std::invalid_argument);
  LtiControllerParameters nonminimum_phase;
  nonminimum_phase.law = lti::balanced_realization(lti::TransferFunction::parse("(s-1)/(s+2)"));
  nonminimum_phase.anti_windup = LtiAntiWindup::kHanus;
  EXPECT_THROW(LtiController{nonminimum_phase}, std::invalid_argument);
  EXPECT_THROW((void)parse_lti_anti_windup("back-calc"), std::invalid_argument);
  EXPECT_EQ(parse_lti_anti_windup("hanus"), LtiAntiWindup::kHanus);
}

}  // namespace
}  // namespace hevctl::control
