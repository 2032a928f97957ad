// SPDX-License-Identifier: GPL-3.0-or-later
// The C++ side of the Python module's cost (docs/python.md, "Cost"): the calls that
// tools/python_bench.py times from Python, here without the binding.
//   - stability_margins on the loop G_N * 1e-4 (eq 28 with K = 1e-4);
//   - simulate of the default scenario (the paper's 20 s PID cascade) as `hevctl simulate
//     --json` runs it in process: study::simulate, report::simulation_json.
// Run build*/bin/hevctl_python_bench, then tools/python_bench.py with the same build.
#include <benchmark/benchmark.h>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/report/simulation_output.h"
#include "hevctl/study/simulation.h"

namespace {

using hevctl::lti::TransferFunction;

void bm_stability_margins_gn(benchmark::State& state) {
  const TransferFunction loop =
      TransferFunction::parse("5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)") *
      TransferFunction(1e-4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(hevctl::lti::stability_margins(loop));
  }
}
BENCHMARK(bm_stability_margins_gn)->Unit(benchmark::kMicrosecond);

void bm_simulate_scenario_in_process(benchmark::State& state) {
  const hevctl::study::Scenario scenario;
  for (auto _ : state) {
    const hevctl::study::SimulationResult result = hevctl::study::simulate(scenario);
    benchmark::DoNotOptimize(hevctl::report::simulation_json(result));
  }
}
BENCHMARK(bm_simulate_scenario_in_process)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
