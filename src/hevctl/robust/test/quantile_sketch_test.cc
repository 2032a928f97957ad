// SPDX-License-Identifier: GPL-3.0-or-later
// robust::QuantileSketch against the exact order statistics: the relative-error guarantee of
// DDSketch (Masson, Rim & Lee 2019) on values of both signs spanning decades, exact merges,
// exact extremes, counts and means.
#include "hevctl/robust/quantile_sketch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/robust/sampling.h"

namespace hevctl::robust {
namespace {

// 20,000 values: log-uniform magnitudes over 10^-3..10^3, a quarter negative, some zeros.
std::vector<double> values(std::uint64_t seed) {
  std::vector<double> x;
  for (std::uint64_t i = 0; i < 20000; ++i) {
    SampleStream g = sample_generator(seed, i);
    const double magnitude = std::pow(10.0, -3.0 + 6.0 * g.uniform());
    const double u = g.uniform();
    x.push_back(u < 0.02 ? 0.0 : (u < 0.27 ? -magnitude : magnitude));
  }
  return x;
}

TEST(QuantileSketch, EveryQuantileIsWithinItsRelativeAccuracyOfTheOrderStatistic) {
  for (const double alpha : {1e-2, 1e-3}) {
    std::vector<double> x = values(3);
    QuantileSketch sketch(alpha);
    for (const double v : x) sketch.add(v);
    std::sort(x.begin(), x.end());
    for (int k = 0; k <= 1000; ++k) {
      const double q = k / 1000.0;
      const double exact = x[static_cast<std::size_t>(std::floor(q * (x.size() - 1)))];
      EXPECT_LE(std::abs(sketch.quantile(q) - exact), alpha * std::abs(exact) * (1 + 1e-12))
          << "alpha " << alpha << ", q " << q;
    }
    EXPECT_EQ(sketch.quantile(0.0), x.front());
    EXPECT_EQ(sketch.quantile(1.0), x.back());
    EXPECT_EQ(sketch.min(), x.front());
    EXPECT_EQ(sketch.max(), x.back());
    EXPECT_EQ(sketch.count(), x.size());
    // Memory: the occupied buckets, not the values (6 decades, two signs).
    EXPECT_LE(sketch.buckets(), static_cast<std::size_t>(2 * 6 * std::log(10.0) / (2 * alpha)) + 5);
  }
}

TEST(QuantileSketch, MergingSketchesIsTheSketchOfTheUnion) {
  const std::vector<double> a = values(1);
  const std::vector<double> b = values(2);
  QuantileSketch sa, sb, all;
  for (const double v : a) {
    sa.add(v);
    all.add(v);
  }
  for (const double v : b) {
    sb.add(v);
    all.add(v);
  }
  sb.add(INFINITY);
  all.add(INFINITY);
  sa.merge(sb);
  EXPECT_EQ(sa.count(), all.count());
  EXPECT_EQ(sa.non_finite(), 1U);
  EXPECT_EQ(sa.buckets(), all.buckets());
  for (int k = 0; k <= 100; ++k) EXPECT_EQ(sa.quantile(k / 100.0), all.quantile(k / 100.0));
  EXPECT_EQ(sa.min(), all.min());
  EXPECT_EQ(sa.max(), all.max());
  EXPECT_NEAR(sa.mean(), all.mean(), 1e-12 * std::abs(all.mean()) + 1e-15);
  QuantileSketch other(1e-2);
  EXPECT_THROW(sa.merge(other), std::invalid_argument);
  EXPECT_THROW(QuantileSketch(0.0), std::invalid_argument);
  EXPECT_THROW((void)sa.quantile(1.5), std::invalid_argument);
  EXPECT_TRUE(std::isnan(QuantileSketch().quantile(0.5)));
}

}  // namespace
}  // namespace hevctl::robust
