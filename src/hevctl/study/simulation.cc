// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/simulation.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "hevctl/core/format.h"

namespace hevctl::study {

std::string realization_description(Realization realization) {
  return realization == Realization::kSampled
             ? "sampled-data: controllers every sample period, zero-order hold"
             : "continuous: the laws' states integrated with the plant (no hold)";
}

std::string brake_description(const std::optional<double>& decel_mps2) {
  if (!decel_mps2) return "none (the paper's plant)";
  return "friction: full brake " + core::format_number(*decel_mps2) +
         " m/s^2 of deceleration at theta_ref = -pi/2, proportional above, standstill hold while "
         "v_ref = 0 and |v| < 0.5 m/s (docs/cycles.md)";
}

std::string_view simulation_metrics_description() {
  return "IAE/ISE/ITAE of v_ref - v integrated as quadrature states with the plant; step "
         "metrics over the first step of the reference; drive_quality (SAE J2951), "
         "trace_tolerance (EPA, 2 mph within +/-1 s) and energy of the logged v against v_ref "
         "with the road load of the parameters (docs/drive-quality.md); closed_throttle_limit: "
         "where dv_ref/dt is below the closed throttle's deceleration at v_ref (what the "
         "friction brake, when on, delivers)";
}

std::string_view inner_pi_rule_description() {
  return "lambda: PI zero cancels the slowest pole of eq (16) at nominal parameters, PM 70 deg";
}

namespace {

SolverReport solver_report(const PreparedScenario& p, const sim::ClosedLoopResult& r) {
  const sim::ClosedLoopOptions& loop = p.loop_options();
  const sim::IntegratorMethod method = loop.integrator.method;
  SolverReport s;
  // The exponential step (Scenario::solver) with the integrator as its fallback.
  s.name =
      loop.exponential_plant ? std::string("exponential") : std::string(sim::to_string(method));
  if (loop.exponential_plant) s.fallback = method;
  s.exponential_steps = r.exponential_steps;
  if (method == sim::IntegratorMethod::kRk4) {
    s.rk4_step_s = loop.integrator.rk4.step;
  } else {
    s.rtol = method == sim::IntegratorMethod::kCvodeBdf ? loop.integrator.cvode.rtol
                                                        : loop.integrator.erk.rtol;
  }
  s.counters = r.counters;
  s.events = r.events;
  return s;
}

RunAssumptions run_assumptions(const PreparedScenario& p) {
  const Scenario& sc = p.scenario();
  RunAssumptions a;
  a.controller = p.controller_assumptions();
  a.controller_name = sc.controller.text;
  a.loop = p.topology();
  a.loop_description = p.loop_description();
  a.sample_period_s = sc.sample_period;
  a.realization = sc.realization;
  a.params = sc.params.text();
  a.engine_map = sc.engine_map;
  if (sc.brake == BrakeChoice::kFriction) a.brake_decel_mps2 = sc.brake_decel;
  a.grade = p.grade().description();
  a.profile = p.profile().name();
  a.start = sc.start.value_or(sim::StartMode::kSteady);
  a.t_final_s = sc.t_final;
  a.inner_pi = p.inner_pi();
  return a;
}

}  // namespace

SimulationResult simulate(const PreparedScenario& p, int repeat) {
  SimulationResult out;
  out.run = p.run();
  if (repeat > 1) {
    std::vector<double> times{out.run.result.elapsed_s};
    for (int i = 1; i < repeat; ++i) times.push_back(p.run().result.elapsed_s);
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2),
                     times.end());
    out.run.result.elapsed_s = times[times.size() / 2];
  }
  out.drive = drive_metrics(p, out.run, p.parameters());
  out.has_adaptation_metrics = p.controller().family == ControllerFamily::kSmMras;
  out.brake = p.loop_options().brake.enabled;
  out.solver = solver_report(p, out.run.result);
  out.assumptions = run_assumptions(p);
  return out;
}

SimulationResult simulate(const Scenario& scenario) { return simulate(PreparedScenario(scenario)); }

}  // namespace hevctl::study
