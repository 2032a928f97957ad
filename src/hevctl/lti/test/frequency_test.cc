// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/frequency.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/test_support/bisect.h"

namespace hevctl::lti {
namespace {

using test_support::bisect;

TEST(Margins, ThirdOrderTypeOneTextbookLoop) {
  // L = 1/(s(s+1)(s+2)): phase crossover where w^2 = 2 (Im of the denominator s^3+3s^2+2s
  // vanishes), |L| = 1/6 there -> GM = 6 = 15.563 dB (Ogata, Modern Control Engineering, §7).
  const TransferFunction l(Polynomial{1.0}, Polynomial{1.0, 3.0, 2.0, 0.0});
  const StabilityMargins m = stability_margins(l);
  EXPECT_NEAR(m.phase_crossover, std::sqrt(2.0), 1e-10);
  EXPECT_NEAR(m.gain_margin, 6.0, 1e-10);
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(6.0), 1e-9);
  // Gain crossover: w^2 (w^2 + 1)(w^2 + 4) = 1; PM = 90 - atan(w) - atan(w/2) in degrees.
  const double wgc =
      bisect([](double w) { return w * w * (w * w + 1) * (w * w + 4) - 1; }, 0.1, 1.0);
  EXPECT_NEAR(m.gain_crossover, wgc, 1e-10);
  EXPECT_NEAR(m.phase_margin_deg, 90 - (std::atan(wgc) + std::atan(wgc / 2)) * 180 / M_PI, 1e-8);
  EXPECT_TRUE(m.closed_loop_stable);
}

TEST(Margins, NoCrossingsGiveInfinityAndNaN) {
  // 0.5/(s+1): |L| < 1 and phase > -90 deg everywhere (MATLAB: Gm = Inf, Pm = Inf, Wcg = Wcp =
  // NaN).
  const StabilityMargins m =
      stability_margins(TransferFunction(Polynomial{0.5}, Polynomial{1.0, 1.0}));
  EXPECT_TRUE(std::isinf(m.gain_margin));
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  EXPECT_TRUE(std::isnan(m.phase_crossover));
  EXPECT_TRUE(std::isinf(m.phase_margin_deg));
  EXPECT_TRUE(std::isnan(m.gain_crossover));
  EXPECT_TRUE(m.all_gain_crossovers.empty());
}

TEST(Margins, TwoGainCrossoversOfAResonantLoop) {
  // L = 0.5/(s^2 + 0.1 s + 1): |L| = 1 where x = w^2 solves x^2 - 1.99 x + 0.75 = 0 (analytic).
  const StabilityMargins m =
      stability_margins(TransferFunction(Polynomial{0.5}, Polynomial{1.0, 0.1, 1.0}));
  ASSERT_EQ(m.all_gain_crossovers.size(), 2u);
  const double disc = std::sqrt(1.99 * 1.99 - 3.0);
  EXPECT_NEAR(m.all_gain_crossovers[0], std::sqrt((1.99 - disc) / 2), 1e-10);
  EXPECT_NEAR(m.all_gain_crossovers[1], std::sqrt((1.99 + disc) / 2), 1e-10);
  // The phase never reaches -180 deg at finite frequency: no gain margin.
  EXPECT_TRUE(std::isinf(m.gain_margin));
  // MATLAB reports the smaller phase margin (at the upper crossing).
  EXPECT_DOUBLE_EQ(m.gain_crossover, m.all_gain_crossovers[1]);
}

TEST(Margins, PhaseCrossoverAtZeroFrequency) {
  // L = -0.5/(s + 1): L(0) = -0.5 on the negative real axis -> GM = 2 at w = 0.
  const StabilityMargins m =
      stability_margins(TransferFunction(Polynomial{-0.5}, Polynomial{1.0, 1.0}));
  EXPECT_NEAR(m.gain_margin, 2.0, 1e-12);
  EXPECT_EQ(m.phase_crossover, 0.0);
  EXPECT_TRUE(m.closed_loop_stable);
}

// Margins of a loop with poles at the origin, given as a transfer function and as a state
// space that is not in companion form (issue 28: the ss -> tf conversion left 1e-16
// coefficients where the exact ones are 0, and their sign invented a phase crossover at
// w = 0 with GM 2.9e-15). The state-space margins must equal the transfer function's, to
// the digits the refinements determine.
void expect_same_margins(const StabilityMargins& a, const StabilityMargins& b) {
  auto same = [](double x, double y) {
    if (std::isinf(x) || std::isinf(y) || std::isnan(x) || std::isnan(y)) {
      EXPECT_EQ(std::isinf(x), std::isinf(y)) << x << " vs " << y;
      EXPECT_EQ(std::isnan(x), std::isnan(y)) << x << " vs " << y;
      return;
    }
    EXPECT_NEAR(x, y, 1e-8 * std::max(1.0, std::abs(y)));
  };
  same(a.gain_margin, b.gain_margin);
  same(a.phase_crossover, b.phase_crossover);
  same(a.phase_margin_deg, b.phase_margin_deg);
  same(a.gain_crossover, b.gain_crossover);
  same(a.stability_margin, b.stability_margin);
  EXPECT_EQ(a.all_phase_crossovers.size(), b.all_phase_crossovers.size());
  EXPECT_EQ(a.closed_loop_stable, b.closed_loop_stable);
}

// A fixed, well-conditioned similarity transform: T = I + 0.3 N with N a fixed full matrix.
StateSpace transformed(const StateSpace& sys) {
  const Eigen::Index n = sys.nstates();
  Eigen::MatrixXd t = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      t(i, j) += 0.3 * std::sin(1.0 + 3.0 * static_cast<double>(i) + 7.0 * static_cast<double>(j));
  const Eigen::MatrixXd ti = t.inverse();
  return StateSpace(ti * sys.a() * t, ti * sys.b(), sys.c() * t, sys.d());
}

TEST(Margins, StateSpaceWithDoubleIntegratorHasNoPhaseCrossoverAtZero) {
  // The system: exactly (s + 0.1)/(s^2 (s + 1)) (by hand: det(sI - A) = s^3 + s^2,
  // C adj(sI - A) B = s + 0.1). Its phase tends to -180 deg from above as w -> 0 and |L| to
  // infinity: no finite phase crossover, GM = inf (as the transfer function gives).
  const Eigen::MatrixXd a{{0, 1, -1}, {1, 0, -1}, {0, 1, -1}};
  const Eigen::MatrixXd b{{-1}, {0}, {0}};
  const Eigen::MatrixXd c{{0, -1, 0.9}};
  const StateSpace sys(a, b, c, Eigen::MatrixXd::Zero(1, 1));
  const TransferFunction g = tf(sys);
  // The two lowest denominator coefficients are exactly 0, not 1e-16.
  ASSERT_EQ(g.den().degree(), 3);
  EXPECT_EQ(g.den().coefficient(0), 0.0);
  EXPECT_EQ(g.den().coefficient(1), 0.0);
  const TransferFunction exact(Polynomial{1.0, 0.1}, Polynomial{1.0, 1.0, 0.0, 0.0});
  const StabilityMargins m = stability_margins(g);
  EXPECT_TRUE(std::isinf(m.gain_margin)) << m.gain_margin << " at " << m.phase_crossover;
  expect_same_margins(m, stability_margins(exact));
}

TEST(Margins, PolesAtTheOriginOfMultiplicityOneToThreeAsStateSpace) {
  // Type-1, -2 and -3 loops (the type-3 loop is conditionally stable: two zeros bring the
  // phase back above -180 deg). Each as the transfer function, as hevctl's companion
  // realization and as a similarity transform of it: the same margins, and the denominator's
  // m lowest coefficients exactly 0. Type 1: 2/(s (s+1)(s+2)), GM = 3 at sqrt(2) rad/s
  // (Routh: K = 6 is marginal; analytic).
  const std::vector<TransferFunction> loops = {
      TransferFunction(Polynomial{2.0}, Polynomial{1.0, 3.0, 2.0, 0.0}),
      TransferFunction(Polynomial{1.0, 0.1}, Polynomial{1.0, 1.0, 0.0, 0.0}),
      TransferFunction(Polynomial{4.0, 4.0, 1.0}, Polynomial{1.0, 5.0, 0.0, 0.0, 0.0}),
  };
  for (std::size_t k = 0; k < loops.size(); ++k) {
    SCOPED_TRACE("type " + std::to_string(k + 1));
    const StabilityMargins reference = stability_margins(loops[k]);
    for (const StateSpace& sys : {ss(loops[k]), transformed(ss(loops[k]))}) {
      const TransferFunction g = tf(sys);
      for (std::size_t j = 0; j <= k; ++j) EXPECT_EQ(g.den().coefficient(static_cast<int>(j)), 0.0);
      EXPECT_NE(g.den().coefficient(static_cast<int>(k + 1)), 0.0);
      expect_same_margins(stability_margins(g), reference);
    }
  }
  const StabilityMargins type1 = stability_margins(loops[0]);
  EXPECT_NEAR(type1.gain_margin, 3.0, 1e-9);
  EXPECT_NEAR(type1.phase_crossover, std::sqrt(2.0), 1e-9);
}

TEST(Margins, SlowPoleNearTheOriginIsNotDeflated) {
  // A pole at -1e-6 is small but not at the origin: the state-space conversion keeps it
  // (rank test of eigenvalues_with_exact_origin), so dcgain stays finite: 1/(1e-6 * 1).
  const TransferFunction g(Polynomial{1.0}, Polynomial{1.0, 1.0 + 1e-6, 1e-6});
  const TransferFunction back = tf(transformed(ss(g)));
  EXPECT_NEAR(back.den().coefficient(0) / back.den().leading(), 1e-6, 1e-14);
}

TEST(Margins, DifferentiatorZeroAtTheOriginIsExactFromStateSpace) {
  // 10 s/((s+1)(s+2)): the numerator's constant term is the difference of two equal
  // characteristic-polynomial coefficients (2 - 2), exactly 0 after the conversion.
  const TransferFunction g(Polynomial{10.0, 0.0}, Polynomial{1.0, 3.0, 2.0});
  const TransferFunction back = tf(transformed(ss(g)));
  EXPECT_EQ(back.num().coefficient(0), 0.0);
  EXPECT_NEAR(back.num().coefficient(1) / back.den().leading(), 10.0, 1e-9);
}

TEST(Margins, VectorMarginOfFirstOrderLoop) {
  // L = 1/(s+1): |1 + L| = |jw + 2|/|jw + 1| decreases to its infimum 1 as w -> inf.
  const StabilityMargins m =
      stability_margins(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(m.stability_margin, 1.0);
  EXPECT_TRUE(std::isinf(m.sm_frequency));
  // L = 2/(s^2 + 0.2 s + 1) has an interior minimum of |1 + L| near the resonance: compare
  // with a dense scan of the analytic expression.
  const TransferFunction r(Polynomial{2.0}, Polynomial{1.0, 0.2, 1.0});
  double best = 1e300;
  for (double w = 0.5; w < 3.0; w += 1e-6) best = std::min(best, std::abs(1.0 + r.freqresp(w)));
  EXPECT_NEAR(stability_margins(r).stability_margin, best, 1e-9);
}

TEST(Bode, PhaseIsUnwrapped) {
  // 1/(s+1)^3: phase goes continuously from 0 to -270 deg (not +90).
  const TransferFunction g(Polynomial{1.0}, Polynomial{1.0, 3.0, 3.0, 1.0});
  const Bode b = bode(g, logspace(-2, 3, 200));
  // Analytic: phase -3 atan(w), magnitude 20 log10((1 + w^2)^(-3/2)) = -30 log10(1 + w^2).
  EXPECT_NEAR(b.phase_deg(199), -3.0 * std::atan(1e3) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(b.magnitude_db(0), -30.0 * std::log10(1.0 + 1e-4), 1e-12);
  for (int k = 1; k < 200; ++k) EXPECT_LT(b.phase_deg(k), b.phase_deg(k - 1));
  // At w = 1: |G| = 2^{-3/2}, phase -135 deg.
  const Bode one = bode(g, Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_NEAR(one.magnitude(0), std::pow(2.0, -1.5), 1e-14);
  EXPECT_NEAR(one.phase_deg(0), -135.0, 1e-12);
}

TEST(StableGains, RouthBoundOfTextbookLoop) {
  // s^3 + 3 s^2 + 2 s + K is Hurwitz iff 0 < K < 6 (Routh: 3*2 > K).
  const StableGainRanges r =
      stable_gain_ranges(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 3.0, 2.0, 0.0}));
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_NEAR(r.max_stable_gain, 6.0, 1e-9);
}

TEST(StableGains, UnstablePlantNeedsAMinimumGain) {
  // 1/((s - 1)(s + 2)): s^2 + s - 2 + K is Hurwitz iff K > 2.
  const StableGainRanges r =
      stable_gain_ranges(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0, -2.0}));
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_NEAR(r.intervals[0].lo, 2.0, 1e-12);
  EXPECT_TRUE(std::isinf(r.intervals[0].hi));
  EXPECT_EQ(r.max_stable_gain, 0.0);
}

