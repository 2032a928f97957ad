// SPDX-License-Identifier: GPL-3.0-or-later
// Kharitonov analysis of the paper's case 2 (eq 65), the λ-margin (eqs 59-60), the largest robust
// gain on eq (61) and the 16-plant/32-segment test of eq (56) on eq (61). The first two must take
// microseconds.
#include <benchmark/benchmark.h>

#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/interval_polynomial.h"
#include "hevctl/robust/lambda_margin.h"

namespace {

using hevctl::robust::IntervalPlant;
using hevctl::robust::IntervalPolynomial;

// The paper's numbers below repeat data/paper.toml ([kharitonov.case2], [interval_plant],
// [tf.C_hinf]): this bench links only hevctl::robust, not the plant library that embeds it.
IntervalPolynomial case2() {
  return IntervalPolynomial({1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, 1705.5},
                            {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 18900.0});
}

IntervalPlant plant61() {
  return IntervalPlant(IntervalPolynomial({1.7e7}, {1.87e8}),
                       IntervalPolynomial({1.0, 655.0, 1.19e4, 3.9e4, 1.56e4, 5.5},
                                          {1.0, 764.0, 2.2e4, 9.1e4, 2.5e5, 200.0}));
}

void BM_KharitonovCase2(benchmark::State& state) {
  const IntervalPolynomial p = case2();
  for (auto _ : state) benchmark::DoNotOptimize(hevctl::robust::kharitonov_analysis(p));
}
BENCHMARK(BM_KharitonovCase2)->Unit(benchmark::kMicrosecond);

void BM_KharitonovCase2WithLambda(benchmark::State& state) {
  const IntervalPolynomial p = case2();
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::robust::kharitonov_analysis(p));
    benchmark::DoNotOptimize(
        hevctl::robust::fifth_order_lambda_margin(p, hevctl::robust::LambdaFormula::kPrinted));
    benchmark::DoNotOptimize(
        hevctl::robust::fifth_order_lambda_margin(p, hevctl::robust::LambdaFormula::kCorrected));
  }
}
BENCHMARK(BM_KharitonovCase2WithLambda)->Unit(benchmark::kMicrosecond);

void BM_MaxRobustGain(benchmark::State& state) {
  const IntervalPlant g = plant61();
  for (auto _ : state) benchmark::DoNotOptimize(hevctl::robust::max_robust_gain(g));
}
BENCHMARK(BM_MaxRobustGain)->Unit(benchmark::kMicrosecond);

void BM_GeneralizedKharitonovHinf(benchmark::State& state) {
  const IntervalPlant g = plant61();
  const hevctl::lti::Polynomial nc({0.23, 183.7, 2.1e4, 5e5, 2.1e6, 3.1e6, 1.53e6, 770.2});
  const hevctl::lti::Polynomial dc({1.0, 824.4, 1.15e5, 5.16e6, 1.12e8, 1.23e9, 1.13e9, 1.13e7});
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::robust::generalized_kharitonov(g, nc, dc));
  }
}
BENCHMARK(BM_GeneralizedKharitonovHinf)->Unit(benchmark::kMillisecond);

}  // namespace
