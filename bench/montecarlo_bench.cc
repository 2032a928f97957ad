// SPDX-License-Identifier: GPL-3.0-or-later
// The LTI Monte Carlo of the P loop (gain 1e-4): 10,000 samples of Table 1's box through
// eq (16) x eq (27), margins + step info each, on all cores — the figure the Monte Carlo issue
// asks for (target < 2 s on 2 cores). Also one sample's pieces, to show where the time goes.
#include <benchmark/benchmark.h>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/study/monte_carlo.h"

namespace {

using namespace hevctl;

void BM_LtiMonteCarloPLoop(benchmark::State& state) {
  study::MonteCarloOptions o;
  o.samples = static_cast<std::size_t>(state.range(0));
  o.seed = 1;
  o.threads = 0;
  const lti::TransferFunction c(1e-4);
  for (auto _ : state) {
    const study::LtiMonteCarloResult r = study::lti_monte_carlo(c, o);
    benchmark::DoNotOptimize(r.stable_fraction);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

const lti::TransferFunction& nominal_loop() {
  static const lti::TransferFunction kLoop =
      lti::TransferFunction(1e-4) * study::sampled_plant(plant::nominal_parameters());
  return kLoop;
}

void BM_OneSampleMargins(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lti::stability_margins(nominal_loop()));
}

void BM_OneSampleStepInfo(benchmark::State& state) {
  const lti::TransferFunction& l = nominal_loop();
  const lti::TransferFunction t(l.num(), l.den() + l.num());
  for (auto _ : state) benchmark::DoNotOptimize(lti::step_info(t));
}

BENCHMARK(BM_LtiMonteCarloPLoop)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OneSampleMargins)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OneSampleStepInfo)->Unit(benchmark::kMicrosecond);

}  // namespace
