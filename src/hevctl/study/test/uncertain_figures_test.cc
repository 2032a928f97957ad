// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/uncertain_figures.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "hevctl/lti/frequency.h"
#include "hevctl/study/monte_carlo.h"

namespace hevctl::study {
namespace {

TEST(UncertainLoopCurves, SameSamplesAsTheMonteCarloAndExactCurves) {
  const lti::TransferFunction c(1e-4);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(201, 0.0, 100.0);
  const Eigen::VectorXd w = lti::logspace(-3.0, 2.0, 51);
  const UncertainLoopCurves u = uncertain_loop_curves(c, 20, 1, t, w);
  ASSERT_EQ(u.plants.size(), 20U);
  // Sample i's overshoot and rise/settling come from the same plant as lti_monte_carlo's.
  MonteCarloOptions mo;
  mo.samples = 20;
  mo.seed = 1;
  const LtiMonteCarloResult mc = lti_monte_carlo(c, mo);
  ASSERT_EQ(mc.samples.size(), 20U);
  for (std::size_t i = 0; i < 20; ++i) {
    const LoopFigures f = loop_figures(u.plants[i], c);
    EXPECT_DOUBLE_EQ(f.gain_margin_db, mc.samples[i].figures.gain_margin_db) << i;
    // Step: y(0) = 0, and the final value of the type-0 loop is L(0)/(1 + L(0)).
    const double l0 = (c * u.plants[i]).dcgain();
    EXPECT_NEAR(u.step[i](0), 0.0, 1e-12);
    EXPECT_NEAR(u.step[i](200), l0 / (1.0 + l0), 0.02 * l0 / (1.0 + l0));
    // Bode: |L(jω)| in dB directly from the transfer function.
    const std::complex<double> l = (c * u.plants[i]).freqresp(w(10));
    EXPECT_NEAR(u.magnitude_db[i](10), 20.0 * std::log10(std::abs(l)), 1e-9);
  }
  EXPECT_THROW(uncertain_loop_curves(c, 0, 1, t, w), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::study
