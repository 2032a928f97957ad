// SPDX-License-Identifier: GPL-3.0-or-later
// One 20-s paper scenario (drive profile, 10° grade, PID Kp 9 Ki 0.1 Kd 0.3 + tuned inner PI,
// nominal parameters, 1-ms sampling): the figure issue 3 asks for.
#include "hevctl/sim/closed_loop.h"

#include <benchmark/benchmark.h>

#include "hevctl/control/lti_controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/sim/cycles.h"

namespace {

using namespace hevctl;

void run_scenario(benchmark::State& state, sim::IntegratorMethod method, double rk4_step,
                  bool continuous = false, bool locate_events = true, double rtol = 1e-6) {
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const sim::ReferenceProfile profile = sim::paper_drive_profile();
  const sim::GradeProfile grade = sim::GradeProfile::constant_deg(10.0);
  sim::ClosedLoopOptions o;
  o.integrator.method = method;
  o.integrator.cvode.rtol = rtol;
  o.integrator.erk.rtol = rtol;
  o.integrator.rk4.step = rk4_step;
  o.locate_events = locate_events;
  if (continuous) o.realization = sim::LoopRealization::kContinuous;
  double iae = 0.0;
  sim::OdeCounters counters;
  long events = 0;
  for (auto _ : state) {
    control::PidController outer(control::paper_pid_parameters());
    control::PidController inner(control::pi_parameters(pi));
    const sim::ClosedLoopResult r =
        sim::simulate(model, sim::LoopLaws{&outer, &inner}, profile, grade, o);
    iae = r.integral.iae;
    counters = r.counters;
    events = r.events;
    benchmark::DoNotOptimize(iae);
  }
  state.counters["rhs_evals"] = static_cast<double>(counters.rhs_evals);
  state.counters["steps"] = static_cast<double>(counters.steps);
  state.counters["events"] = static_cast<double>(events);
  state.counters["iae"] = iae;
}

void BM_PaperScenarioCvode(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kCvodeBdf, 1e-3);
}
void BM_PaperScenarioRk4OneMs(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kRk4, 1e-3);
}
void BM_PaperScenarioRk4QuarterMs(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kRk4, 2.5e-4);
}

// The continuous realization (both PID laws integrated with the plant, as a solve_ivp script
// with the controller inside its right-hand side computes): the comparison issue 3 asks for
// (tools/reference/scipy_closed_loop.py: LSODA at rtol 1e-6, 0.12 s). By default the switches
// (saturations, clamping, stop contacts, θ = 0) are located as events and each smooth piece
// is integrated with them frozen (docs/simulator.md); AcrossSwitches integrates through them.
void BM_PaperScenarioCvodeContinuous(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kCvodeBdf, 1e-3, true);
}
void BM_PaperScenarioCvodeContinuousAcrossSwitches(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kCvodeBdf, 1e-3, true, false);
}

// Dormand–Prince 5(4) (Boost.Odeint's stepper, error-controlled): the sampled loop integrates
// each 1-ms interval; the continuous realization locates the switches as events.
void BM_PaperScenarioDopri5(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kDopri5, 1e-3, false, true,
               static_cast<double>(state.range(0)) * 1e-9);
}
void BM_PaperScenarioDopri5Continuous(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kDopri5, 1e-3, true, true,
               static_cast<double>(state.range(0)) * 1e-9);
}
void BM_PaperScenarioBs32(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kBs32, 1e-3, false, true,
               static_cast<double>(state.range(0)) * 1e-9);
}
BENCHMARK(BM_PaperScenarioDopri5)->Arg(1000)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioBs32)
    ->Arg(1'000'000)
    ->Arg(100'000)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioDopri5Continuous)->Arg(100)->Arg(1)->Unit(benchmark::kMillisecond);
// Bogacki–Shampine and RK4 (h = 0.25 ms; integrated across the switches, RK4 has no event
// location) in the continuous realization, for the comparison of docs/simulator.md.
void BM_PaperScenarioBs32Continuous(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kBs32, 1e-3, true, true,
               static_cast<double>(state.range(0)) * 1e-9);
}
BENCHMARK(BM_PaperScenarioBs32Continuous)->Arg(1000)->Unit(benchmark::kMillisecond);
void BM_PaperScenarioRk4Continuous(benchmark::State& state) {
  run_scenario(state, sim::IntegratorMethod::kRk4, 2.5e-4, true);
}
BENCHMARK(BM_PaperScenarioRk4Continuous)->Unit(benchmark::kMillisecond);

