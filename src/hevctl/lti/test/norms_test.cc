// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/norms.h"

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/test_support/linear_algebra.h"
#include "hevctl/test_support/random.h"

namespace hevctl::lti {
namespace {

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

double sigma_max(const StateSpace& sys, double omega) {
  return test_support::largest_singular_value(sys({0.0, omega}));
}

using test_support::random_matrix;

Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
  r.topLeftCorner(x.rows(), x.cols()) = x;
  r.bottomRightCorner(y.rows(), y.cols()) = y;
  return r;
}

TransferFunction second_order(double k, double zeta, double wn) {
  return {Polynomial{k * wn * wn}, Polynomial{1.0, 2.0 * zeta * wn, wn * wn}};
}

// Default tol = 1e-10: AB13DD's result is a lower bound within a relative 1e-10 of the norm,
// so analytic values are checked to 1e-9 relative.
constexpr double kValueTol = 1e-9;

TEST(HinfNormTest, FirstOrderLagPeaksAtZeroFrequency) {
  // ||1/(s+a)||inf = 1/a at omega = 0 (|G(jw)| = 1/sqrt(w^2 + a^2) decreases).
  for (double a : {0.5, 2.0, 100.0}) {
    const HinfNorm h = hinf_norm(TransferFunction(Polynomial{1.0}, Polynomial{1.0, a}));
    ASSERT_TRUE(h.ok) << h.message;
    EXPECT_NEAR(h.value, 1.0 / a, kValueTol / a) << "a = " << a;
    EXPECT_NEAR(h.peak_frequency, 0.0, 1e-6 * a) << "a = " << a;
  }
}

TEST(HinfNormTest, SecondOrderResonancePeak) {
  // k wn^2/(s^2 + 2 zeta wn s + wn^2), zeta < 1/sqrt(2): peak k/(2 zeta sqrt(1 - zeta^2)) at
  // wn sqrt(1 - 2 zeta^2) (Ogata, Modern Control Engineering, resonant peak M_r and w_r).
  for (double zeta : {0.05, 0.2, 0.5, 0.7}) {
    for (double wn : {1.0, 12.0}) {
      const double k = 2.0;
      const HinfNorm h = hinf_norm(second_order(k, zeta, wn));
      ASSERT_TRUE(h.ok) << h.message;
      const double peak = k / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
      const double wr = wn * std::sqrt(1.0 - 2.0 * zeta * zeta);
      EXPECT_NEAR(h.value, peak, kValueTol * peak) << "zeta " << zeta << " wn " << wn;
      // The peak is flat: a relative error tol in the gain leaves about sqrt(tol) in omega.
      EXPECT_NEAR(h.peak_frequency, wr, 1e-4 * wn) << "zeta " << zeta << " wn " << wn;
    }
  }
}

TEST(HinfNormTest, BiproperPeakAtInfiniteFrequency) {
  // |(100 s + 1)/(s + 100)|^2 = (1 + 1e4 w^2)/(w^2 + 1e4) rises monotonically to 100^2.
  const HinfNorm h = hinf_norm(TransferFunction(Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0}));
  ASSERT_TRUE(h.ok) << h.message;
  EXPECT_NEAR(h.value, 100.0, 100.0 * kValueTol);
  EXPECT_EQ(h.peak_frequency, kInf);
}

TEST(HinfNormTest, DiagonalMimoIsLargestChannel) {
  // diag(1/(s+1), 3/(s^2 + 0.2 s + 1), 0.5): norms 1, 3/(2*0.1*sqrt(0.99)), 0.5.
  const StateSpace g1 = ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}));
  const StateSpace g2 = ss(second_order(3.0, 0.1, 1.0));
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  d(2, 2) = 0.5;
  const int n = g1.nstates() + g2.nstates();
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  b.topLeftCorner(n, 2) = block_diagonal(g1.b(), g2.b());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, n);
  c.topLeftCorner(2, n) = block_diagonal(g1.c(), g2.c());
  const StateSpace sys(block_diagonal(g1.a(), g2.a()), b, c, d);
  const HinfNorm h = hinf_norm(sys);
  ASSERT_TRUE(h.ok) << h.message;
  const double peak = 3.0 / (2.0 * 0.1 * std::sqrt(0.99));
  EXPECT_NEAR(h.value, peak, kValueTol * peak);
  EXPECT_NEAR(h.peak_frequency, std::sqrt(1.0 - 2.0 * 0.01), 1e-4);
}

