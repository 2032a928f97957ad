// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/simulation_output.h"

#include <optional>
#include <string>
#include <variant>

#include "hevctl/control/tuning.h"
#include "hevctl/core/format.h"
#include "hevctl/report/drive_quality_output.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/drive_metrics.h"

namespace hevctl::report {

nlohmann::json run_metrics_json(const sim::ClosedLoopResult& r) {
  return {{"iae", number(r.integral.iae)},
          {"ise", number(r.integral.ise)},
          {"itae", number(r.integral.itae)},
          {"overshoot_pct", number(r.step.overshoot_pct)},
          {"rise_time_s", number(r.step.rise_time)},
          {"settling_time_s", number(r.step.settling_time)},
          {"steady_state_error", number(r.final_error)},
          {"step_status", std::string(sim::to_string(r.step.status))},
          {"step_message", r.step.message},
          {"control_effort_abs_V_s", number(r.integral.effort_abs)},
          {"control_effort_sq_V2_s", number(r.integral.effort_sq)},
          {"throttle_travel_rad", number(r.integral.throttle_travel)}};
}

void add_drive_metrics(nlohmann::json& metrics, const study::DriveMetrics& d) {
  metrics["drive_quality"] = drive_quality_json(d.quality.ratings);
  metrics["trace_tolerance"] = trace_tolerance_json(d.quality.tolerance);
  metrics["energy"] = trace_energy_json(d.quality.energy);
  metrics["closed_throttle_limit"] = {
      {"unreachable_time_s", number(d.closed_throttle.unreachable_time_s)},
      {"intervals", d.closed_throttle.intervals},
      {"max_shortfall_mps2", number(d.closed_throttle.max_shortfall_mps2)},
      {"min_speed_mps", number(d.closed_throttle.min_speed_mps)}};
}

nlohmann::json assumptions_json(const study::Assumptions& assumptions) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, value] : assumptions) {
    if (const auto* text = std::get_if<std::string>(&value)) {
      j[key] = *text;
    } else {
      j[key] = number(std::get<double>(value));
    }
  }
  return j;
}

nlohmann::json simulation_json(const study::PreparedScenario& p, const study::ScenarioRun& run) {
  const study::Scenario& sc = p.scenario();
  const sim::ClosedLoopResult& r = run.result;
  nlohmann::json j;
  j["status"] = std::string(sim::to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["metrics"] = run_metrics_json(r);
  if (p.controller().family == study::ControllerFamily::kSmMras) {
    j["metrics"]["iaae"] = number(run.iaae);
    j["metrics"]["isae"] = number(run.isae);
  }
  if (const std::optional<study::DriveMetrics> d = study::drive_metrics(p, run, p.parameters())) {
    add_drive_metrics(j["metrics"], *d);
  }
  if (p.loop_options().brake.enabled) {
    j["metrics"]["brake"] = {{"holds", r.brake_holds},
                             {"braking_time_s", number(r.braking_time_s)}};
  }
  const sim::ClosedLoopOptions& loop = p.loop_options();
  const sim::IntegratorMethod method = loop.integrator.method;
  const bool rk4 = method == sim::IntegratorMethod::kRk4;
  // The exponential step (Scenario::solver) with the integrator as its fallback.
  const bool exponential = loop.exponential_plant;
  j["solver"] = {
      {"name", exponential ? std::string("exponential") : std::string(sim::to_string(method))},
      {"fallback",
       exponential ? nlohmann::json(std::string(sim::to_string(method))) : nlohmann::json(nullptr)},
      {"exponential_steps", r.exponential_steps},
      {"rtol", rk4 ? nlohmann::json(nullptr)
                   : number(method == sim::IntegratorMethod::kCvodeBdf ? loop.integrator.cvode.rtol
                                                                       : loop.integrator.erk.rtol)},
      {"rk4_step_s", rk4 ? number(loop.integrator.rk4.step) : nlohmann::json(nullptr)},
      {"rhs_evals", r.counters.rhs_evals},
      {"steps", r.counters.steps},
      {"restarts", r.counters.restarts},
      {"events", r.events}};
  nlohmann::json assumptions = {
      {"controller", assumptions_json(p.controller_assumptions())},
      {"controller_name", sc.controller},
      {"loop", std::string(sim::to_string(p.topology()))},
      {"loop_description", p.loop_description()},
      {"sample_period_s", sc.sample_period},
      {"realization", sc.realization == "sampled"
                          ? "sampled-data: controllers every sample period, zero-order hold"
                          : "continuous: the laws' states integrated with the plant (no hold)"},
      {"params", sc.params},
      {"engine_map", sc.engine_map},
      {"brake", sc.brake == "friction"
                    ? "friction: full brake " + core::format_number(sc.brake_decel) +
                          " m/s^2 of deceleration at theta_ref = -pi/2, proportional "
                          "above, standstill hold while v_ref = 0 and |v| < 0.5 m/s "
                          "(docs/cycles.md)"
                    : std::string("none (the paper's plant)")},
      {"grade", p.grade().description()},
      {"profile", p.profile().name()},
      {"start", sc.start},
      {"t_final_s", sc.t_final},
      {"metrics",
       "IAE/ISE/ITAE of v_ref - v integrated as quadrature states with the plant; "
       "step metrics over the first step of the reference; drive_quality (SAE J2951), "
       "trace_tolerance (EPA, 2 mph within +/-1 s) and energy of the logged v against v_ref with "
       "the road load of the parameters (docs/drive-quality.md); closed_throttle_limit: where "
       "dv_ref/dt is below the closed throttle's deceleration at v_ref (what the friction "
       "brake, when on, delivers)"}};
  if (p.inner_pi()) {
    const control::PiTuning& pi = *p.inner_pi();
    assumptions["inner_pi"] = {{"kp", pi.gains.kp},
                               {"ki", pi.gains.ki},
                               {"rule",
                                "lambda: PI zero cancels "
                                "the slowest pole of eq (16) at nominal parameters, PM 70 deg"},
                               {"supply_voltage_V", pi.spec.supply_voltage}};
  }
  j["assumptions"] = assumptions;
  return j;
}

}  // namespace hevctl::report
