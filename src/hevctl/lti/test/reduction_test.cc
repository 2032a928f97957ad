// SPDX-License-Identifier: GPL-3.0-or-later
// Model-order reduction (reduction.h). The paper's own case (eq 56 and its Appendix) needs the
// plant module's data and is tested in src/hevctl/cli/test/reduce_test.cc; here: hand-derived
// examples (the derivations are in the comments), analytic Hankel singular values, and seeded
// property tests (DC gain, moments, stability, the balanced-truncation error bound).
#include "hevctl/lti/reduction.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/lti/norms.h"
#include "hevctl/lti/polynomial.h"

namespace hevctl::lti {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using Complex = std::complex<double>;

// (s+1)(s+2)(s+3)(s+4) and the numerator s^3 + 7 s^2 + 24 s + 24: the fourth-order example
// used throughout the reduction literature since Shamash (1975) and Hutton & Friedland (1975).
TransferFunction fourth_order_example() {
  return {Polynomial{1.0, 7.0, 24.0, 24.0}, Polynomial{1.0, 10.0, 35.0, 50.0, 24.0}};
}

void expect_poly_near(const Polynomial& got, const std::vector<double>& want, double rel_tol) {
  ASSERT_EQ(got.coefficients().size(), want.size()) << got.to_string();
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got.coefficients()[i], want[i], rel_tol * std::max(1.0, std::abs(want[i])))
        << "coefficient " << i << " of " << got.to_string();
  }
}

// Coefficients scaled so that the denominator's leading coefficient is 1 (a TF has no unique
// scaling).
TransferFunction monic(const TransferFunction& g) { return g.normalized(); }

bool hurwitz_by_roots(const Polynomial& p) {
  const auto r = p.roots();
  return std::all_of(r.begin(), r.end(), [](const Complex& z) { return z.real() < 0.0; });
}