TEST(HinfNormTest, UnstableOrMarginalSystemHasInfiniteNorm) {
  for (const TransferFunction& g :
       {TransferFunction(Polynomial{1.0}, Polynomial{1.0, -1.0}),      // pole at +1
        TransferFunction(Polynomial{1.0}, Polynomial{1.0, 0.0}),       // integrator
        TransferFunction(Polynomial{1.0}, Polynomial{1.0, 0.0, 4.0}),  // poles at +-2j
        TransferFunction(Polynomial{1.0, 1.0}, Polynomial{1.0, -0.1, 9.0})}) {
    const HinfNorm h = hinf_norm(g);
    EXPECT_TRUE(h.ok) << g.to_string();
    EXPECT_EQ(h.value, kInf) << g.to_string();
  }
}

TEST(HinfNormTest, StaticGainIsLargestSingularValue) {
  // sigma_max([1 2; 3 4]) = sqrt(15 + sqrt(221)) (eigenvalues of D^T D = [10 14; 14 20]).
  Eigen::MatrixXd d(2, 2);
  d << 1, 2, 3, 4;
  const HinfNorm h = hinf_norm(StateSpace(d));
  ASSERT_TRUE(h.ok);
  EXPECT_NEAR(h.value, std::sqrt(15.0 + std::sqrt(221.0)), 1e-14 * 6.0);
  EXPECT_EQ(hinf_norm(TransferFunction(-2.5)).value, 2.5);
}

