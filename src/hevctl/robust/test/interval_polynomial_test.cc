// SPDX-License-Identifier: GPL-3.0-or-later
// IntervalPolynomial and Kharitonov's theorem. Reference values: the paper's eqs (63)-(67) as
// printed; the third-order Routh-Hurwitz condition a2 a1 > a3 a0 (Ogata, Modern Control
// Engineering, §5-6); and a seeded property test against dense sampling of the family.
#include "hevctl/robust/interval_polynomial.h"

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/test_support/random.h"

namespace hevctl::robust {
namespace {

using lti::Polynomial;

// Eqs (63), (65), (67): the characteristic intervals as printed.
const std::vector<double> kCommonLo = {1.0, 655.0, 1.19e4, 3.9e4, 1.56e4};
const std::vector<double> kCommonHi = {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5};

IntervalPolynomial paper_case(double a0_lo, double a0_hi) {
  std::vector<double> lo = kCommonLo;
  std::vector<double> hi = kCommonHi;
  lo.push_back(a0_lo);
  hi.push_back(a0_hi);
  return IntervalPolynomial(lo, hi);
}

std::string message_of(const std::vector<double>& lo, const std::vector<double>& hi) {
  try {
    IntervalPolynomial p(lo, hi);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(IntervalPolynomial, RejectsBadBoundsNamingTheValues) {
  const std::string swapped = message_of({1.0, 3.0, 2.0}, {1.0, 2.5, 2.0});
  EXPECT_NE(swapped.find("s^1"), std::string::npos) << swapped;
  EXPECT_NE(swapped.find("3 > upper bound 2.5"), std::string::npos) << swapped;
  const std::string drop = message_of({-0.5, 1.0}, {2.0, 1.0});
  EXPECT_NE(drop.find("[-0.5, 2]"), std::string::npos) << drop;
  EXPECT_NE(drop.find("degree"), std::string::npos) << drop;
  EXPECT_NE(message_of({0.0, 1.0}, {1.0, 1.0}), "");  // [0, 1] contains 0 too
  EXPECT_NE(message_of({1.0, 1.0}, {1.0}).find("same degree"), std::string::npos);
  EXPECT_NE(message_of({}, {}), "");
  const std::string nan = message_of({1.0, std::numeric_limits<double>::quiet_NaN()}, {1.0, 1.0});
  EXPECT_NE(nan.find("s^0"), std::string::npos) << nan;
}

TEST(IntervalPolynomial, AccessorsMembersAndNegation) {
  const IntervalPolynomial p({1.0, 2.0, 3.0}, {1.0, 4.0, 5.0});
  EXPECT_EQ(p.degree(), 2);
  EXPECT_EQ(p.lower_coefficient(1), 2.0);
  EXPECT_EQ(p.upper_coefficient(0), 5.0);
  EXPECT_EQ(p.upper_coefficient(3), 0.0);
  EXPECT_EQ(p.member({0.0, 0.5, 1.0}), Polynomial({1.0, 3.0, 5.0}));
  EXPECT_THROW(p.member({0.0, 1.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(p.member({0.0}), std::invalid_argument);
  EXPECT_TRUE(p.contains(Polynomial({1.0, 3.0, 4.0})));
  EXPECT_FALSE(p.contains(Polynomial({1.0, 5.0, 4.0})));
  const IntervalPolynomial n = p.negated();
  EXPECT_EQ(n.lower(), (std::vector<double>{-1.0, -4.0, -5.0}));
  EXPECT_EQ(n.upper(), (std::vector<double>{-1.0, -2.0, -3.0}));
  EXPECT_FALSE(n.leading_positive());
}

TEST(Kharitonov, PaperCase2PolynomialsAreEq66) {
  // Eq (66), printed.
  const auto k = kharitonov_polynomials(paper_case(1705.5, 18900.0));
  EXPECT_EQ(k[0], Polynomial({1.0, 655.0, 2.2e4, 9.1e4, 1.56e4, 1705.5}));
  EXPECT_EQ(k[1], Polynomial({1.0, 764.0, 2.2e4, 3.9e4, 1.56e4, 18900.0}));
  EXPECT_EQ(k[2], Polynomial({1.0, 655.0, 1.19e4, 9.1e4, 2.5e5, 1705.5}));
  EXPECT_EQ(k[3], Polynomial({1.0, 764.0, 1.19e4, 3.9e4, 2.5e5, 18900.0}));
}

TEST(Kharitonov, PaperCase1IsNotRobustlyStable) {
  // Eqs (63)-(64): "the condition is not satisfied, hence the system is unstable".
  const IntervalPolynomial p = paper_case(1.7e7, 1.87e8);
  const KharitonovAnalysis a = kharitonov_analysis(p);
  EXPECT_EQ(a.polynomials[0], Polynomial({1.0, 655.0, 2.2e4, 9.1e4, 1.56e4, 1.7e7}));  // eq 64
  EXPECT_EQ(a.polynomials[3], Polynomial({1.0, 764.0, 1.19e4, 3.9e4, 2.5e5, 1.87e8}));
  EXPECT_FALSE(a.robustly_stable);
  for (bool h : a.hurwitz) EXPECT_FALSE(h);
}

TEST(Kharitonov, PaperCases2And3AreRobustlyStable) {
  // Sec. 5.3: cases 2 (eq 65) and 3 (eq 67) "are found to be satisfied, hence ... stable".
  for (const auto& p : {paper_case(1705.5, 18900.0), paper_case(1164.9, 12953.0)}) {
    const KharitonovAnalysis a = kharitonov_analysis(p);
    EXPECT_TRUE(a.robustly_stable);
    for (bool h : a.hurwitz) EXPECT_TRUE(h);
  }
}

TEST(Kharitonov, ThirdOrderBoundaryIsAnalytic) {
  // a3 s^3 + a2 s^2 + a1 s + a0 is Hurwitz iff all a_i > 0 and a2 a1 > a3 a0 (Routh). Over the
  // box the binding Kharitonov polynomial is p2 = β0 + α1 s + α2 s² + β3 s³: robust iff
  // α2 α1 > β3 β0. Here α2 α1 = 2 * 3 = 6 and β3 = 1.5: the boundary is β0 = 4.
  auto family = [](double b0) {
    return IntervalPolynomial({1.0, 2.0, 3.0, 0.5}, {1.5, 2.5, 4.0, b0});
  };
  EXPECT_TRUE(kharitonov_analysis(family(4.0 * (1.0 - 1e-12))).robustly_stable);
  const KharitonovAnalysis above = kharitonov_analysis(family(4.0 * (1.0 + 1e-12)));
  EXPECT_FALSE(above.robustly_stable);
  EXPECT_FALSE(above.hurwitz[1]);
  EXPECT_TRUE(above.hurwitz[0]);
  EXPECT_TRUE(above.hurwitz[2]);
  EXPECT_TRUE(above.hurwitz[3]);
}

TEST(Kharitonov, NegativeLeadingIntervalGivesTheSameVerdict) {
  const IntervalPolynomial p = paper_case(1705.5, 18900.0);
  const KharitonovAnalysis neg = kharitonov_analysis(p.negated());
  EXPECT_TRUE(neg.robustly_stable);
  for (const auto& q : neg.polynomials) {
    EXPECT_LT(q.leading(), 0.0);
    EXPECT_TRUE(p.negated().contains(q));
  }
  EXPECT_FALSE(kharitonov_analysis(paper_case(1.7e7, 1.87e8).negated()).robustly_stable);
}

TEST(Kharitonov, ConstantAndPointFamilies) {
  EXPECT_TRUE(kharitonov_analysis(IntervalPolynomial({2.0}, {3.0})).robustly_stable);
  EXPECT_TRUE(
      kharitonov_analysis(IntervalPolynomial::point(Polynomial({1.0, 3.0, 2.0}))).robustly_stable);
  EXPECT_FALSE(
      kharitonov_analysis(IntervalPolynomial::point(Polynomial({1.0, -3.0, 2.0}))).robustly_stable);
  EXPECT_THROW(IntervalPolynomial::point(Polynomial()), std::invalid_argument);
  EXPECT_EQ(kharitonov_name(2), "p3");
  EXPECT_THROW(kharitonov_name(4), std::invalid_argument);
}

// Deterministic uniform [0, 1) from the raw 64-bit engine (no library distribution, whose
// algorithm is implementation-defined).
using test_support::uniform;

// A Hurwitz nominal polynomial with random stable roots, spread into intervals of random width.
IntervalPolynomial random_family(std::mt19937_64& rng, int degree) {
  std::vector<std::complex<double>> roots;
  while (static_cast<int>(roots.size()) < degree) {
    const double re = -0.2 - 3.0 * uniform(rng);
    if (static_cast<int>(roots.size()) + 2 <= degree && uniform(rng) < 0.5) {
      const double im = 4.0 * uniform(rng);
      roots.emplace_back(re, im);
      roots.emplace_back(re, -im);
    } else {
      roots.emplace_back(re, 0.0);
    }
  }
  const Polynomial nominal = Polynomial::from_roots(roots);
  const double width = 0.6 * uniform(rng);
  std::vector<double> lo;
  std::vector<double> hi;
  for (double c : nominal.coefficients()) {
    const double w = width * uniform(rng) * std::abs(c);
    lo.push_back(c - w);
    hi.push_back(c + w);
  }
  lo.front() = hi.front() = 1.0;
  return IntervalPolynomial(lo, hi);
}

TEST(Kharitonov, AgreesWithDenseSamplingOfRandomFamilies) {
  // Property (Kharitonov 1978): robustly stable => every member is Hurwitz; not robustly
  // stable => some member is not, and one of the 2^(n+1) vertices is (the Kharitonov
  // polynomials are vertices). Seeded, so the same families every run.
  std::mt19937_64 rng(20240611);
  int robust = 0;
  int fragile = 0;
  int fragile_found_by_interior_samples = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int degree = 3 + trial % 6;
    const IntervalPolynomial p = random_family(rng, degree);
    const bool verdict = kharitonov_analysis(p).robustly_stable;
    const std::size_t m = p.lower().size();
    bool vertex_unstable = false;
    for (std::uint32_t mask = 0; mask < (1u << m); ++mask) {
      std::vector<double> t(m);
      for (std::size_t k = 0; k < m; ++k) t[k] = (mask >> k) & 1u ? 1.0 : 0.0;
      vertex_unstable = vertex_unstable || !lti::is_hurwitz(p.member(t));
    }
    bool sample_unstable = false;
    for (int s = 0; s < 300; ++s) {
      std::vector<double> t(m);
      for (auto& x : t) x = uniform(rng);
      sample_unstable = sample_unstable || !lti::is_hurwitz(p.member(t));
    }
    if (verdict) {
      ++robust;
      EXPECT_FALSE(vertex_unstable) << "trial " << trial;
      EXPECT_FALSE(sample_unstable) << "trial " << trial;
    } else {
      ++fragile;
      EXPECT_TRUE(vertex_unstable) << "trial " << trial;
      fragile_found_by_interior_samples += sample_unstable ? 1 : 0;
    }
  }
  // Both kinds of family occur, and interior sampling alone finds most of the fragile ones.
  EXPECT_GE(robust, 30);
  EXPECT_GE(fragile, 30);
  EXPECT_GE(fragile_found_by_interior_samples, fragile / 2);
}

}  // namespace
}  // namespace hevctl::robust