// A random stable SISO system of order n: poles with real parts in [-10, -0.1] (a complex
// pair with probability 1/2 while room is left), numerator of degree n-1 (strictly proper) or
// n with random coefficients in [-1, 1] (leading one kept away from 0).
TransferFunction random_stable(std::mt19937& gen, int n, bool biproper) {
  std::uniform_real_distribution<double> re(-10.0, -0.1);
  std::uniform_real_distribution<double> im(0.1, 5.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  std::vector<Complex> poles;
  while (static_cast<int>(poles.size()) < n) {
    if (static_cast<int>(poles.size()) + 2 <= n && coin(gen) < 0.5) {
      const double a = re(gen);
      const double b = im(gen);
      poles.emplace_back(a, b);
      poles.emplace_back(a, -b);
    } else {
      poles.emplace_back(re(gen), 0.0);
    }
  }
  const int m = biproper ? n : n - 1;
  std::vector<double> num(static_cast<std::size_t>(m + 1));
  for (auto& c : num) c = coef(gen);
  num[0] = num[0] >= 0.0 ? num[0] + 0.5 : num[0] - 0.5;
  num.back() = num.back() >= 0.0 ? num.back() + 0.1 : num.back() - 0.1;  // non-zero DC gain
  return {Polynomial(num), Polynomial::from_roots(poles)};
}

// --- routh_table --------------------------------------------------------------------------

TEST(RouthTableTest, RowsHaveNaturalLengthAndEvenRowsEndInTheConstant) {
  // (s+1)(s+2)(s+3)(s+4) = s^4 + 10 s^3 + 35 s^2 + 50 s + 24, by hand:
  //   s^4: 1 35 24 | s^3: 10 50 | s^2: 35 - 50/10 = 30, 24 | s^1: 50 - (10/30) 24 = 42 |
  //   s^0: 24.
  const RouthTable t = routh_table(Polynomial{1.0, 10.0, 35.0, 50.0, 24.0});
  ASSERT_TRUE(t.complete);
  const std::vector<std::vector<double>> want = {{1, 35, 24}, {10, 50}, {30, 24}, {42}, {24}};
  ASSERT_EQ(t.rows.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(t.rows[i].size(), want[i].size()) << "row " << i;
    for (std::size_t j = 0; j < want[i].size(); ++j) {
      EXPECT_NEAR(t.rows[i][j], want[i][j], 1e-14 * want[i][j]) << i << "," << j;
    }
  }
}

TEST(RouthTableTest, StopsAtZeroPivot) {
  // s^3 + s^2 + s + 1: s^1 row is 1 - 1*1/1 = 0, so the s^0 row cannot be formed.
  const RouthTable t = routh_table(Polynomial{1.0, 1.0, 1.0, 1.0});
  EXPECT_FALSE(t.complete);
  EXPECT_EQ(t.zero_pivot_power, 1);
  EXPECT_EQ(t.rows.size(), 3u);
  EXPECT_THROW(routh_table(Polynomial()), std::invalid_argument);
}

TEST(RouthTableTest, NextRowReplaysTheRecursion) {
  const RouthTable t = routh_table(Polynomial{1.0, 10.0, 35.0, 50.0, 24.0});
  for (std::size_t i = 2; i < t.rows.size(); ++i) {
    const auto row = routh_next_row(t.rows[i - 2], t.rows[i - 1]);
    ASSERT_EQ(row.size(), t.rows[i].size());
    for (std::size_t j = 0; j < row.size(); ++j) EXPECT_EQ(row[j], t.rows[i][j]);
  }
  EXPECT_THROW(routh_next_row({1.0, 2.0}, {0.0, 1.0}), std::invalid_argument);
}

// --- Krishnamurthy-Seshadri -----------------------------------------------------------------

TEST(RouthTableReductionTest, ThirdOrderByHand) {
  // G = (2 s^2 + 7 s + 8)/(s^3 + 6 s^2 + 11 s + 6). By hand:
  //   D array: s^3 [1 11], s^2 [6 6], s^1 [11 - (1/6) 6 = 10], s^0 [6];
  //   N array: s^2 [2 8], s^1 [7], s^0 [8].
  // k = 2 (q = k - 1 = 1): N_1 = 7 s + 8 (rows s^1, s^0), D_2 = 6 s^2 + 10 s + 6 (s^2, s^1).
  // k = 1 (q = 0):         N_0 = 8,                       D_1 = 10 s + 6.
  // k = 0:                 8/6.
  const TransferFunction g(Polynomial{2.0, 7.0, 8.0}, Polynomial{1.0, 6.0, 11.0, 6.0});
  const auto r2 = routh_table_reduction(g, 2).reduced;
  expect_poly_near(r2.num(), {7.0, 8.0}, 1e-14);
  expect_poly_near(r2.den(), {6.0, 10.0, 6.0}, 1e-14);
  const auto r1 = routh_table_reduction(g, 1).reduced;
  expect_poly_near(r1.num(), {8.0}, 1e-14);
  expect_poly_near(r1.den(), {10.0, 6.0}, 1e-14);
  EXPECT_NEAR(routh_table_reduction(g, 0).reduced.dcgain(), 8.0 / 6.0, 1e-15);
}

TEST(RouthTableReductionTest, FourthOrderExampleToSecondOrder) {
  // fourth_order_example(), by hand: D array rows s^2 [30 24], s^1 [42] (see RouthTableTest);
  // N = s^3 + 7 s^2 + 24 s + 24: s^3 [1 24], s^2 [7 24], s^1 [24 - 24/7 = 144/7], s^0 [24].
  // k = 2, q = 1: G_2 = (144/7 s + 24)/(30 s^2 + 42 s + 24).
  const RouthReduction r = routh_table_reduction(fourth_order_example(), 2);
  expect_poly_near(r.reduced.num(), {144.0 / 7.0, 24.0}, 1e-14);
  expect_poly_near(r.reduced.den(), {30.0, 42.0, 24.0}, 1e-14);
  EXPECT_EQ(r.numerator_table.rows.size(), 4u);
  EXPECT_EQ(r.denominator_table.rows.size(), 5u);
  // DC gain kept (1), but not the first moment: c_1 = -13/12 for G (power series about 0),
  // (144/7 * 24 - 24 * 42)/24^2 = -25/28 for G_2. The moment-matching method is
  // Hutton-Friedland's (below).
  const auto c = power_series_at_zero(fourth_order_example(), 2);
  const auto cr = power_series_at_zero(r.reduced, 2);
  EXPECT_NEAR(c[0], 1.0, 1e-15);
  EXPECT_NEAR(cr[0], 1.0, 1e-15);
  EXPECT_NEAR(c[1], -13.0 / 12.0, 1e-14);
  EXPECT_NEAR(cr[1], -25.0 / 28.0, 1e-14);
}

TEST(RouthTableReductionTest, ConstantNumeratorKeepsConstant) {
  // 24/((s+1)(s+2)(s+3)(s+4)) to order 2: q = max(2 - 4, 0) = 0, N_0 = 24, so
  // G_2 = 24/(30 s^2 + 42 s + 24) (DC gain 1).
  const TransferFunction g(Polynomial{24.0}, Polynomial{1.0, 10.0, 35.0, 50.0, 24.0});
  const auto r = routh_table_reduction(g, 2).reduced;
  expect_poly_near(r.num(), {24.0}, 1e-14);
  expect_poly_near(r.den(), {30.0, 42.0, 24.0}, 1e-14);
}

TEST(RouthTableReductionTest, RejectsBadOrdersAndImproperSystems) {
  const TransferFunction g = fourth_order_example();
  for (int k : {-1, 4, 5}) {
    EXPECT_THAT([&] { (void)routh_table_reduction(g, k); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("order " + std::to_string(k))));
  }
  EXPECT_THROW(
      routh_table_reduction(TransferFunction(Polynomial{1.0, 0.0, 0.0}, Polynomial{1.0, 1.0}), 0),
      std::invalid_argument);
  // s^3 + s^2 + s + 1 has a zero pivot in the s^1 row: the row of s^0 is needed for k = 1.
  EXPECT_THROW(
      routh_table_reduction(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0, 1.0, 1.0}), 1),
      std::invalid_argument);
}

