// SPDX-License-Identifier: GPL-3.0-or-later
// Interval plants: the closed-loop interval polynomial (eqs 62, 65, 67), the largest robust
// proportional gain, the segment lemma and the 16-plant / 32-segment generalized Kharitonov
// test. Reference values: the paper's printed eqs (65)/(67); analytic Routh–Hurwitz conditions
// of cubics (Ogata, Modern Control Engineering, §5-6); seeded property tests against sampling.
#include "hevctl/robust/interval_plant.h"

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/robust/lambda_margin.h"
#include "hevctl/test_support/random.h"

namespace hevctl::robust {
namespace {

using lti::Polynomial;

// Eq (61), read as [655, 764] and [5.5, 200].
IntervalPlant paper_plant() {
  return IntervalPlant(IntervalPolynomial({1.7e7}, {1.87e8}),
                       IntervalPolynomial({1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, 5.5},
                                          {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 200.0}));
}

using test_support::uniform;

TEST(ClosedLoopInterval, ReproducesEqs65And67) {
  // Eq (65): constant term [1705.5, 18900] for C = 1e-4; eq (67): [1164.9, 12953] for 6.82e-5
  // (printed to 5 digits: 12953.4 rounds to 12953).
  const IntervalPolynomial c2 = closed_loop_interval(paper_plant(), 1e-4);
  EXPECT_NEAR(c2.lower_coefficient(0), 1705.5, 1e-9);
  EXPECT_NEAR(c2.upper_coefficient(0), 18900.0, 1e-9);
  EXPECT_EQ(c2.lower_coefficient(4), 655.0);
  const IntervalPolynomial c3 = closed_loop_interval(paper_plant(), 6.82e-5);
  EXPECT_NEAR(c3.lower_coefficient(0), 1164.9, 0.05);
  EXPECT_NEAR(c3.upper_coefficient(0), 12953.0, 0.5);
  // A negative gain swaps the numerator bounds.
  const IntervalPolynomial neg = closed_loop_interval(paper_plant(), -1e-6);
  EXPECT_NEAR(neg.lower_coefficient(0), 5.5 - 187.0, 1e-9);
  EXPECT_NEAR(neg.upper_coefficient(0), 200.0 - 17.0, 1e-9);
  EXPECT_THROW(closed_loop_interval(paper_plant(), std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(
      IntervalPlant(IntervalPolynomial({1.0, 1.0}, {1.0, 1.0}), IntervalPolynomial({1.0}, {1.0})),
      std::invalid_argument);
}

TEST(MaxRobustGain, PaperPlantBracketAndCertificate) {
  const IntervalPlant g = paper_plant();
  const MaxRobustGain k = max_robust_gain(g);
  ASSERT_EQ(k.status, MaxRobustGain::Status::kOk);
  EXPECT_TRUE(k.methods_agree);
  EXPECT_LE(k.bracket_hi - k.bracket_lo, 1e-9 * k.bracket_hi);
  EXPECT_GE(k.gain, k.bracket_lo * (1 - 1e-9));
  EXPECT_LE(k.gain, k.bracket_hi * (1 + 1e-9));
  EXPECT_EQ(k.limiting_polynomial, 1);  // p2 = E_max + O_min
  // Certificate: just below, all four Kharitonov polynomials are Hurwitz; just above, one not.
  const KharitonovAnalysis below =
      kharitonov_analysis(closed_loop_interval(g, k.gain * (1 - 1e-9)));
  const KharitonovAnalysis above =
      kharitonov_analysis(closed_loop_interval(g, k.gain * (1 + 1e-9)));
  EXPECT_TRUE(below.robustly_stable);
  EXPECT_FALSE(above.robustly_stable);
  EXPECT_FALSE(above.hurwitz[1]);
  // At K*, p2 has a root pair on the imaginary axis at the reported frequency.
  const Polynomial p2 = kharitonov_polynomials(closed_loop_interval(g, k.gain))[1];
  const std::complex<double> v = p2(std::complex<double>(0.0, k.crossing_frequency));
  EXPECT_LT(std::abs(v), 1e-7 * std::abs(p2.coefficient(1) * k.crossing_frequency));
  // The paper's gains 1e-4 (case 2) and 6.82e-5 (case 3) are below K*; its root-locus 0.002
  // and the nominal limit 0.0031 are far above it.
  EXPECT_GT(k.gain, 1e-4);
  EXPECT_LT(k.gain, 0.002);
}

TEST(MaxRobustGain, ThirdOrderIsAnalytic) {
  // D = s³ + [2, 2.5] s² + [3, 4] s + [0.5, 1], N = [1, 2]: D + K N is robust iff
  // α2 α1 > β0 + K βN (p2 binding), so K* = (2 * 3 − 1) / 2 = 2.5.
  const IntervalPlant g(IntervalPolynomial({1.0}, {2.0}),
                        IntervalPolynomial({1.0, 2.0, 3.0, 0.5}, {1.0, 2.5, 4.0, 1.0}));
  const MaxRobustGain k = max_robust_gain(g);
  ASSERT_EQ(k.status, MaxRobustGain::Status::kOk);
  EXPECT_NEAR(k.gain, 2.5, 1e-12 * 2.5);
  EXPECT_NEAR(k.bracket_lo, 2.5, 1e-9 * 2.5);
  EXPECT_NEAR(k.crossing_frequency, std::sqrt(3.0), 1e-9);  // ω² = α1/β3
  EXPECT_TRUE(k.methods_agree);
}

TEST(MaxRobustGain, UnboundedAndUnstableAtZero) {
  // 1/(s + [1, 2]): every K > 0 keeps the root at −(d0 + K) < 0.
  const MaxRobustGain u = max_robust_gain(
      IntervalPlant(IntervalPolynomial({1.0}, {1.0}), IntervalPolynomial({1.0, 1.0}, {1.0, 2.0})));
  EXPECT_EQ(u.status, MaxRobustGain::Status::kUnbounded);
  EXPECT_TRUE(std::isinf(u.gain));
  EXPECT_TRUE(u.methods_agree);
  // 1/(s² − [1, 2] s + 1): unstable for every K ≥ 0.
  const MaxRobustGain z = max_robust_gain(IntervalPlant(
      IntervalPolynomial({1.0}, {1.0}), IntervalPolynomial({1.0, -2.0, 1.0}, {1.0, -1.0, 1.0})));
  EXPECT_EQ(z.status, MaxRobustGain::Status::kUnstableAtZero);
  EXPECT_TRUE(z.methods_agree);
  EXPECT_THROW(max_robust_gain(paper_plant(), 0.0), std::invalid_argument);
}

TEST(SegmentLemma, AgreesWithAFineSweepOnRandomPairs) {
  // Property: the segment lemma (Bhattacharyya, Chapellat & Keel 1995, Lemma 2.4) against a
  // 2001-point Routh sweep of λ on random Hurwitz pairs of degree 4-7. Seeded.
  std::mt19937_64 rng(1989);
  int unstable_segments = 0;
  int stable_segments = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int degree = 4 + trial % 4;
    auto random_hurwitz = [&] {
      std::vector<std::complex<double>> roots;
      while (static_cast<int>(roots.size()) < degree) {
        const double re = -0.05 - 0.5 * uniform(rng);
        if (static_cast<int>(roots.size()) + 2 <= degree) {
          const double im = 0.2 + 5.0 * uniform(rng);
          roots.emplace_back(re, im);
          roots.emplace_back(re, -im);
        } else {
          roots.emplace_back(re, 0.0);
        }
      }
      return Polynomial::from_roots(roots);
    };
    const Polynomial p0 = random_hurwitz();
    const Polynomial p1 = random_hurwitz();
    bool sweep = true;
    for (int k = 0; k <= 2000 && sweep; ++k) {
      const double l = k / 2000.0;
      sweep = lti::is_hurwitz((1.0 - l) * p0 + l * p1);
    }
    const bool lemma = segment_is_hurwitz(p0, p1);
    if (lemma) {
      ++stable_segments;
      EXPECT_TRUE(sweep) << "trial " << trial;
    } else {
      ++unstable_segments;
      EXPECT_FALSE(sweep) << "trial " << trial;
    }
  }
  EXPECT_GE(stable_segments, 20);
  EXPECT_GE(unstable_segments, 20);
  // Unequal degrees or a non-Hurwitz end point: false.
  EXPECT_FALSE(segment_is_hurwitz(Polynomial({1.0, 1.0}), Polynomial({1.0, 2.0, 1.0})));
  EXPECT_FALSE(segment_is_hurwitz(Polynomial({1.0, 1.0}), Polynomial({1.0, -1.0})));
  EXPECT_TRUE(segment_is_hurwitz(Polynomial({1.0, 1.0}), Polynomial({2.0, 2.0})));
}

// Plant [n0] / (s² + [1, 2] s + [1, 2]) with the lead-lag controller (s + 10)/(s + 1): the
// closed loop s³ + (1 + d1) s² + (d1 + d0 + n0) s + (d0 + 10 n0) is Hurwitz iff
// (1 + d1)(d1 + d0 + n0) > d0 + 10 n0, i.e. d1(1 + d1 + d0) + n0 (d1 − 9) > 0, whose minimum
// over the box is at d1 = 1, d0 = 1, n0 = β_n: 3 − 8 β_n > 0 (analytic, Routh on a cubic).
IntervalPlant lead_plant(double n_hi) {
  return IntervalPlant(IntervalPolynomial({0.1}, {n_hi}),
                       IntervalPolynomial({1.0, 1.0, 1.0}, {1.0, 2.0, 2.0}));
}

TEST(GeneralizedKharitonov, SixteenPlantsOnAnAnalyticExample) {
  const Polynomial nc({1.0, 10.0});
  const Polynomial dc({1.0, 1.0});
  const GeneralizedKharitonovAnalysis ok = generalized_kharitonov(lead_plant(0.3), nc, dc);
  EXPECT_TRUE(ok.vertices_stable);
  EXPECT_TRUE(ok.segments_stable);
  EXPECT_TRUE(ok.robustly_stable);
  EXPECT_TRUE(ok.sweep_agrees);
  EXPECT_EQ(ok.segments.size(), 32u);
  const GeneralizedKharitonovAnalysis bad = generalized_kharitonov(lead_plant(0.4), nc, dc);
  EXPECT_FALSE(bad.vertices_stable);
  EXPECT_FALSE(bad.robustly_stable);
  // The failing vertex: D with d1 = α1 and d0 = α0 (K1 = p1 of D) and N = β_n (p2/p4 of N).
  EXPECT_FALSE(bad.vertex_hurwitz[0][1]);
  EXPECT_TRUE(bad.vertex_hurwitz[0][0]);
  // Just either side of the analytic boundary β_n = 3/8.
  EXPECT_TRUE(generalized_kharitonov(lead_plant(0.375 * (1 - 1e-6)), nc, dc).robustly_stable);
  EXPECT_FALSE(generalized_kharitonov(lead_plant(0.375 * (1 + 1e-6)), nc, dc).robustly_stable);
}

TEST(GeneralizedKharitonov, ProportionalControllerMatchesKharitonov) {
  // For C = K the closed loop D + K N is itself an interval polynomial: the generalized test and
  // Kharitonov's theorem must agree, on both sides of K*.
  const IntervalPlant g = paper_plant();
  const double kstar = max_robust_gain(g).gain;
  for (double k : {0.5 * kstar, 0.99 * kstar, 1.01 * kstar, 3.0 * kstar}) {
    const GeneralizedKharitonovAnalysis a =
        generalized_kharitonov(g, Polynomial({k}), Polynomial({1.0}));
    EXPECT_EQ(a.robustly_stable, kharitonov_analysis(closed_loop_interval(g, k)).robustly_stable)
        << k;
    EXPECT_TRUE(a.sweep_agrees) << k;
  }
}

TEST(GeneralizedKharitonov, PaperHinfControllerAgainstSampling) {
  // Eq (56) on eq (61): the verdict, checked against 3000 seeded random members of the box
  // (all seven coefficients independent) — every sampled closed loop must be Hurwitz when the
  // segment test says robustly stable.
  const Polynomial nc({0.23, 183.7, 2.1e4, 5e5, 2.1e6, 3.1e6, 1.53e6, 770.2});
  const Polynomial dc({1.0, 824.4, 1.15e5, 5.16e6, 1.12e8, 1.23e9, 1.13e9, 1.13e7});
  const IntervalPlant g = paper_plant();
  const GeneralizedKharitonovAnalysis a = generalized_kharitonov(g, nc, dc);
  EXPECT_TRUE(a.sweep_agrees);
  EXPECT_EQ(a.vertices[0][0].degree(), 12);
  ASSERT_TRUE(a.robustly_stable);
  EXPECT_TRUE(a.vertices_stable);
  std::mt19937_64 rng(56);
  for (int s = 0; s < 3000; ++s) {
    std::vector<double> td(6);
    for (auto& x : td) x = uniform(rng);
    const Polynomial d = g.den.member(td);
    const Polynomial n = g.num.member({uniform(rng)});
    ASSERT_TRUE(lti::is_hurwitz(dc * d + nc * n)) << "sample " << s;
  }
}

TEST(GeneralizedKharitonov, RejectsBadInput) {
  EXPECT_THROW(generalized_kharitonov(paper_plant(), Polynomial({1.0}), Polynomial()),
               std::invalid_argument);
  EXPECT_THROW(generalized_kharitonov(paper_plant(), Polynomial({1.0}), Polynomial({1.0}), 1),
               std::invalid_argument);
  // Degree not invariant: N and D of equal degree with a controller that cancels the leading
  // coefficient at some vertex.
  const IntervalPlant g(IntervalPolynomial({-2.0, 1.0}, {-0.5, 1.0}),
                        IntervalPolynomial({1.0, 1.0}, {1.0, 2.0}));
  EXPECT_THROW(generalized_kharitonov(g, Polynomial({1.0}), Polynomial({1.0})),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::robust
