// SPDX-License-Identifier: GPL-3.0-or-later
// Disk margins (disk_margin.h; Seiler, Packard & Gahinet, IEEE CSM 40(5), 2020). References:
// - the closed form of L = 1/s (derived below);
// - the identities σ = 1 ↔ α = 1/‖S‖∞ and σ = -1 ↔ α = 1/‖T‖∞ (the paper's "Special cases"),
//   with ‖S‖∞, ‖T‖∞ from lti::hinf_norm;
// - an independent dense-grid evaluation of sup_ω |S(jω) + (σ-1)/2| from the loop's
//   polynomials (4000 log points over 1e-4..1e5 rad/s, golden-section refined), to 1e-6;
// - the gain interval and phase margin formulas checked against the disk itself: the points
//   γ_min, γ_max and e^{±jφ_m} lie on the disk boundary |δ(f)| = α.
#include "hevctl/lti/disk_margin.h"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/lti/norms.h"
#include "hevctl/lti/polynomial.h"

namespace hevctl::lti {
namespace {

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

TransferFunction tf_of(std::vector<double> num, std::vector<double> den) {
  return {Polynomial(std::move(num)), Polynomial(std::move(den))};
}

// |S(jω) + (σ-1)/2| from the polynomials: S = den/(den + num).
double shifted_sensitivity(const TransferFunction& l, double sigma, double w) {
  const Complex n = l.num().at_jw(w);
  const Complex d = l.den().at_jw(w);
  return std::abs(d / (d + n) + (sigma - 1.0) / 2.0);
}

double grid_alpha(const TransferFunction& l, double sigma) {
  const int points = 4000;
  double best = std::abs(1.0 / (1.0 + l.dcgain()) + (sigma - 1.0) / 2.0);
  if (!std::isfinite(l.dcgain())) best = std::abs((sigma - 1.0) / 2.0);
  // ω → ∞: S → 1/(1 + L(∞)).
  const double l_inf = l.is_strictly_proper() ? 0.0 : l.num().leading() / l.den().leading();
  best = std::max(best, std::abs(1.0 / (1.0 + l_inf) + (sigma - 1.0) / 2.0));
  double best_x = 0.0;
  double grid_best = -1.0;
  for (int i = 0; i < points; ++i) {
    const double x = -4.0 + 9.0 * i / (points - 1);
    const double v = shifted_sensitivity(l, sigma, std::pow(10.0, x));
    if (v > grid_best) {
      grid_best = v;
      best_x = x;
    }
  }
  double a = best_x - 9.0 / points;
  double b = best_x + 9.0 / points;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 200; ++it) {
    const double c = b - g * (b - a);
    const double d = a + g * (b - a);
    if (shifted_sensitivity(l, sigma, std::pow(10.0, c)) >
        shifted_sensitivity(l, sigma, std::pow(10.0, d))) {
      b = d;
    } else {
      a = c;
    }
  }
  best = std::max({best, grid_best, shifted_sensitivity(l, sigma, std::pow(10.0, (a + b) / 2))});
  return 1.0 / best;
}

// |δ| of the perturbation f = (1 + (1-σ)/2 δ)/(1 - (1+σ)/2 δ): δ = (f - 1)/((1-σ)/2 + (1+σ)/2 f).
double delta_of(Complex f, double sigma) {
  return std::abs((f - 1.0) / ((1.0 - sigma) / 2.0 + (1.0 + sigma) / 2.0 * f));
}

// L = 1/s: S = s/(s+1), T = 1/(s+1). σ = 0: S - 1/2 = (s - 1)/(2(s + 1)) is all-pass with
// magnitude 1/2, so α = 2, [γ_min, γ_max] = [0, ∞), φ_m = 2 atan(1) = 90°. σ = 1: ‖S‖∞ = 1 (at
// ω → ∞), α = 1, [1/2, ∞), cos φ_m = γ_min = 1/2, φ_m = 60°. σ = -1: ‖T‖∞ = 1 (at ω = 0),
// α = 1, [0, 2], cos φ_m = (1 + 0)/(0 + 2), φ_m = 60°.
TEST(DiskMargin, IntegratorClosedForm) {
  const TransferFunction l = tf_of({1.0}, {1.0, 0.0});
  const DiskMargin m0 = disk_margin(l);
  EXPECT_TRUE(m0.closed_loop_stable);
  EXPECT_NEAR(m0.alpha, 2.0, 1e-9);
  EXPECT_NEAR(m0.gain_min, 0.0, 1e-9);
  EXPECT_EQ(m0.gain_max, kInf);
  EXPECT_NEAR(m0.phase_margin_deg, 90.0, 1e-7);
  EXPECT_EQ(m0.skew, 0.0);

  const DiskMargin m1 = disk_margin(l, 1.0);
  EXPECT_NEAR(m1.alpha, 1.0, 1e-9);
  EXPECT_NEAR(m1.gain_min, 0.5, 1e-9);
  EXPECT_EQ(m1.gain_max, kInf);
  EXPECT_NEAR(m1.phase_margin_deg, 60.0, 1e-6);

  const DiskMargin mm1 = disk_margin(l, -1.0);
  EXPECT_NEAR(mm1.alpha, 1.0, 1e-9);
  EXPECT_NEAR(mm1.gain_min, 0.0, 1e-9);
  EXPECT_NEAR(mm1.gain_max, 2.0, 1e-9);
  EXPECT_NEAR(mm1.phase_margin_deg, 60.0, 1e-6);
  EXPECT_NEAR(mm1.frequency_rad_s, 0.0, 1e-6);
}

// The balanced disk's phase margin is 2 atan(α/2) and its gain interval [(2-α)/(2+α),
// (2+α)/(2-α)] (the paper's balanced case, σ = 0).
TEST(DiskMargin, BalancedDiskFormulas) {
  const TransferFunction l = tf_of({25.0}, {1.0, 10.0, 10.0, 10.0});
  const DiskMargin m = disk_margin(l);
  ASSERT_TRUE(m.closed_loop_stable);
  const double a = m.alpha;
  EXPECT_NEAR(m.phase_margin_deg, 2.0 * std::atan(a / 2.0) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(m.gain_min, (2.0 - a) / (2.0 + a), 1e-14);
  EXPECT_NEAR(m.gain_max, (2.0 + a) / (2.0 - a), 1e-12);
  std::printf(
      "[ disk margin ] 25/(s^3+10s^2+10s+10), sigma 0: alpha %.10g at %.10g rad/s, "
      "gain [%.10g, %.10g], phase %.10g deg\n",
      m.alpha, m.frequency_rad_s, m.gain_min, m.gain_max, m.phase_margin_deg);
}

// The paper's special cases: σ = 1 ↔ 1/‖S‖∞, σ = -1 ↔ 1/‖T‖∞.
TEST(DiskMargin, SkewOneAndMinusOneAreTheSensitivityPeaks) {
  for (const TransferFunction& l :
       {tf_of({25.0}, {1.0, 10.0, 10.0, 10.0}), tf_of({2.0, 1.0}, {1.0, 1.0, 0.0, 0.0}),
        tf_of({4.0}, {1.0, 2.0, 1.0})}) {
    SCOPED_TRACE(l.to_string());
    const StateSpace lss = ss(l);
    const StateSpace one(Eigen::MatrixXd::Identity(1, 1));
    const double s_peak = hinf_norm(feedback(one, lss)).value;
    const double t_peak = hinf_norm(feedback(lss, one)).value;
    EXPECT_NEAR(disk_margin(l, 1.0).alpha, 1.0 / s_peak, 1e-9 / s_peak);
    EXPECT_NEAR(disk_margin(l, -1.0).alpha, 1.0 / t_peak, 1e-9 / t_peak);
  }
}

// Against the independent grid, for several loops and skews; and the disk boundary passes
// through γ_min, γ_max (when finite) and e^{jφ_m}.
TEST(DiskMargin, AgreesWithDenseGridAndTheDiskGeometry) {
  // eq (28) (G_N) times eq (56) (C_hinf) of the paper, and textbook loops.
  const TransferFunction g_n = tf_of({5e7}, {1, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4});
  const TransferFunction c_hinf = tf_of({0.23, 183.7, 2.1e4, 5e5, 2.1e6, 3.1e6, 1.53e6, 770.2},
                                        {1, 824.4, 1.15e5, 5.16e6, 1.12e8, 1.23e9, 1.13e9, 1.13e7});
  const std::vector<TransferFunction> loops = {tf_of({25.0}, {1.0, 10.0, 10.0, 10.0}),
                                               tf_of({2.0, 1.0}, {1.0, 1.0, 0.0, 0.0}),
                                               tf_of({4.0}, {1.0, 2.0, 1.0}),
                                               tf_of({1.0}, {1.0, 1.0, 0.0}),
                                               g_n * c_hinf,
                                               g_n * TransferFunction(1e-4)};
  for (const TransferFunction& l : loops) {
    for (double sigma : {-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 3.0}) {
      SCOPED_TRACE(l.to_string() + " sigma " + std::to_string(sigma));
      const DiskMargin m = disk_margin(l, sigma);
      ASSERT_TRUE(m.closed_loop_stable) << m.message;
      const double want = grid_alpha(l, sigma);
      EXPECT_NEAR(m.alpha, want, 1e-6 * want);
      if (m.alpha * (1.0 + sigma) < 2.0 - 1e-9) {
        EXPECT_NEAR(delta_of(m.gain_max, sigma), m.alpha, 1e-9 * m.alpha);
      } else {
        EXPECT_EQ(m.gain_max, kInf);
      }
      if (m.gain_min != -(1.0 - sigma) / (1.0 + sigma)) {
        EXPECT_NEAR(delta_of(m.gain_min, sigma), m.alpha, 1e-9 * m.alpha);
      }
      if (m.phase_margin_deg > 1e-6 && m.phase_margin_deg < 180.0 - 1e-6) {
        const Complex f = std::polar(1.0, m.phase_margin_deg * std::numbers::pi / 180.0);
        EXPECT_NEAR(delta_of(f, sigma), m.alpha, 1e-7 * m.alpha);
      }
      // The frequency is where the peak is attained.
      if (std::isfinite(m.frequency_rad_s) && m.frequency_rad_s > 0.0) {
        EXPECT_NEAR(shifted_sensitivity(l, sigma, m.frequency_rad_s), 1.0 / m.alpha,
                    1e-6 / m.alpha);
      }
    }
  }
  const DiskMargin paper = disk_margin(g_n * c_hinf);
  std::printf(
      "[ disk margin ] G_N*C_hinf (eqs 28, 56), sigma 0: alpha %.10g at %.10g rad/s, "
      "gain [%.10g, %.10g], phase %.10g deg\n",
      paper.alpha, paper.frequency_rad_s, paper.gain_min, paper.gain_max, paper.phase_margin_deg);
}

// An unstable closed loop has no disk margin: status, alpha = 0, the gain interval {1}.
// L = -2/(s + 1): 1 + L = (s - 1)/(s + 1), a closed-loop pole at s = +1.
TEST(DiskMargin, UnstableClosedLoopIsAStatus) {
  const DiskMargin m = disk_margin(tf_of({-2.0}, {1.0, 1.0}));
  EXPECT_FALSE(m.closed_loop_stable);
  EXPECT_EQ(m.alpha, 0.0);
  EXPECT_EQ(m.gain_min, 1.0);
  EXPECT_EQ(m.gain_max, 1.0);
  EXPECT_EQ(m.phase_margin_deg, 0.0);
  EXPECT_TRUE(std::isnan(m.frequency_rad_s));
  EXPECT_NE(m.message.find("not stable"), std::string::npos);
}

TEST(DiskMargin, BadInputThrows) {
  const TransferFunction l = tf_of({1.0}, {1.0, 0.0});
  EXPECT_THROW(disk_margin(l, std::nan("")), std::invalid_argument);
  EXPECT_THROW(disk_margin(l, kInf), std::invalid_argument);
  EXPECT_THROW(disk_margin(tf_of({1.0, 0.0, 0.0}, {1.0, 1.0})), std::invalid_argument);
  EXPECT_THROW(disk_margin(tf_of({-1.0, 0.0}, {1.0, 1.0})), std::invalid_argument);  // 1 + L(∞) = 0
}

}  // namespace
}  // namespace hevctl::lti