TEST(RouthTableReductionTest, KeepsDcGainAndStabilityOnRandomStableSystems) {
  // Property (Krishnamurthy & Seshadri 1978): the last entries of the even rows are N(0) and
  // D(0) exactly, and a Hurwitz D has a positive first column, so D_k is Hurwitz.
  std::mt19937 gen(20240611);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 7;
    const TransferFunction g = random_stable(gen, n, trial % 2 == 0);
    for (int k = 0; k < n; ++k) {
      const TransferFunction r = routh_table_reduction(g, k).reduced;
      EXPECT_EQ(r.den().degree(), k);
      EXPECT_EQ(r.num().coefficient(0), g.num().coefficient(0)) << g.to_string() << " k " << k;
      EXPECT_EQ(r.den().coefficient(0), g.den().coefficient(0)) << g.to_string() << " k " << k;
      EXPECT_TRUE(hurwitz_by_roots(r.den())) << g.to_string() << " k " << k;
    }
  }
}

// --- Hutton-Friedland ---------------------------------------------------------------------

TEST(HuttonFriedlandTest, FourthOrderExampleByHand) {
  // fourth_order_example(). Reciprocal D̂ = 24 s^4 + 50 s^3 + 35 s^2 + 10 s + 1, alpha table:
  //   [24 35 1], [50 10], [35 - 0.48*10 = 30.2, 1], [10 - (50/30.2)*1 = 1260/151], [1];
  //   alpha = 24/50, 50/30.2, 30.2/(1260/151), (1260/151)/1.
  // N̂ = 24 s^3 + 24 s^2 + 7 s + 1 = sum beta_i R_i: beta_1 = 24/50 = 0.48, remainder
  //   24 s^2 + 2.2 s + 1; beta_2 = 24/30.2, remainder 2.2 s + 1 - 24/30.2; beta_3 = 2.2/(1260/151);
  //   beta_4 = 1 - 24/30.2.
  // k = 2: D̂_2 = a1 a2 s^2 + a2 s + 1, N̂_2 = b1 a2 s + b2, reversed:
  //   G_2 = (b2 s + b1 a2)/(s^2 + a2 s + a1 a2) = (120 s + 120)/(151 s^2 + 250 s + 120),
  // i.e. 0.7947 (s + 1)/(s^2 + 1.6556 s + 0.7947), the second-order Routh approximant of this
  // example in the literature; it keeps c_0 = 1 and c_1 = -13/12.
  const HuttonFriedlandReduction r = hutton_friedland_reduction(fourth_order_example(), 2);
  ASSERT_EQ(r.alpha.size(), 4u);
  ASSERT_EQ(r.beta.size(), 4u);
  const double a3 = 30.2 / (1260.0 / 151.0);
  const std::vector<double> alpha = {0.48, 50.0 / 30.2, a3, 1260.0 / 151.0};
  const std::vector<double> beta = {0.48, 24.0 / 30.2, 2.2 / (1260.0 / 151.0), 1.0 - 24.0 / 30.2};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.alpha[i], alpha[i], 1e-13 * alpha[i]) << "alpha " << i + 1;
    EXPECT_NEAR(r.beta[i], beta[i], 1e-13 * std::abs(beta[i])) << "beta " << i + 1;
  }
  EXPECT_EQ(r.feedthrough, 0.0);
  const TransferFunction g2 = monic(r.reduced);
  expect_poly_near(g2.num(), {120.0 / 151.0, 120.0 / 151.0}, 1e-13);
  expect_poly_near(g2.den(), {1.0, 250.0 / 151.0, 120.0 / 151.0}, 1e-13);
  const auto c = power_series_at_zero(r.reduced, 2);
  EXPECT_NEAR(c[0], 1.0, 1e-14);
  EXPECT_NEAR(c[1], -13.0 / 12.0, 1e-13);
}