TEST(StableGains, PaperRootLocusGainOnEq28) {
  // Paper eq (28) with a proportional gain: Routh on den + K*5e7. The paper says "nearly
  // 0.002"; the exact boundary (also Table 7's 29.9 dB gain margin at K = 1e-4:
  // 1e-4 * 10^(29.9/20) = 3.1e-3) is about 0.0031. Cross-check: the loop at K is marginal,
  // so den + K num has a root on the imaginary axis.
  const TransferFunction g(Polynomial{5e7}, Polynomial{1, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4});
  const StableGainRanges r = stable_gain_ranges(g);
  EXPECT_NEAR(r.max_stable_gain, 1e-4 * std::pow(10.0, 29.9 / 20.0), 0.01e-3);
  EXPECT_TRUE(is_hurwitz(g.den() + 0.999 * r.max_stable_gain * g.num()));
  EXPECT_FALSE(is_hurwitz(g.den() + 1.001 * r.max_stable_gain * g.num()));
}

TEST(ResponseConditioning, BinomialDenominatorAtOneRadian) {
  // (s + 1)^n at w = 1: sum of |coefficients| = 2^n, |1 + j|^n = 2^(n/2), so
  // kappa = 2^(n/2) exactly (binomial theorem); the numerator 1 has kappa 1.
  for (const int n : {4, 10, 20}) {
    Polynomial den{1.0};
    for (int k = 0; k < n; ++k) den = den * Polynomial{1.0, 1.0};
    const ResponseConditioning c =
        response_conditioning(TransferFunction(Polynomial{1.0}, den), Eigen::VectorXd::Ones(1));
    EXPECT_NEAR(c.condition, std::pow(2.0, n / 2.0), 1e-9 * std::pow(2.0, n / 2.0)) << n;
    EXPECT_EQ(c.frequency, 1.0);
  }
  // A first-order lag is perfectly conditioned on its default grid: kappa = (1 + w)/|1 + jw|,
  // at most sqrt(2) (at w = 1).
  const ResponseConditioning lag =
      response_conditioning(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}));
  EXPECT_LE(lag.condition, std::sqrt(2.0) + 1e-12);
  EXPECT_GT(lag.condition, 1.4);
}