TEST(HinfNormTest, ZeroInputMatrixLeavesFeedthrough) {
  // B = 0: no dynamics reach the output, the norm is sigma_max(D) (here 0 and then 0.25).
  const Eigen::MatrixXd a = -Eigen::MatrixXd::Identity(2, 2);
  const StateSpace no_d(a, Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Ones(1, 2),
                        Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(hinf_norm(no_d).value, 0.0);
  const StateSpace with_d(a, Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Ones(1, 2),
                          Eigen::MatrixXd::Constant(1, 1, -0.25));
  EXPECT_NEAR(hinf_norm(with_d).value, 0.25, 1e-15);
}

TEST(HinfNormTest, RejectsToleranceOutsideUnitInterval) {
  const StateSpace g = ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}));
  EXPECT_THROW(hinf_norm(g, -1e-3), std::invalid_argument);
  EXPECT_THROW(hinf_norm(g, 1.0), std::invalid_argument);
  EXPECT_THROW(hinf_norm(g, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// Largest sigma_max on a log grid, then refined by golden-section search around the best grid
// point (sigma_max is smooth near an isolated peak).
struct GridPeak {
  double value;
  double omega;
};

GridPeak grid_peak(const StateSpace& sys, double w_lo, double w_hi, int points) {
  GridPeak best{sigma_max(sys, 0.0), 0.0};
  std::vector<double> w(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    w[i] = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / (points - 1));
    const double v = sigma_max(sys, w[i]);
    if (v > best.value) best = {v, w[i]};
  }
  return best;
}

GridPeak refine(const StateSpace& sys, GridPeak coarse, double ratio) {
  double lo = coarse.omega / ratio;
  double hi = coarse.omega * ratio;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 200; ++it) {
    const double x1 = hi - g * (hi - lo);
    const double x2 = lo + g * (hi - lo);
    if (sigma_max(sys, x1) > sigma_max(sys, x2)) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  const double w = 0.5 * (lo + hi);
  const double v = sigma_max(sys, w);
  return v > coarse.value ? GridPeak{v, w} : coarse;
}

TEST(HinfNormTest, RandomStableSystemAgreesWithFrequencyGrid) {
  std::mt19937 gen(20240601);
  const int n = 6;
  Eigen::MatrixXd a = random_matrix(gen, n, n);
  const Eigen::VectorXcd eig = test_support::eigenvalues(a);
  a -= (eig.real().maxCoeff() + 0.1) * Eigen::MatrixXd::Identity(n, n);
  const StateSpace sys(a, random_matrix(gen, n, 2), random_matrix(gen, 3, n),
                       0.1 * random_matrix(gen, 3, 2));
  ASSERT_TRUE(sys.is_stable());
  const HinfNorm h = hinf_norm(sys);
  ASSERT_TRUE(h.ok) << h.message;
  // Certificate 1: the returned frequency attains the returned gain.
  ASSERT_TRUE(std::isfinite(h.peak_frequency));
  EXPECT_NEAR(sigma_max(sys, h.peak_frequency), h.value, 1e-9 * h.value);
  // Certificate 2: nothing on a dense grid exceeds it (up to AB13DD's relative tol 1e-10).
  const GridPeak coarse = grid_peak(sys, 1e-3, 1e3, 4000);
  EXPECT_GE(h.value * (1.0 + 1e-10), coarse.value);
  EXPECT_GE(h.value * (1.0 + 1e-10), sigma_max(sys, 1e6));
  // ... and the refined grid maximum is the norm to 1e-6.
  const GridPeak fine = refine(sys, coarse, 1.01);
  EXPECT_NEAR(fine.value, h.value, 1e-6 * h.value);
}

TEST(HinfNormTest, PaperPlantGainIsAttainedAndNotExceeded) {
  // G_N, eq (28): coefficients 1 ... 5e7. The norm is certified, not stored: it is attained
  // at the returned frequency and no grid point exceeds it.
  const TransferFunction g(Polynomial{5e7}, Polynomial{1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4});
  const HinfNorm h = hinf_norm(g);
  ASSERT_TRUE(h.ok) << h.message;
  ASSERT_TRUE(std::isfinite(h.peak_frequency));
  EXPECT_NEAR(std::abs(g.freqresp(h.peak_frequency)), h.value, 1e-9 * h.value);
  const StateSpace sys = ss(g);
  const GridPeak coarse = grid_peak(sys, 1e-5, 1e4, 3000);
  EXPECT_GE(h.value * (1.0 + 1e-10), coarse.value);
  // |G(0)| = 5e7/25.4 is a lower bound (exact rational).
  EXPECT_GE(h.value * (1.0 + 1e-10), 5e7 / 25.4);
}

TEST(HinfNormTest, PoorlyScaledFeedbackRealizationStillFindsThePeak) {
  // Regression: S = 1/(1 + 1e-4 G_N) built by state-space interconnection has B ~ 1e-7 and
  // C ~ 500; plain AB13DD stopped at 1.09582 (w = 0.58). Octave's norm(S, inf) and a dense grid
  // (tools/reference/analyze_reference.json, loop "G_N*1e-4") give 1.0967814836 at w = 0.5213.
  const TransferFunction g(Polynomial{5e7}, Polynomial{1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4});
  const StateSpace loop = series(ss(TransferFunction(1e-4)), ss(g));
  const StateSpace s = feedback(StateSpace(Eigen::MatrixXd::Identity(1, 1)), loop);
  const HinfNorm h = hinf_norm(s);
  ASSERT_TRUE(h.ok) << h.message;
  EXPECT_NEAR(h.value, 1.096781483596775, 1e-9);
  EXPECT_NEAR(h.peak_frequency, 0.5213, 1e-3);
}

}  // namespace
}  // namespace hevctl::lti