TEST(HuttonFriedlandTest, FirstOrderByHand) {
  // k = 1: Ĝ_1 = beta_1/(alpha_1 s + 1) with beta_1 = N(0)/D'(0), alpha_1 = D(0)/D'(0), so
  // G_1 = N(0)/(D'(0) s + D(0)); for fourth_order_example() 24/(50 s + 24) = 0.48/(s + 0.48).
  const TransferFunction g1 = monic(hutton_friedland_reduction(fourth_order_example(), 1).reduced);
  expect_poly_near(g1.num(), {0.48}, 1e-14);
  expect_poly_near(g1.den(), {1.0, 0.48}, 1e-14);
}

TEST(HuttonFriedlandTest, MatchesFirstKPowerSeriesCoefficientsOnRandomStableSystems) {
  // Hutton & Friedland (1975), Sec. III: the k-th Routh approximant matches the first k
  // coefficients of the power series about s = 0 (the first k time moments), and is stable
  // when G is (alpha_i > 0). Tolerance: these are rational identities evaluated in floating
  // point with coefficient spreads up to ~1e6, so 1e-7 relative to the largest |c_i|.
  std::mt19937 gen(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    const TransferFunction g = random_stable(gen, n, trial % 3 == 0);
    const auto c = power_series_at_zero(g, n);
    double scale = 0.0;
    for (double x : c) scale = std::max(scale, std::abs(x));
    for (int k = 1; k < n; ++k) {
      const HuttonFriedlandReduction r = hutton_friedland_reduction(g, k);
      for (double a : r.alpha) EXPECT_GT(a, 0.0) << g.to_string();
      EXPECT_EQ(r.reduced.den().degree(), k);
      EXPECT_TRUE(hurwitz_by_roots(r.reduced.den())) << g.to_string() << " k " << k;
      const auto cr = power_series_at_zero(r.reduced, k);
      for (int i = 0; i < k; ++i) {
        EXPECT_NEAR(cr[static_cast<std::size_t>(i)], c[static_cast<std::size_t>(i)], 1e-7 * scale)
            << g.to_string() << " k " << k << " coefficient " << i;
      }
      // Biproper G: the high-frequency gain is kept.
      if (g.num().degree() == n) {
        EXPECT_NEAR(r.reduced.num().leading() / r.reduced.den().leading(),
                    g.num().leading() / g.den().leading(), 1e-12);
      }
    }
    EXPECT_NEAR(hutton_friedland_reduction(g, 0).reduced.dcgain(), g.dcgain(),
                1e-14 * std::abs(g.dcgain()));
  }
}

