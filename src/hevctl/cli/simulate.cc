// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl simulate`: one nonlinear closed-loop run of the paper's cascade (Fig. 3).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <span>
#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/json_util.h"
#include "hevctl/cli/system_spec.h"
#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/control/tuning.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/sim/closed_loop.h"

namespace hevctl::cli {

namespace {

struct SimulateOptions {
  std::string controller = "pid";
  std::string reference_model = "rm1";  // sm-mras
  std::string switching = "sign";       // sm-mras: sign | sat
  double boundary_layer = 0.0;          // sm-mras, with sat
  std::string fuzzy_rules;              // stf-pid: FLL/FIS file (empty: data/fuzzy/stf_pid.fll)
  std::string params = "nominal";
  std::string grade = "const:10";
  std::string profile = "paper";
  std::string start = "steady";
  std::string engine_map = "idle-as-braking";
  std::string solver = "cvode";
  std::string realization = "sampled";
  double rtol = 1e-6;
  double sample_period = 1e-3;
  double t_final = 20.0;
  double rk4_step = 0.0;
  bool json = false;
  std::string out;
  std::string config;
};

// Applies a TOML config (same keys as the long flags, '-' or '_'): values given on the command
// line win. Unknown keys, wrong types and unreadable files are bad input.
void apply_config(SimulateOptions& o, const CLI::App& cmd) {
  std::ifstream in(o.config);
  if (!in) throw std::invalid_argument("--config '" + o.config + "': cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  toml::table doc;
  try {
    doc = toml::parse(text.str(), o.config);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "--config " << o.config << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
  for (const auto& entry : doc) {
    const toml::key& key_view = entry.first;
    const toml::node& node = entry.second;
    std::string key(key_view.str());
    for (char& c : key) c = c == '_' ? '-' : c;
    const CLI::Option* flag = nullptr;
    try {
      flag = cmd.get_option("--" + key);
    } catch (const CLI::OptionNotFound&) {
      flag = nullptr;
    }
    if (flag == nullptr || key == "config") {
      throw std::invalid_argument("--config " + o.config + ": unknown key '" +
                                  std::string(key_view.str()) + "'");
    }
    if (flag->count() > 0) continue;  // the command line wins
    auto text_value = [&]() {
      const std::optional<std::string> v = node.value<std::string>();
      if (!v) {
        throw std::invalid_argument("--config " + o.config + ": '" + std::string(key_view.str()) +
                                    "' must be a string");
      }
      return *v;
    };
    auto number_value = [&]() {
      const std::optional<double> v = node.value<double>();
      if (!node.is_number() || !v) {
        throw std::invalid_argument("--config " + o.config + ": '" + std::string(key_view.str()) +
                                    "' must be a number");
      }
      return *v;
    };
    if (key == "controller")
      o.controller = text_value();
    else if (key == "reference-model")
      o.reference_model = text_value();
    else if (key == "switching")
      o.switching = text_value();
    else if (key == "boundary-layer")
      o.boundary_layer = number_value();
    else if (key == "fuzzy-rules")
      o.fuzzy_rules = text_value();
    else if (key == "params")
      o.params = text_value();
    else if (key == "grade")
      o.grade = text_value();
    else if (key == "profile")
      o.profile = text_value();
    else if (key == "start")
      o.start = text_value();
    else if (key == "engine-map")
      o.engine_map = text_value();
    else if (key == "solver")
      o.solver = text_value();
    else if (key == "realization")
      o.realization = text_value();
    else if (key == "out")
      o.out = text_value();
    else if (key == "rtol")
      o.rtol = number_value();
    else if (key == "sample-period")
      o.sample_period = number_value();
    else if (key == "t-final")
      o.t_final = number_value();
    else if (key == "rk4-step")
      o.rk4_step = number_value();
    else if (key == "json") {
      const std::optional<bool> v = node.value<bool>();
      if (!v || !node.is_boolean()) {
        throw std::invalid_argument("--config " + o.config + ": 'json' must be true or false");
      }
      o.json = *v;
    }
  }
}

// An option's value as the user may have typed it (%g: "1e-06", "nan", "inf"), for messages.
std::string as_typed(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// A number for the summary: "undefined" for NaN, never "nan".
std::string fmt(double x) { return std::isnan(x) ? "undefined" : as_typed(x); }

double parse_number(std::string_view text, std::string_view what) {
  const std::optional<double> x = finite_number(text);
  if (!x) {
    throw std::invalid_argument(std::string(what) + ": '" + std::string(text) +
                                "' is not a finite number");
  }
  return *x;
}

sim::GradeProfile grade_from_spec(std::string_view spec, double duration) {
  if (spec == "none") return sim::GradeProfile::none();
  if (spec.starts_with("const:")) {
    const double deg = parse_number(spec.substr(6), "--grade const:DEG");
    if (!(std::abs(deg) < 90.0)) {
      throw std::invalid_argument("--grade '" + std::string(spec) +
                                  "': a grade must lie strictly between -90 and 90 degrees");
    }
    return sim::GradeProfile::constant_deg(deg);
  }
  if (spec.starts_with("random:")) {
    const std::optional<std::uint64_t> seed = unsigned_number(spec.substr(7));
    if (!seed) {
      throw std::invalid_argument("--grade '" + std::string(spec) +
                                  "': expected random:SEED with SEED a non-negative integer");
    }
    sim::RandomGradeOptions o;
    o.duration_s = duration;
    return sim::GradeProfile::random(*seed, o);
  }
  if (!std::filesystem::exists(std::string(spec))) {
    throw std::invalid_argument("--grade '" + std::string(spec) +
                                "': expected none, const:DEG, random:SEED or a CSV file");
  }
  return sim::read_grade_csv(std::string(spec));
}

sim::ReferenceProfile profile_from_spec(std::string_view spec) {
  if (spec == "paper") return sim::paper_drive_profile();
  if (spec == "throttle-sine") return sim::throttle_sine_reference();
  if (!std::filesystem::exists(std::string(spec))) {
    throw std::invalid_argument("--profile '" + std::string(spec) +
                                "': expected paper, throttle-sine or a CSV file (t,v_ref)");
  }
  return sim::read_speed_profile_csv(std::string(spec));
}

nlohmann::json metrics_json(const sim::ClosedLoopResult& r) {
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

int run_simulate(const SimulateOptions& o) {
  if (o.controller != "pid" && o.controller != "stf-pid" && o.controller != "sm-mras") {
    throw std::invalid_argument("--controller '" + o.controller +
                                "': unknown controller; available: pid, stf-pid, sm-mras");
  }
  if (o.controller != "pid" && o.realization == "continuous") {
    throw std::invalid_argument(
        "--realization continuous: only the pid has a continuous-time "
        "realization; " +
        o.controller + " runs sampled");
  }
  if (o.realization != "sampled" && o.realization != "continuous") {
    throw std::invalid_argument("--realization '" + o.realization +
                                "': expected sampled or continuous");
  }
  if (o.solver != "cvode" && o.solver != "rk4") {
    throw std::invalid_argument("--solver '" + o.solver + "': expected cvode or rk4");
  }
  if (!(o.rtol > 0.0 && o.rtol < 1.0)) {
    throw std::invalid_argument("--rtol " + as_typed(o.rtol) + ": expected 0 < rtol < 1");
  }
  if (!(o.sample_period > 0.0 && o.sample_period <= 0.1)) {
    throw std::invalid_argument("--sample-period " + as_typed(o.sample_period) +
                                ": expected 0 < h <= 0.1 s");
  }
  if (!(o.t_final > 0.0 && o.t_final <= 1e5)) {
    throw std::invalid_argument("--t-final " + as_typed(o.t_final) +
                                ": expected 0 < t_final <= 1e5 s");
  }
  if (!(o.rk4_step >= 0.0 && o.rk4_step <= o.sample_period)) {
    throw std::invalid_argument("--rk4-step " + as_typed(o.rk4_step) +
                                ": expected 0 <= h <= the sample period " +
                                as_typed(o.sample_period) + " s (0: a quarter of it)");
  }
  const plant::Parameters params = plant::parameters_from_spec(o.params);
  plant::HevOptions model_options;
  model_options.vehicle.engine_map = plant::engine_map_from_string(o.engine_map);
  const sim::ReferenceProfile profile = profile_from_spec(o.profile);
  const sim::GradeProfile grade = grade_from_spec(o.grade, o.t_final);
  const bool throttle_only = o.profile == "throttle-sine";

  const plant::HevModel model(params, model_options);
  control::PiTuningSpec spec;
  spec.sample_period = o.sample_period;
  // The controllers are designed on the nominal model and applied unchanged to the plant under
  // test (lower/upper/sampled parameters): that is the robustness experiment of Table 4.
  const control::PiTuning pi = control::tune_throttle_pi(plant::nominal_parameters(), spec);
  if (pi.status != control::TuningStatus::kOk) throw NumericalFailure("inner PI: " + pi.message);
  control::PidController inner(control::pi_parameters(pi));
  control::PidController outer(control::paper_pid_parameters(o.sample_period));
  // The outer law: the paper's PID, the self-tuning fuzzy PID (Section 3) or the SM-MRAS
  // (Section 4), all designed on nominal data and run at the sample period.
  std::unique_ptr<control::Controller> outer_law;
  nlohmann::json controller_assumptions =
      "outer PID Kp 9, Ki 0.1, Kd 0.3 (paper), theta_ref limited to [0, pi/2], "
      "derivative filter N = 10, clamping anti-windup";
  control::AdaptationErrorIntegrals adaptation;
  if (o.controller == "stf-pid") {
    control::FuzzyPidOptions fo;
    fo.rules_file = o.fuzzy_rules;
    fo.pid = control::fuzzy_pid_base_parameters(o.sample_period);
    outer_law = std::make_unique<control::FuzzyPidController>(fo);
    controller_assumptions = {
        {"law",
         "self-tuning fuzzy PID: Kp, Ki, Kd = 0.1 + 9.9 K' (eq 33), K' from Table 2's 25 "
         "rules (the same table for each output), Mamdani min/max, centroid"},
        {"rules_file", fo.rules_file.empty() ? control::default_fuzzy_rules_file().string()
                                             : fo.rules_file.string()},
        {"error_scale_per_m_s", fo.error_scale},
        {"error_rate_scale_s2_per_m", fo.error_rate_scale},
        {"error_rate_filter_s", fo.error_rate_filter_time_constant},
        {"surface", std::string(control::to_string(fo.evaluation)) +
                        " (precomputed 101x101 grid, bilinear; see docs/fuzzy_pid.md)"}};
  } else if (o.controller == "sm-mras") {
    control::SmMrasOptions mo = control::paper_sm_mras_options(o.reference_model, o.sample_period);
    mo.switching = control::parse_switching_function(o.switching);
    if (mo.switching == control::SwitchingFunction::kSaturation)
      mo.boundary_layer = o.boundary_layer;
    outer_law = std::make_unique<control::SmMrasController>(mo);
    controller_assumptions = {
        {"law",
         "sliding-mode MRAS (eqs 34-51): u = u_eq + M sw(s), s = y_e + k int y_e, "
         "f2 by its numerical value k1 of eq (28); output theta_ref in [0, pi/2]"},
        {"reference_model", o.reference_model},
        {"k", mo.k},
        {"M", mo.hitting_gain},
        {"switching", o.switching},
        {"boundary_layer", mo.switching == control::SwitchingFunction::kSaturation
                               ? number(mo.boundary_layer)
                               : nlohmann::json(nullptr)},
        {"metrics", "IAAE/ISAE of y_m - y: exact integrals of the per-sample linear interpolant"}};
  }
  control::Controller& outer_ref =
      outer_law ? *outer_law : static_cast<control::Controller&>(outer);

  sim::ClosedLoopOptions loop;
  loop.sample_period = o.sample_period;
  loop.t_final = o.t_final;
  loop.start = sim::start_mode_from_string(o.start);
  loop.integrator.method =
      o.solver == "rk4" ? sim::IntegratorMethod::kRk4 : sim::IntegratorMethod::kCvodeBdf;
  loop.integrator.cvode.rtol = o.rtol;
  // RK4 at the sample period is inaccurate for Table 1's lower column (its throttle stop
  // contact mode is near 1270 rad/s): a quarter period keeps IAE within ~0.1 % of CVODE.
  loop.integrator.rk4.step = o.rk4_step > 0.0 ? o.rk4_step : o.sample_period / 4.0;
  loop.log_every = std::max(1, static_cast<int>(std::lround(0.01 / o.sample_period)));
  if (o.controller == "sm-mras") {
    loop.on_sample = [&adaptation](double t, std::span<const double>,
                                   const control::Controller* c) {
      if (c != nullptr) adaptation.add(t, c->diagnostics().adaptation_error);
    };
  }
  // Every option is valid by now: only then does --out come into existence.
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const sim::ClosedLoopResult r =
      o.realization == "sampled"
          ? sim::simulate_cascade(model, throttle_only ? nullptr : &outer_ref, inner, profile,
                                  grade, loop)
          : sim::simulate_cascade_continuous(model, throttle_only ? nullptr : &outer, inner,
                                             profile, grade, loop);

  nlohmann::json j;
  j["status"] = std::string(sim::to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["metrics"] = metrics_json(r);
  if (o.controller == "sm-mras") {
    j["metrics"]["iaae"] = number(adaptation.iaae());
    j["metrics"]["isae"] = number(adaptation.isae());
  }
  j["solver"] = {{"name", o.solver},
                 {"rtol", o.solver == "cvode" ? number(o.rtol) : nlohmann::json(nullptr)},
                 {"rk4_step_s",
                  o.solver == "rk4" ? number(loop.integrator.rk4.step) : nlohmann::json(nullptr)},
                 {"rhs_evals", r.counters.rhs_evals},
                 {"steps", r.counters.steps},
                 {"restarts", r.counters.restarts},
                 {"elapsed_s", r.elapsed_s}};
  j["assumptions"] = {
      {"controller", controller_assumptions},
      {"controller_name", o.controller},
      {"inner_pi",
       {{"kp", pi.gains.kp},
        {"ki", pi.gains.ki},
        {"rule",
         "lambda: PI zero cancels "
         "the slowest pole of eq (16) at nominal parameters, PM 70 deg"},
        {"supply_voltage_V", spec.supply_voltage}}},
      {"sample_period_s", o.sample_period},
      {"realization", o.realization == "sampled"
                          ? "sampled-data: controllers every sample period, zero-order hold"
                          : "continuous: PID/PI laws integrated with the plant (no hold)"},
      {"params", o.params},
      {"engine_map", o.engine_map},
      {"grade", grade.description()},
      {"profile", profile.name()},
      {"start", o.start},
      {"t_final_s", o.t_final},
      {"metrics",
       "IAE/ISE/ITAE of v_ref - v integrated as quadrature states with the plant; "
       "step metrics over the first step of the reference"}};
  if (!o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    batch.add(dir / "trajectory.csv", sim::to_csv(r.trajectory));
    batch.add(dir / "metrics.json", j.dump(2) + "\n");
    batch.commit();
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "status            " << j["status"].get<std::string>() << "\n"
              << "IAE               " << fmt(r.integral.iae) << " m\n"
              << "ISE               " << fmt(r.integral.ise) << " m^2/s\n"
              << "ITAE              " << fmt(r.integral.itae) << " m s\n"
              << "final error       " << fmt(r.final_error) << " m/s\n";
    // A run that could not start has no step to describe.
    if (r.status != sim::RunStatus::kInfeasibleStart) {
      std::cout << "first step        ";
      if (r.step.status == sim::StepMetricsStatus::kOk) {
        std::cout << "overshoot " << fmt(r.step.overshoot_pct) << " %, rise "
                  << fmt(r.step.rise_time) << " s, settling " << fmt(r.step.settling_time)
                  << " s\n";
      } else {
        std::cout << sim::to_string(r.step.status)
                  << (r.step.message.empty() ? "" : ": " + r.step.message) << "\n";
      }
    }
    std::cout << "solver            " << o.solver << ", " << r.counters.steps << " steps, "
              << r.counters.rhs_evals << " rhs evaluations, " << fmt(r.elapsed_s) << " s\n";
  }
  // The step metrics' status is reported, not failed on: the paper's own scenario does not
  // settle in the 2 % band within its first step's window (6-12 s) with any of the controllers.
  if (r.status != sim::RunStatus::kOk) throw NumericalFailure(r.message);
  return kExitOk;
}

}  // namespace

void register_simulate(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "One nonlinear closed-loop run of the cascade");
  cmd->add_option("--config", o->config,
                  "TOML file with the same keys as the flags (e.g. solver = \"rk4\"); flags win");
  cmd->add_option("--controller", o->controller, "outer controller: pid|stf-pid|sm-mras")
      ->capture_default_str();
  cmd->add_option("--reference-model", o->reference_model, "sm-mras: rm1|rm2 (Table 3)")
      ->capture_default_str();
  cmd->add_option("--switching", o->switching, "sm-mras: sign (paper) | sat (boundary layer)")
      ->capture_default_str();
  cmd->add_option("--boundary-layer", o->boundary_layer, "sm-mras with sat: layer width phi");
  cmd->add_option("--fuzzy-rules", o->fuzzy_rules,
                  "stf-pid: FLL or FIS rule base (default data/fuzzy/stf_pid.fll)");
  cmd->add_option("--params", o->params, "nominal|lower|upper|sample:SEED|FILE.toml")
      ->capture_default_str();
  cmd->add_option("--grade", o->grade, "none|const:DEG|random:SEED|FILE.csv")
      ->capture_default_str();
  cmd->add_option("--profile", o->profile, "paper|throttle-sine|FILE.csv")->capture_default_str();
  cmd->add_option("--start", o->start, "steady|standing")->capture_default_str();
  cmd->add_option("--engine-map", o->engine_map, "as-written|idle-as-braking|regenerative")
      ->capture_default_str();
  cmd->add_option("--solver", o->solver, "cvode|rk4")->capture_default_str();
  cmd->add_option(
         "--realization", o->realization,
         "sampled (controllers at the sample period, ZOH) | continuous (PID as ODE states)")
      ->capture_default_str();
  cmd->add_option("--rtol", o->rtol, "CVODE relative tolerance")->capture_default_str();
  cmd->add_option("--sample-period", o->sample_period, "controller period, s")
      ->capture_default_str();
  cmd->add_option("--t-final", o->t_final, "run length, s")->capture_default_str();
  cmd->add_option("--rk4-step", o->rk4_step,
                  "RK4 step, s (default: a quarter of the sample period)");
  cmd->add_flag("--json", o->json, "machine-readable JSON on stdout");
  cmd->add_option("--out", o->out, "write trajectory.csv and metrics.json under this directory");
  cmd->callback([o, cmd, &run] {
    run = [o, cmd] {
      if (!o->config.empty()) apply_config(*o, *cmd);
      return run_simulate(*o);
    };
  });
}

}  // namespace hevctl::cli