// The H-infinity controller of eq (56) (7 states, balanced, Tustin, Hanus anti-windup) in the
// single loop: what montecarlo --mode nonlinear --controller paper:C_hinf runs per sample.
void run_hinf(benchmark::State& state, sim::IntegratorMethod method, bool continuous) {
  const plant::HevModel model(plant::nominal_parameters());
  const sim::ReferenceProfile profile = sim::paper_drive_profile();
  const sim::GradeProfile grade = sim::GradeProfile::constant_deg(10.0);
  control::LtiControllerParameters lp;
  lp.law = lti::balanced_realization(plant::paper_transfer_function("C_hinf"));
  lp.u_min = -12.0;
  lp.u_max = 12.0;
  lp.anti_windup = control::LtiAntiWindup::kHanus;
  sim::ClosedLoopOptions o;
  o.integrator.method = method;
  o.integrator.rk4.step = 1e-3;
  if (continuous) o.realization = sim::LoopRealization::kContinuous;
  sim::OdeCounters counters;
  for (auto _ : state) {
    control::LtiController law(lp);
    const sim::ClosedLoopResult r =
        sim::simulate(model, sim::LoopLaws{&law, nullptr}, profile, grade, o);
    counters = r.counters;
    benchmark::DoNotOptimize(r.integral.iae);
  }
  state.counters["rhs_evals"] = static_cast<double>(counters.rhs_evals);
  state.counters["steps"] = static_cast<double>(counters.steps);
}
void BM_HinfSingleLoopRk4OneMs(benchmark::State& state) {
  run_hinf(state, sim::IntegratorMethod::kRk4, false);
}
void BM_HinfSingleLoopCvodeContinuous(benchmark::State& state) {
  run_hinf(state, sim::IntegratorMethod::kCvodeBdf, true);
}

BENCHMARK(BM_HinfSingleLoopRk4OneMs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HinfSingleLoopCvodeContinuous)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioCvodeContinuous)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioCvodeContinuousAcrossSwitches)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioCvode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioRk4OneMs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperScenarioRk4QuarterMs)->Unit(benchmark::kMillisecond);

}  // namespace

// WLTC class 3b (1,800 s; issue 17's performance figure): the PID cascade from standstill on
// a flat road, the default sampled-loop integrator (Bogacki–Shampine, rtol 1e-3, one step a
// sample), nominal parameters.
void BM_WltcPidCascade(benchmark::State& state) {
  const bool friction_brake = (state.range(0) & 1) != 0;
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const sim::ReferenceProfile profile = sim::drive_cycle(sim::DriveCycle::kWltc3b);
  const sim::GradeProfile grade = sim::GradeProfile::none();
  sim::ClosedLoopOptions o;
  o.integrator = sim::sampled_loop_integrator();
  o.start = sim::StartMode::kStanding;
  o.t_final = 1800.0;
  o.brake.enabled = friction_brake;
  o.exponential_plant = (state.range(0) & 2) != 0;
  sim::OdeCounters counters;
  for (auto _ : state) {
    control::PidParameters speed = control::paper_pid_parameters();
    if (o.brake.enabled) speed.u_min = -o.brake.demand_span;  // θ_ref below 0: the brake's demand
    control::PidController outer(speed);
    control::PidController inner(control::pi_parameters(pi));
    const sim::ClosedLoopResult r =
        sim::simulate(model, sim::LoopLaws{&outer, &inner}, profile, grade, o);
    counters = r.counters;
    benchmark::DoNotOptimize(r.integral.iae);
  }
  state.counters["rhs_evals"] = static_cast<double>(counters.rhs_evals);
  state.counters["steps"] = static_cast<double>(counters.steps);
}
// /0: no brake; /1: the friction brake and standstill hold that `hevctl simulate` runs on a
// drive cycle by default (BrakeOptions, θ_ref from −π/2), with bs32 (`--solver bs32`: IAE
// 168.287 m). /2, /3: the same with ClosedLoopOptions::exponential_plant; /3 is the run of
// `hevctl simulate --profile cycle:wltc3b --grade none` (`--solver auto` takes the exponential
// step on a drive cycle: the same steps and rhs evaluations, IAE 168.290 m), issue 17's figure.
BENCHMARK(BM_WltcPidCascade)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