TEST(HuttonFriedlandTest, RejectsPoleAtOriginAndBadOrders) {
  EXPECT_THROW(hutton_friedland_reduction(
                   TransferFunction(Polynomial{1.0}, Polynomial{1.0, 3.0, 2.0, 0.0}), 1),
               std::invalid_argument);
  EXPECT_THROW(hutton_friedland_reduction(fourth_order_example(), -1), std::invalid_argument);
  EXPECT_THROW(hutton_friedland_reduction(fourth_order_example(), 4), std::invalid_argument);
}

// --- balanced truncation ------------------------------------------------------------------

TEST(BalancedTruncationTest, HankelSingularValueOfFirstOrderLag) {
  // k/(s + a) with realization (-a, 1, k): P = 1/(2a), Q = k^2/(2a), sigma = |k|/(2a);
  // 1/(s+1) gives 0.5.
  for (const auto& [k, a] : std::vector<std::pair<double, double>>{{1, 1}, {3, 2}, {-2, 10}}) {
    const auto hsv = hankel_singular_values(ss(TransferFunction(Polynomial{k}, Polynomial{1, a})));
    ASSERT_EQ(hsv.size(), 1u);
    EXPECT_NEAR(hsv[0], std::abs(k) / (2.0 * a), 1e-14) << k << "/(s+" << a << ")";
  }
  EXPECT_THROW(hankel_singular_values(ss(TransferFunction(Polynomial{1}, Polynomial{1, -1}))),
               std::invalid_argument);
}

TEST(BalancedTruncationTest, HankelSingularValuesOfTwoStateSystem) {
  // G = 1/((s+1)(s+2)) as the cascade A = [-1 0; 1 -2], B = [1; 0], C = [0 1]. By hand,
  //   A P + P A' + B B' = 0:  P = [1/2 1/6; 1/6 1/12],
  //   A'Q + Q A + C'C = 0:    Q = [1/12 1/12; 1/12 1/4],
  //   P Q = [1/18 1/12; 1/48 5/144]: tr = 13/144, det = 1/5184, so
  //   sigma_(1,2)^2 = (13 +- sqrt(153))/288, sigma_1 = 0.2967960..., sigma_2 = 0.0467960...
  const Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << -1, 0, 1, -2).finished();
  const Eigen::MatrixXd b = (Eigen::MatrixXd(2, 1) << 1, 0).finished();
  const Eigen::MatrixXd c = (Eigen::MatrixXd(1, 2) << 0, 1).finished();
  const auto hsv = hankel_singular_values(StateSpace(a, b, c, Eigen::MatrixXd::Zero(1, 1)));
  ASSERT_EQ(hsv.size(), 2u);
  EXPECT_NEAR(hsv[0], std::sqrt((13.0 + std::sqrt(153.0)) / 288.0), 1e-13);
  EXPECT_NEAR(hsv[1], std::sqrt((13.0 - std::sqrt(153.0)) / 288.0), 1e-13);
  // Realization-invariant: the same from ss() of the transfer function.
  const auto hsv_tf =
      hankel_singular_values(ss(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 3.0, 2.0})));
  ASSERT_EQ(hsv_tf.size(), 2u);
  EXPECT_NEAR(hsv_tf[0], hsv[0], 1e-12);
  EXPECT_NEAR(hsv_tf[1], hsv[1], 1e-12);
}

StateSpace difference(const StateSpace& g, const StateSpace& r) {
  const int n = g.nstates();
  const int nr = r.nstates();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + nr, n + nr);
  a.topLeftCorner(n, n) = g.a();
  a.bottomRightCorner(nr, nr) = r.a();
  Eigen::MatrixXd b(n + nr, g.ninputs());
  b << g.b(), r.b();
  Eigen::MatrixXd c(g.noutputs(), n + nr);
  c << g.c(), -r.c();
  return {a, b, c, g.d() - r.d()};
}

