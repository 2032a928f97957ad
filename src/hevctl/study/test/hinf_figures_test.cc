// SPDX-License-Identifier: GPL-3.0-or-later
// Fig. 6(c) and Fig. 17 data: every curve is 20 log10 |G(jω)| of a published transfer function
// (data/paper.toml: eqs 28-30, 55, 56) or of our controller, checked against direct evaluation;
// the low-frequency asymptote of 1/W1 is 0.01/2 (eq 55); the Routh-reduced controllers keep
// eq (56)'s DC gain exactly (Krishnamurthy & Seshadri 1978, docs/reduction.md).
#include "hevctl/study/hinf_figures.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hevctl/plant/paper_models.h"

namespace hevctl::study {
namespace {

double db(std::complex<double> v) { return 20.0 * std::log10(std::abs(v)); }

// Index of the grid point nearest to w.
std::size_t nearest(const std::vector<double>& omega, double w) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < omega.size(); ++i) {
    if (std::abs(std::log(omega[i] / w)) < std::abs(std::log(omega[best] / w))) best = i;
  }
  return best;
}

TEST(Fig6c, CurvesAreTheMagnitudesOfThePublishedTransferFunctions) {
  const FrequencyFigure fig = fig6c_singular_values();
  ASSERT_EQ(fig.omega.size(), 401U);
  EXPECT_NEAR(fig.omega.front(), 1e-4, 1e-16);
  EXPECT_NEAR(fig.omega.back(), 1e4, 1e-8);
  for (const char* name : {"G_N", "G_L", "G_U", "1/W1", "1/W3"})
    EXPECT_EQ(fig.at(name).magnitude_db.size(), fig.omega.size()) << name;
  const lti::TransferFunction w1 = plant::paper_transfer_function("W1");
  const lti::TransferFunction w3 = plant::paper_transfer_function("W3");
  for (double w : {1e-3, 0.1, 1.0, 10.0, 300.0, 5e3}) {
    const std::size_t i = nearest(fig.omega, w);
    const std::complex<double> s(0.0, fig.omega[i]);
    for (const char* name : {"G_N", "G_L", "G_U"}) {
      // Direct evaluation of eqs (28)-(30); the same arithmetic to rounding.
      EXPECT_NEAR(fig.at(name).magnitude_db[i], db(plant::paper_transfer_function(name)(s)), 1e-9)
          << name << " at " << fig.omega[i];
    }
    EXPECT_NEAR(fig.at("1/W1").magnitude_db[i], db(1.0 / w1(s)), 1e-9);
    EXPECT_NEAR(fig.at("1/W3").magnitude_db[i], db(1.0 / w3(s)), 1e-9);
  }
  // ω → 0: 1/W1 → 0.01/2 (eq 55), i.e. −46.02 dB; at 1e-4 rad/s the relative error of
  // |(0.01 + jω − ω²)/2| against 0.005 is below (ω/0.01)²/2 = 5e-5 (4.3e-4 dB).
  EXPECT_NEAR(fig.at("1/W1").magnitude_db.front(), 20.0 * std::log10(0.01 / 2.0), 5e-4);
  const FrequencyFigure near_dc = fig6c_singular_values(Eigen::VectorXd::Constant(1, 1e-9));
  EXPECT_NEAR(near_dc.at("1/W1").magnitude_db[0], 20.0 * std::log10(0.01 / 2.0), 1e-9);
  // 1/W3 → 100 at ω → 0 (40 dB) and → 1/100 at ω → ∞ (−40 dB).
  EXPECT_NEAR(fig.at("1/W3").magnitude_db.front(), 40.0, 1e-3);
  EXPECT_NEAR(fig.at("1/W3").magnitude_db.back(), -40.0, 1e-2);
  // At ω → 0 (1e-9 rad/s, far below G_N's slowest pole at 25.4/5.08e4 = 5e-4 rad/s) the
  // nominal plant lies between the extreme ones (DC gains, eqs 28-30: G_L 1.87e8/200 =
  // 9.35e5, G_N 5e7/25.4 = 1.97e6, G_U 1.7e7/5.5 = 3.09e6).
  EXPECT_LT(near_dc.at("G_L").magnitude_db[0], near_dc.at("G_N").magnitude_db[0]);
  EXPECT_LT(near_dc.at("G_N").magnitude_db[0], near_dc.at("G_U").magnitude_db[0]);
  EXPECT_NEAR(near_dc.at("G_N").magnitude_db[0], 20.0 * std::log10(5e7 / 25.4), 1e-6);
  EXPECT_THROW(fig.at("W2"), std::invalid_argument);
}

