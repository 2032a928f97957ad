// SPDX-License-Identifier: GPL-3.0-or-later
// The sliding-mode MRAS: one 20-s paper run (drive profile, 10° grade, RM-1, nominal plant,
// tuned inner PI, 1-ms sampling) against the PID's, and the cost of one controller update
// (docs/sm_mras.md). The counters carry IAAE/ISAE so the bench doubles as a quick check.
#include <benchmark/benchmark.h>

#include "hevctl/control/sm_mras.h"
#include "hevctl/study/mras_tables.h"
#include "hevctl/study/scenario.h"

namespace {

using namespace hevctl;

void BM_SmMrasPaperRun(benchmark::State& state) {
  const control::SmMrasOptions o =
      control::paper_sm_mras_options(state.range(0) == 1 ? "rm1" : "rm2");
  const study::MrasScenario scenario;
  double iaae = 0.0;
  double isae = 0.0;
  for (auto _ : state) {
    const study::MrasRun run = study::run_sm_mras(plant::nominal_parameters(), o, scenario);
    iaae = run.iaae;
    isae = run.isae;
    benchmark::ClobberMemory();
  }
  state.counters["IAAE"] = iaae;
  state.counters["ISAE"] = isae;
}

void BM_PidPaperRun(benchmark::State& state) {
  // `hevctl simulate`'s default scenario: the paper's PID in the same cascade and run.
  const study::PreparedScenario prepared{study::Scenario{}};
  for (auto _ : state) {
    const sim::ClosedLoopResult r = prepared.run().result;
    benchmark::DoNotOptimize(r.integral.iae);
  }
}

void BM_SmMrasUpdate(benchmark::State& state) {
  control::SmMrasController c(control::paper_sm_mras_options("rm1"));
  c.reset({0.0, 20.0, 20.0, 0.4, true});
  double t = 0.0;
  double y = 20.0;
  for (auto _ : state) {
    t += 1e-3;
    y += 1e-6;
    benchmark::DoNotOptimize(c.update({t, 20.0, y, 0.0}));
  }
}

BENCHMARK(BM_SmMrasPaperRun)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PidPaperRun)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SmMrasUpdate);

}  // namespace