TEST(BalancedTruncationTest, ErrorBoundOnRandomStableSystems) {
  // Glover (1984) / Enns (1984): sigma_(r+1) <= ||G - G_r||∞ <= 2 sum_(i>r) sigma_i. The
  // H∞ norm is computed to 1e-10 relative, hence the 1e-8 slack.
  std::mt19937 gen(42);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 5;
    const TransferFunction g = random_stable(gen, n, trial % 2 == 0);
    const StateSpace sys = ss(g);
    for (int k = 0; k < n; ++k) {
      const BalancedTruncation r = balanced_truncation(sys, k);
      ASSERT_EQ(static_cast<int>(r.hankel_singular_values.size()), n);
      EXPECT_EQ(r.unstable_states, 0);
      EXPECT_LE(r.reduced.nstates(), k);
      const HinfNorm e = hinf_norm(difference(sys, r.reduced));
      ASSERT_TRUE(e.ok) << e.message;
      EXPECT_LE(e.value, r.error_bound * (1.0 + 1e-8) + 1e-12) << g.to_string() << " k " << k;
      if (r.stable_order == k) {
        EXPECT_GE(e.value * (1.0 + 1e-8), r.hankel_singular_values[static_cast<std::size_t>(k)])
            << g.to_string() << " k " << k;
      }
    }
  }
}

TEST(BalancedTruncationTest, KeepsTheUnstablePart) {
  // G = 1/(s - 1) + 10/((s+1)(s+10)(s+100)): the pole at +1 survives reduction unchanged and
  // only the stable part's Hankel singular values are reported (3 of them).
  const TransferFunction gu(Polynomial{1.0}, Polynomial{1.0, -1.0});
  const TransferFunction gs(Polynomial{1000.0},
                            Polynomial::from_roots({Complex(-1), Complex(-10), Complex(-100)}));
  const TransferFunction g = gu + gs;
  const BalancedTruncation r = balanced_truncation(g, 2);
  EXPECT_EQ(r.unstable_states, 1);
  EXPECT_EQ(r.stable_order, 1);
  ASSERT_EQ(r.hankel_singular_values.size(), 3u);
  const auto hsv_s = hankel_singular_values(ss(gs));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.hankel_singular_values[i], hsv_s[i], 1e-8 * hsv_s[0]);
  }
  const auto poles = r.reduced.poles();
  ASSERT_EQ(poles.size(), 2u);
  const double unstable = std::max(poles[0].real(), poles[1].real());
  EXPECT_NEAR(unstable, 1.0, 1e-9);
  EXPECT_THROW(balanced_truncation(g, 0), std::invalid_argument);  // below the unstable states
  EXPECT_THROW(balanced_truncation(g, 4), std::invalid_argument);
  EXPECT_THROW(balanced_truncation(g, -1), std::invalid_argument);
}

TEST(BalancedTruncationTest, IntegratorGoesToTheKeptPart) {
  // 1e-4 (s+1)/(s (s+10)) = 1e-5/s + 0.9e-4/(s+10) (partial fractions). The pole at 0 is not
  // in the open left half-plane, so it is kept; the stable part 0.9e-4/(s+10) has the single
  // Hankel singular value 0.9e-4/(2*10) = 4.5e-6 (first-order formula above), and order 1
  // leaves the integrator 1e-5/s.
  const TransferFunction g(Polynomial{1e-4, 1e-4}, Polynomial{1.0, 10.0, 0.0});
  const BalancedTruncation r = balanced_truncation(g, 1);
  EXPECT_EQ(r.unstable_states, 1);
  EXPECT_EQ(r.stable_order, 0);
  ASSERT_EQ(r.hankel_singular_values.size(), 1u);
  EXPECT_NEAR(r.hankel_singular_values[0], 4.5e-6, 1e-12 * 4.5e-6 + 1e-18);
  EXPECT_NEAR(r.error_bound, 9e-6, 1e-12);
  const TransferFunction m = monic(r.reduced_tf);
  expect_poly_near(m.den(), {1.0, 0.0}, 1e-12);
  expect_poly_near(m.num(), {1e-5}, 1e-12);
}

TEST(PowerSeriesTest, FirstOrderLag) {
  // 1/(s + 2) = 1/2 - s/4 + s^2/8 - ...
  const auto c = power_series_at_zero(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 2.0}), 3);
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[1], -0.25);
  EXPECT_DOUBLE_EQ(c[2], 0.125);
  EXPECT_THROW(power_series_at_zero(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 0.0}), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::lti
