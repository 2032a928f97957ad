// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/dense_quadrature.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace hevctl::sim::detail {
namespace {

// e(t) = t² − 0.3 on one step [0, 1], e_a = dθ/dt = 1: e crosses zero at c = √0.3, between the
// middle and the last Gauss node. ∫|e| = F(1) − 2 F(c) with F(t) = t³/3 − 0.3 t, and
// c³ = 0.3 c, so IAE = 1/30 + 0.4 √0.3 (analytic). Each piece is a quadratic, integrated
// exactly by 3-point Gauss–Legendre; a crossing off by δ changes IAE by about e'(c) δ².
StepQuadrature::Values integrands(double t) { return {t * t - 0.3, 1.0, 1.0}; }

TEST(StepQuadrature, LocatesTheKinkOfTheAbsoluteError) {
  StepQuadrature q;
  q.start(0.0, integrands(0.0));
  q.add_step(0.0, 1.0, integrands(1.0), integrands);
  ASSERT_TRUE(q.ok()) << q.failure_message();
  EXPECT_NEAR(q.metrics().iae, 1.0 / 30.0 + 0.4 * std::sqrt(0.3), 1e-15);
  EXPECT_NEAR(q.metrics().ise, 1.0 / 5.0 - 0.6 / 3.0 + 0.09, 1e-15);  // ∫ (t⁴ − 0.6 t² + 0.09)
}

TEST(StepQuadrature, AnUnconvergedCrossingIsReported) {
  StepQuadrature q(1);  // one evaluation of the dense output per crossing
  q.start(0.0, integrands(0.0));
  q.add_step(0.0, 1.0, integrands(1.0), integrands);
  EXPECT_FALSE(q.ok());
  const std::string message = q.failure_message();
  EXPECT_NE(message.find("zero crossing of e near t = 0.5"), std::string::npos) << message;
  EXPECT_NE(message.find("max_iterations after 1 evaluations"), std::string::npos) << message;
}

TEST(StepQuadrature, ANonFiniteDenseOutputIsReported) {
  // Finite at the step's ends and Gauss nodes (0.113, 0.5, 0.887), NaN where the search looks.
  auto at = [](double t) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return t > 0.501 && t < 0.886 ? StepQuadrature::Values{nan, 1.0, 1.0} : integrands(t);
  };
  StepQuadrature q;
  q.start(0.0, at(0.0));
  q.add_step(0.0, 1.0, at(1.0), at);
  EXPECT_FALSE(q.ok());
  EXPECT_NE(q.failure_message().find("non_finite"), std::string::npos) << q.failure_message();
}

}  // namespace
}  // namespace hevctl::sim::detail
