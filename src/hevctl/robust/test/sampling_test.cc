// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/sampling.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hevctl::robust {
namespace {

ParameterBox test_box() {
  return ParameterBox({"R_a", "L_a", "m"}, {1.5, 0.002, 750.0}, {2.5, 0.004, 1250.0});
}

// Random123's known-answer vectors for philox4x64 with 10 rounds (its examples/kat_vectors:
// counter, key -> output), reproduced by independent ports (numpy.random.Philox among them).
TEST(Philox, Random123KnownAnswers) {
  constexpr std::uint64_t kOnes = ~std::uint64_t{0};
  EXPECT_EQ(philox_block({0, 0, 0, 0}, {0, 0}),
            (std::array<std::uint64_t, 4>{0x16554d9eca36314cULL, 0xdb20fe9d672d0fdcULL,
                                          0xd7e772cee186176bULL, 0x7e68b68aec7ba23bULL}));
  EXPECT_EQ(philox_block({kOnes, kOnes, kOnes, kOnes}, {kOnes, kOnes}),
            (std::array<std::uint64_t, 4>{0x87b092c3013fe90bULL, 0x438c3c67be8d0224ULL,
                                          0x9cc7d7c69cd777b6ULL, 0xa09caebf594f0ba0ULL}));
}

TEST(Philox, SampleStreamWalksTheBlocksOfItsCounter) {
  // The words of sample 5 of seed 9 are those of blocks (5, 0), (5, 1), ... under key (9, 0),
  // four a block; another stream has another key.
  SampleStream g = sample_generator(9, 5);
  const auto b0 = philox_block({5, 0, 0, 0}, {9, 0});
  const auto b1 = philox_block({5, 1, 0, 0}, {9, 0});
  for (const std::uint64_t w : b0) EXPECT_EQ(g.next(), w);
  for (const std::uint64_t w : b1) EXPECT_EQ(g.next(), w);
  EXPECT_EQ(sample_generator(9, 5, kGradeStream).next(),
            philox_block({5, 0, 0, 0}, {9, kGradeStream})[0]);
  const double u = sample_generator(9, 5).uniform();
  EXPECT_EQ(u, (static_cast<double>(b0[0] >> 11) + 0.5) / 9007199254740992.0);
}

TEST(Philox, KeyedPermutationIsABijectionForAnySize) {
  for (const std::uint64_t n : {1ULL, 2ULL, 3ULL, 7ULL, 100ULL, 1000ULL, 4097ULL}) {
    std::set<std::uint64_t> image;
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t p = keyed_permutation(i, n, 42, kLatinHypercubeStream, 3);
      ASSERT_LT(p, n);
      image.insert(p);
    }
    EXPECT_EQ(image.size(), n) << n;
  }
  // Another key, another permutation (of 1000 points, the chance that two agree is nil).
  int same = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    same += keyed_permutation(i, 1000, 42, kLatinHypercubeStream, 3) ==
            keyed_permutation(i, 1000, 43, kLatinHypercubeStream, 3);
  }
  EXPECT_LT(same, 20);  // about 1 expected
  EXPECT_THROW(keyed_permutation(5, 5, 1, 0, 0), std::invalid_argument);
}

TEST(Sampling, EveryPointIsComputedAlone) {
  for (const SamplingScheme scheme :
       {SamplingScheme::kUniform, SamplingScheme::kLatinHypercube, SamplingScheme::kSobol}) {
    const auto all = sample_unit_cube(scheme, 5, 37, 11);
    for (std::uint64_t i = 0; i < 37; ++i) EXPECT_EQ(sample_point(scheme, 5, 37, 11, i), all[i]);
  }
  EXPECT_THROW(sample_point(SamplingScheme::kUniform, 5, 37, 11, 37), std::invalid_argument);
}

