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
#include "hevctl/study/simulation.h"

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

nlohmann::json simulation_json(const study::SimulationResult& result) {
  const sim::ClosedLoopResult& r = result.run.result;
  const study::RunAssumptions& a = result.assumptions;
  nlohmann::json j;
  j["status"] = std::string(sim::to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["metrics"] = run_metrics_json(r);
  if (result.has_adaptation_metrics) {
    j["metrics"]["iaae"] = number(result.run.iaae);
    j["metrics"]["isae"] = number(result.run.isae);
  }
  if (result.drive) add_drive_metrics(j["metrics"], *result.drive);
  if (result.brake) {
    j["metrics"]["brake"] = {{"holds", r.brake_holds},
                             {"braking_time_s", number(r.braking_time_s)}};
  }
  const study::SolverReport& s = result.solver;
  j["solver"] = {{"name", s.name},
                 {"fallback", s.fallback ? nlohmann::json(std::string(sim::to_string(*s.fallback)))
                                         : nlohmann::json(nullptr)},
                 {"exponential_steps", s.exponential_steps},
                 {"rtol", s.rtol ? number(*s.rtol) : nlohmann::json(nullptr)},
                 {"rk4_step_s", s.rk4_step_s ? number(*s.rk4_step_s) : nlohmann::json(nullptr)},
                 {"rhs_evals", s.counters.rhs_evals},
                 {"steps", s.counters.steps},
                 {"restarts", s.counters.restarts},
                 {"events", s.events}};
  nlohmann::json assumptions = {{"controller", assumptions_json(a.controller)},
                                {"controller_name", a.controller_name},
                                {"loop", std::string(sim::to_string(a.loop))},
                                {"loop_description", a.loop_description},
                                {"sample_period_s", a.sample_period_s},
                                {"realization", study::realization_description(a.realization)},
                                {"params", a.params},
                                {"engine_map", std::string(plant::to_string(a.engine_map))},
                                {"brake", study::brake_description(a.brake_decel_mps2)},
                                {"grade", a.grade},
                                {"profile", a.profile},
                                {"start", std::string(sim::to_string(a.start))},
                                {"t_final_s", a.t_final_s},
                                {"metrics", std::string(study::simulation_metrics_description())}};
  if (a.inner_pi) {
    const control::PiTuning& pi = *a.inner_pi;
    assumptions["inner_pi"] = {{"kp", pi.gains.kp},
                               {"ki", pi.gains.ki},
                               {"rule", std::string(study::inner_pi_rule_description())},
                               {"supply_voltage_V", pi.spec.supply_voltage}};
  }
  j["assumptions"] = assumptions;
  return j;
}

}  // namespace hevctl::report