TEST(Fig6c, RejectsBadGrids) {
  EXPECT_THROW(fig6c_singular_values(Eigen::VectorXd()), std::invalid_argument);
  Eigen::VectorXd bad(2);
  bad << 1.0, -1.0;
  EXPECT_THROW(fig6c_singular_values(bad), std::invalid_argument);
}

TEST(Fig17, OriginalOursAndReducedControllers) {
  const Fig17Data d = fig17_singular_values();
  EXPECT_DOUBLE_EQ(d.ours_vartheta, 0.765625);  // Section 5.1's 0.76563
  EXPECT_EQ(d.ours.nstates(), 8);
  ASSERT_EQ(d.reduced.size(), 3U);
  const lti::TransferFunction c56 = plant::paper_transfer_function("C_hinf");
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  for (const lti::TransferFunction& r : d.reduced) {
    // Routh-table reduction keeps the constant terms N(0), D(0) exactly: the DC gain
    // 770.2/1.13e7 = 6.816e-5 (Appendix: 6.82e-5).
    EXPECT_NEAR(r.dcgain(), c56.dcgain(), 1e-12 * c56.dcgain());
  }
  EXPECT_EQ(d.reduced[0].den().degree(), 2);
  EXPECT_EQ(d.reduced[2].den().degree(), 0);
  const FrequencyFigure& fig = d.figure;
  for (double w : {1e-3, 0.1, 1.0, 30.0, 1e3}) {
    const std::size_t i = nearest(fig.omega, w);
    const std::complex<double> s(0.0, fig.omega[i]);
    EXPECT_NEAR(fig.at("C56").magnitude_db[i], db(c56(s)), 1e-9);
    EXPECT_NEAR(fig.at("C_ours").magnitude_db[i], db(d.ours(s)(0, 0)), 1e-8);
    EXPECT_NEAR(fig.at("C_r2").magnitude_db[i], db(d.reduced[0](s)), 1e-9);
    EXPECT_NEAR(fig.at("C_r1").magnitude_db[i], db(d.reduced[1](s)), 1e-9);
    EXPECT_NEAR(fig.at("C_r0").magnitude_db[i], db(d.reduced[2](s)), 1e-9);
    EXPECT_NEAR(fig.at("G_N*C56").magnitude_db[i], db(g(s) * c56(s)), 1e-9);
    EXPECT_NEAR(fig.at("G_N*C_ours").magnitude_db[i], db(g(s) * d.ours(s)(0, 0)), 1e-7);
    EXPECT_NEAR(fig.at("G_N*C_r0").magnitude_db[i], db(g(s) * d.reduced[2](s)), 1e-9);
  }
  // The zeroth-order controller is flat at 20 log10(770.2/1.13e7) = −83.33 dB.
  EXPECT_NEAR(fig.at("C_r0").magnitude_db.front(), 20.0 * std::log10(770.2 / 1.13e7), 1e-9);
  EXPECT_NEAR(fig.at("C_r0").magnitude_db.back(), 20.0 * std::log10(770.2 / 1.13e7), 1e-9);
}

TEST(Fig17, OurControllerIsEq56TimesALag) {
  // docs/hinf.md: C_ours ≈ C56 · 193/(s + 169). The fit here takes k and a from the exact
  // asymptotes of the ratio (k = 194.3, a = 171.3; max deviation 0.29 dB on this grid); eq (56)
  // is printed to 1-4 digits per coefficient, so the agreement is checked to 1 dB, not tighter.
  const Fig17Data d = fig17_singular_values();
  ASSERT_EQ(d.ratio_db.size(), d.figure.omega.size());
  EXPECT_NEAR(d.lag_gain, 193.0, 0.03 * 193.0);
  EXPECT_NEAR(d.lag_pole, 169.0, 0.03 * 169.0);
  EXPECT_LT(d.lag_max_deviation_db, 1.0);
}

}  // namespace
}  // namespace hevctl::study