TEST(Sampling, UniformSamplesInsideTheBoxAndReproducible) {
  const ParameterBox box = test_box();
  const auto a = sample_box(box, SamplingScheme::kUniform, 2000, 42);
  const auto b = sample_box(box, SamplingScheme::kUniform, 2000, 42);
  const auto c = sample_box(box, SamplingScheme::kUniform, 2000, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (const auto& x : a) EXPECT_TRUE(box.contains(x));
  // Sample i depends only on (seed, i): a shorter run is a prefix of a longer one.
  const auto prefix = sample_box(box, SamplingScheme::kUniform, 10, 42);
  for (std::size_t i = 0; i < prefix.size(); ++i) EXPECT_EQ(prefix[i], a[i]);
  // Mean of U(lo, hi) is the midpoint; 2000 samples: standard error width/sqrt(12*2000) ≈ 0.0065
  // of the width, so 4 sigma = 0.026 of the width.
  for (std::size_t j = 0; j < box.dimension(); ++j) {
    double mean = 0.0;
    for (const auto& x : a) mean += x[j];
    mean /= static_cast<double>(a.size());
    const double width = box.upper()[j] - box.lower()[j];
    EXPECT_NEAR(mean, box.center()[j], 0.026 * width);
  }
}

TEST(Sampling, LatinHypercubeHasOneSamplePerStratum) {
  for (std::size_t n : {1U, 7U, 100U}) {
    const auto u = sample_unit_cube(SamplingScheme::kLatinHypercube, 4, n, 7);
    for (std::size_t j = 0; j < 4; ++j) {
      std::set<std::size_t> strata;
      for (const auto& x : u) {
        ASSERT_GE(x[j], 0.0);
        ASSERT_LT(x[j], 1.0);
        strata.insert(static_cast<std::size_t>(std::floor(x[j] * static_cast<double>(n))));
      }
      EXPECT_EQ(strata.size(), n) << "coordinate " << j;
    }
  }
  EXPECT_EQ(sample_unit_cube(SamplingScheme::kLatinHypercube, 3, 50, 9),
            sample_unit_cube(SamplingScheme::kLatinHypercube, 3, 50, 9));
}

// Reference: the unscrambled Sobol' points in Gray-code order of Joe & Kuo's sobol.cc with
// new-joe-kuo-6.21201 — scipy.stats.qmc.Sobol(d=3, scramble=False).random_base2(3) prints
// [[0,0,0],[.5,.5,.5],[.75,.25,.25],[.25,.75,.75],[.375,.375,.625],[.875,.875,.125],
//  [.625,.125,.875],[.125,.625,.375]] (exact dyadic rationals).
TEST(Sobol, FirstPointsMatchPublishedValues) {
  const double expected[8][3] = {{0, 0, 0},
                                 {0.5, 0.5, 0.5},
                                 {0.75, 0.25, 0.25},
                                 {0.25, 0.75, 0.75},
                                 {0.375, 0.375, 0.625},
                                 {0.875, 0.875, 0.125},
                                 {0.625, 0.125, 0.875},
                                 {0.125, 0.625, 0.375}};
  for (std::uint64_t i = 0; i < 8; ++i) {
    const auto x = sobol_point(3, i);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(x[j], expected[i][j]) << i << "," << j;
  }
  // Dimension 1 is van der Corput in Gray-code order: index 8 -> gray 12 -> 0.5^... = 0.1875.
  EXPECT_EQ(sobol_point(1, 8)[0], 0.1875);
  EXPECT_THROW((void)sobol_point(0, 0), std::invalid_argument);
  EXPECT_THROW((void)sobol_point(kSobolMaxDimension + 1, 0), std::invalid_argument);
}

// The defining (t, m, s)-net property: the first 2^m points of every one-dimensional projection
// hit each of the 2^m dyadic intervals exactly once (Sobol' 1967), for all 32 dimensions.
TEST(Sobol, EveryCoordinateIsStratifiedOnDyadicIntervals) {
  const std::size_t n = 256;
  const auto u = sample_unit_cube(SamplingScheme::kSobol, kSobolMaxDimension, n, 0);
  for (std::size_t j = 0; j < kSobolMaxDimension; ++j) {
    std::set<std::size_t> cells;
    for (const auto& x : u) cells.insert(static_cast<std::size_t>(x[j] * static_cast<double>(n)));
    EXPECT_EQ(cells.size(), n) << "dimension " << j + 1;
  }
}

// numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = [1.15, 2.5, 3.85] (linear, the default).
TEST(Statistics, PercentilesAreNumpyLinear) {
  const Statistics s = summarize({4.0, 1.0, 3.0, 2.0, NAN, INFINITY});
  EXPECT_EQ(s.count, 4U);
  EXPECT_EQ(s.non_finite, 2U);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.p05, 1.15, 1e-12);
  EXPECT_NEAR(s.median, 2.5, 1e-12);
  EXPECT_NEAR(s.p95, 3.85, 1e-12);
  EXPECT_TRUE(std::isnan(summarize({}).median));
  EXPECT_THROW((void)quantile_sorted({1.0}, 1.5), std::invalid_argument);
}

// A callable with a known distribution: f(x) = x on the box [0, 10] sampled at the Sobol'
// points 0..1023 (a permutation of k/1024): the sorted values are exactly 10 k/1024, so the
// quantiles are 10 q (1023/1024) by the linear rule.
TEST(Statistics, KnownAnswerOverABox) {
  const ParameterBox box({"x"}, {0.0}, {10.0});
  const auto points = sample_box(box, SamplingScheme::kSobol, 1024, 0);
  const std::function<double(const ParameterVector&)> f = [](const ParameterVector& x) {
    return x[0];
  };
  for (unsigned threads : {1U, 2U, 3U}) {
    const Statistics s = summarize(evaluate_points<double>(points, threads, f));
    const double scale = 10.0 * 1023.0 / 1024.0;
    EXPECT_DOUBLE_EQ(s.min, 0.0);
    EXPECT_DOUBLE_EQ(s.max, scale);
    EXPECT_NEAR(s.median, 0.5 * scale, 1e-12);
    EXPECT_NEAR(s.p05, 0.05 * scale, 1e-12);
    EXPECT_NEAR(s.p95, 0.95 * scale, 1e-12);
  }
}

TEST(Sampling, EvaluationIsIdenticalForAnyThreadCount) {
  const ParameterBox box = test_box();
  const auto points = sample_box(box, SamplingScheme::kUniform, 5000, 3);
  const std::function<double(const ParameterVector&)> f = [](const ParameterVector& x) {
    return std::sin(x[0]) * x[1] + std::log(x[2]);
  };
  const auto one = evaluate_points<double>(points, 1, f);
  EXPECT_EQ(one, evaluate_points<double>(points, 2, f));
  EXPECT_EQ(one, evaluate_points<double>(points, 5, f));
}

TEST(Sampling, BadInputThrows) {
  EXPECT_THROW((void)sample_unit_cube(SamplingScheme::kUniform, 2, 0, 1), std::invalid_argument);
  EXPECT_THROW((void)sample_unit_cube(SamplingScheme::kUniform, 0, 2, 1), std::invalid_argument);
  EXPECT_THROW((void)sampling_scheme_from_string("halton"), std::invalid_argument);
  EXPECT_EQ(sampling_scheme_from_string("lhs"), SamplingScheme::kLatinHypercube);
}

}  // namespace
}  // namespace hevctl::robust