TEST(FrequencyResponse, TransferFunctionAndStateSpaceAgree) {
  // W3 of eq (55), (100 s + 1)/(s + 100): at w = 1, (1 + 100j)/(100 + j) (analytic).
  const TransferFunction w3(Polynomial{100.0, 1.0}, Polynomial{1.0, 100.0});
  const Eigen::VectorXd w = logspace(-2, 3, 11);
  const Eigen::VectorXcd h = frequency_response(w3, w);
  const std::vector<Eigen::MatrixXcd> hs = frequency_response(ss(w3), w);
  ASSERT_EQ(hs.size(), 11u);
  for (int k = 0; k < 11; ++k) {
    const std::complex<double> s(0.0, w(k));
    const std::complex<double> exact = (100.0 * s + 1.0) / (s + 100.0);
    EXPECT_LT(std::abs(h(k) - exact), 1e-12 * std::abs(exact));
    EXPECT_LT(std::abs(hs[static_cast<std::size_t>(k)](0, 0) - exact), 1e-10 * std::abs(exact));
  }
}

TEST(SingularValues, DiagonalSystem) {
  // diag(1/(s+1), 2/(s+2)): at w = 1 the singular values are |2/(j+2)| = 0.894, |1/(j+1)| = 0.707.
  Eigen::MatrixXd a(2, 2);
  a << -1, 0, 0, -2;
  Eigen::MatrixXd b = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd c(2, 2);
  c << 1, 0, 0, 2;
  const StateSpace g(a, b, c, Eigen::MatrixXd::Zero(2, 2));
  const Eigen::MatrixXd sv = singular_values(g, Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_NEAR(sv(0, 0), 2.0 / std::sqrt(5.0), 1e-14);
  EXPECT_NEAR(sv(1, 0), 1.0 / std::sqrt(2.0), 1e-14);
}

}  // namespace
}  // namespace hevctl::lti
