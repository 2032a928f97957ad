// SPDX-License-Identifier: GPL-3.0-or-later
// The STF-PID's cost (issue 6: an STF-PID 20-s run at most 4x a PID run; fuzzy evaluation per
// controller sample): the paper scenario of closed_loop_bench.cc (drive profile, 10° grade,
// tuned inner PI, nominal parameters, 1-ms sampling, CVODE rtol 1e-6) with the PID, the STF-PID
// evaluating its surface from the precomputed table (default) and from fuzzylite's engine;
// and the per-sample costs of the surface alone and of one controller update.
#include <cmath>

#include <benchmark/benchmark.h>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/sim/closed_loop.h"

namespace {

using namespace hevctl;

struct Scenario {
  plant::Parameters p = plant::nominal_parameters();
  plant::HevModel model{p};
  control::PiTuning pi = control::tune_throttle_pi(p);
  sim::ReferenceProfile profile = sim::paper_drive_profile();
  sim::GradeProfile grade = sim::GradeProfile::constant_deg(10.0);
  sim::ClosedLoopOptions options = [] {
    sim::ClosedLoopOptions o;
    o.integrator.cvode.rtol = 1e-6;
    return o;
  }();
};

const Scenario& scenario() {
  static const Scenario kScenario;
  return kScenario;
}

control::FuzzyPidOptions fuzzy(control::FuzzySurfaceEvaluation method) {
  control::FuzzyPidOptions o;
  o.evaluation = method;
  return o;
}

void report(benchmark::State& state, const sim::ClosedLoopResult& r) {
  if (r.status != sim::RunStatus::kOk) state.SkipWithError(r.message.c_str());
  state.counters["iae"] = r.integral.iae;
  state.counters["rhs_evals"] = static_cast<double>(r.counters.rhs_evals);
}

// Runs the loop once an iteration with the speed law make_outer() returns (made inside the timed
// loop: each benchmark says what that costs) and the paper's inner PI.
template <typename MakeOuter>
void run_loop(benchmark::State& state, MakeOuter make_outer) {
  const Scenario& s = scenario();
  sim::ClosedLoopResult r;
  for (auto _ : state) {
    auto outer = make_outer();
    control::PidController inner(control::pi_parameters(s.pi));
    r = sim::simulate(s.model, sim::LoopLaws{&outer, &inner}, s.profile, s.grade, s.options);
    const double iae = r.integral.iae;  // a const copy: the non-const overload
    benchmark::DoNotOptimize(iae);      // clobbers doubles with this GCC
  }
  report(state, r);
}

void BM_PidRun(benchmark::State& state) {
  run_loop(state, [] { return control::PidController(control::paper_pid_parameters()); });
}

// A prepared controller copied per run (how Table 4 and Monte Carlo use it).
void BM_StfPidRunTable(benchmark::State& state) {
  const control::FuzzyPidController prototype(fuzzy(control::FuzzySurfaceEvaluation::kTable));
  run_loop(state, [&prototype] { return control::FuzzyPidController(prototype); });
}

// The same with the table built inside every run (101 x 101 fuzzylite evaluations).
void BM_StfPidRunTableWithConstruction(benchmark::State& state) {
  run_loop(state, [] {
    return control::FuzzyPidController(fuzzy(control::FuzzySurfaceEvaluation::kTable));
  });
}

// fuzzylite's Mamdani engine at every one of the 20,000 samples.
void BM_StfPidRunEngine(benchmark::State& state) {
  const control::FuzzyPidController prototype(fuzzy(control::FuzzySurfaceEvaluation::kEngine));
  run_loop(state, [&prototype] { return control::FuzzyPidController(prototype); });
}

// One evaluation of the surface K'(x_e, x_de), inputs swept over the universe.
void surface_cost(benchmark::State& state, control::FuzzySurfaceEvaluation method) {
  control::FuzzyPidController c(fuzzy(method));
  double x = -0.1;
  for (auto _ : state) {
    x = x > 0.1 ? -0.1 : x + 1.37e-4;
    const control::NormalizedGains g = c.surface(x, 0.61 * x + 0.013);
    benchmark::DoNotOptimize(g.kp);
  }
}
void BM_FuzzySurfaceEngine(benchmark::State& state) {
  surface_cost(state, control::FuzzySurfaceEvaluation::kEngine);
}
void BM_FuzzySurfaceTable(benchmark::State& state) {
  surface_cost(state, control::FuzzySurfaceEvaluation::kTable);
}

// One controller sample (error rate, surface, eq 33, PID update) against the PID's.
void update_cost(benchmark::State& state, control::Controller& c) {
  c.reset({.t = 0.0, .reference = 20.0, .measurement = 20.0, .output = 0.3});
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    const double y = 20.0 + 1.5 * std::sin(3.0 * t);
    benchmark::DoNotOptimize(c.update({.t = t, .reference = 20.0, .measurement = y}));
  }
}
void BM_PidUpdate(benchmark::State& state) {
  control::PidController c(control::paper_pid_parameters());
  update_cost(state, c);
}
void BM_StfPidUpdateTable(benchmark::State& state) {
  control::FuzzyPidController c(fuzzy(control::FuzzySurfaceEvaluation::kTable));
  update_cost(state, c);
}
void BM_StfPidUpdateEngine(benchmark::State& state) {
  control::FuzzyPidController c(fuzzy(control::FuzzySurfaceEvaluation::kEngine));
  update_cost(state, c);
}

BENCHMARK(BM_PidRun)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StfPidRunTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StfPidRunTableWithConstruction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StfPidRunEngine)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_FuzzySurfaceEngine)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FuzzySurfaceTable)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_PidUpdate)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_StfPidUpdateTable)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_StfPidUpdateEngine)->Unit(benchmark::kMicrosecond);

}  // namespace
