// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/scenario.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <toml++/toml.h>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/lti_controller.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/plant/vehicle_model.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

namespace {

double parse_number(std::string_view text, std::string_view what) {
  const std::optional<double> x = finite_number(text);
  if (!x) {
    throw std::invalid_argument(std::string(what) + ": '" + core::excerpt(text) +
                                "' is not a finite number");
  }
  return *x;
}

// Whether `spec` names an existing file system entry; false, not an exception, for a name
// the file system refuses (ENAMETOOLONG was exit 1, "filesystem error").
bool path_exists(std::string_view spec) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::path(spec), ec);
}

void validate_numbers(const Scenario& s) {
  if (!(s.rtol == 0.0 || (s.rtol >= core::kMinRtol && s.rtol < 1.0))) {
    throw std::invalid_argument(
        "--rtol " + core::format_value(s.rtol) + ": expected " +
        core::format_value(core::kMinRtol) +
        " <= rtol < 1 (or 0: the solver's default); below 1e-13, about 500 ulps of a double, "
        "the integrators' error estimate is round-off and cannot be honoured");
  }
  if (!(s.sample_period > 0.0 && s.sample_period <= 0.1)) {
    throw std::invalid_argument("--sample-period " + core::format_value(s.sample_period) +
                                ": expected 0 < h <= 0.1 s");
  }
  if (!(s.t_final > 0.0 && s.t_final <= 1e5)) {
    throw std::invalid_argument("--t-final " + core::format_value(s.t_final) +
                                ": expected 0 < t_final <= 1e5 s");
  }
  if (!(s.rk4_step >= 0.0 && s.rk4_step <= s.sample_period)) {
    throw std::invalid_argument("--rk4-step " + core::format_value(s.rk4_step) +
                                ": expected 0 <= h <= the sample period " +
                                core::format_value(s.sample_period) + " s (0: a quarter of it)");
  }
  // Bounded before it starts (core/limits.h): the samples and the RK4 steps of the run.
  if (!(s.max_steps >= 1.0) || !std::isfinite(s.max_steps)) {
    throw std::invalid_argument("--max-steps " + core::format_value(s.max_steps) +
                                ": expected a finite number >= 1");
  }
  const double samples = s.t_final / s.sample_period;
  if (samples > s.max_steps) {
    throw std::invalid_argument("--sample-period " + core::format_value(s.sample_period) +
                                " with --t-final " + core::format_value(s.t_final) + ": " +
                                core::format_value(std::ceil(samples)) +
                                " samples, beyond the limit of " + core::format_value(s.max_steps) +
                                " (--max-steps N lifts it; core::kMaxRunSteps, docs/cli.md)");
  }
  if (s.solver == "rk4" && s.rk4_step > 0.0 && s.t_final / s.rk4_step > s.max_steps) {
    throw std::invalid_argument("--rk4-step " + core::format_value(s.rk4_step) +
                                " with --t-final " + core::format_value(s.t_final) + ": " +
                                core::format_value(std::ceil(s.t_final / s.rk4_step)) +
                                " RK4 steps, beyond the limit of " +
                                core::format_value(s.max_steps) +
                                " (--max-steps N lifts it; core::kMaxRunSteps, docs/cli.md)");
  }
  if (!(s.brake_decel > 0.0 && s.brake_decel <= 20.0)) {
    throw std::invalid_argument("--brake-decel " + core::format_value(s.brake_decel) +
                                ": expected 0 < a_b <= 20 m/s^2");
  }
  if (!(s.prewarp >= 0.0) || !std::isfinite(s.prewarp)) {
    throw std::invalid_argument("--prewarp " + core::format_value(s.prewarp) +
                                ": expected a finite frequency >= 0 rad/s (0: none)");
  }
}

void validate_names(const Scenario& s) {
  if (s.realization != "sampled" && s.realization != "continuous") {
    throw std::invalid_argument("--realization '" + s.realization +
                                "': expected sampled or continuous");
  }
  if (s.solver != "auto" && s.solver != "exponential" &&
      !core::is_name(sim::kIntegratorMethodNames, s.solver)) {
    throw std::invalid_argument("--solver '" + s.solver + "': expected auto, exponential, " +
                                core::joined_names(sim::kIntegratorMethodNames));
  }
  if (s.solver == "exponential" && s.realization != "sampled") {
    throw std::invalid_argument(
        "--solver exponential: the exponential step runs in the sampled realization only "
        "(--realization " +
        s.realization + ")");
  }
  if (s.loop != "auto" && s.loop != "cascade" && s.loop != "single") {
    throw std::invalid_argument("--loop '" + s.loop + "': expected auto, cascade or single");
  }
  if (s.anti_windup != "auto") {
    try {
      (void)control::parse_lti_anti_windup(s.anti_windup);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--anti-windup '" + s.anti_windup +
                                  "': expected auto, none, hanus or clamping");
    }
  }
  try {
    (void)lti::parse_c2d_method(s.discretization);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--discretization '" + s.discretization + "': " + e.what());
  }
  if (s.prewarp > 0.0 && s.discretization != "tustin") {
    throw std::invalid_argument("--prewarp " + core::format_value(s.prewarp) +
                                ": a prewarp frequency needs --discretization tustin, not " +
                                s.discretization);
  }
  if (s.prewarp > 0.0 && s.prewarp >= std::numbers::pi / s.sample_period) {
    throw std::invalid_argument("--prewarp " + core::format_value(s.prewarp) +
                                ": must lie below the Nyquist frequency pi/h = " +
                                core::format_value(std::numbers::pi / s.sample_period) + " rad/s");
  }
}

[[noreturn]] void throw_type_error(const std::string& where, const std::string& key,
                                   const char* expected) {
  std::string message = where;
  message += ": '";
  message += key;
  message += "' must be ";
  message += expected;
  throw std::invalid_argument(message);
}

}  // namespace

sim::IntegratorOptions scenario_integrator(const Scenario& s) {
  const bool continuous = s.realization == "continuous";
  sim::IntegratorOptions o =
      continuous ? sim::continuous_loop_integrator() : sim::sampled_loop_integrator();
  // exponential: its fallback is the sampled loop's own default (bs32 at rtol 1e-3).
  if (s.solver != "auto" && s.solver != "exponential") {
    const sim::IntegratorMethod method = sim::integrator_method_from_string(s.solver);
    if (method != o.method) {
      o.method = method;
      o.erk.rtol = 1e-6;  // any other solver than the realization's own default
    }
  }
  o.cvode.rtol = o.erk.rtol;
  if (s.rtol > 0.0) o.cvode.rtol = o.erk.rtol = s.rtol;
  return o;
}

const std::vector<std::string_view>& scenario_keys() {
  static const std::vector<std::string_view> kKeys = {
      "controller",  "loop",           "reference-model", "switching",   "boundary-layer",
      "fuzzy-rules", "discretization", "prewarp",         "anti-windup", "params",
      "grade",       "profile",        "start",           "engine-map",  "brake",
      "brake-decel", "solver",         "realization",     "rtol",        "sample-period",
      "t-final",     "rk4-step",       "max-steps"};
  return kKeys;
}

std::vector<std::string> apply_scenario_toml(Scenario& s, std::string_view toml_text,
                                             std::string_view source,
                                             const std::set<std::string>& given) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "--config " << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
  std::vector<std::string> others;
  const std::string where = "--config " + std::string(source);
  std::map<std::string, std::string> spelled;  // each key as the document spells it
  for (const auto& entry : doc) {
    const std::string raw(entry.first.str());
    std::string key = raw;
    for (char& c : key) c = c == '_' ? '-' : c;
    if (const auto [at, inserted] = spelled.emplace(key, raw); !inserted) {
      throw std::invalid_argument(where + ": '" + core::excerpt(at->second) + "' and '" +
                                  core::excerpt(raw) + "' are the same key; give it once");
    }
    const toml::node& node = entry.second;
    bool known = false;
    for (std::string_view k : scenario_keys()) known = known || k == key;
    if (!known) {
      others.push_back(key);
      continue;
    }
    if (given.contains(key)) continue;  // the command line wins
    auto text = [&]() {
      const std::optional<std::string> v = node.value<std::string>();
      if (!v) throw_type_error(where, raw, "a string");
      return *v;
    };
    auto number = [&]() {
      const std::optional<double> v = node.value<double>();
      if (!node.is_number() || !v) {
        throw_type_error(where, raw, "a number");
      }
      return *v;
    };
    if (key == "controller")
      s.controller = text();
    else if (key == "loop")
      s.loop = text();
    else if (key == "reference-model")
      s.reference_model = text();
    else if (key == "switching")
      s.switching = text();
    else if (key == "boundary-layer")
      s.boundary_layer = number();
    else if (key == "fuzzy-rules")
      s.fuzzy_rules = text();
    else if (key == "discretization")
      s.discretization = text();
    else if (key == "prewarp")
      s.prewarp = number();
    else if (key == "anti-windup")
      s.anti_windup = text();
    else if (key == "params")
      s.params = text();
    else if (key == "grade")
      s.grade = text();
    else if (key == "profile")
      s.profile = text();
    else if (key == "start")
      s.start = text();
    else if (key == "engine-map")
      s.engine_map = text();
    else if (key == "brake")
      s.brake = text();
    else if (key == "brake-decel")
      s.brake_decel = number();
    else if (key == "solver")
      s.solver = text();
    else if (key == "realization")
      s.realization = text();
    else if (key == "rtol")
      s.rtol = number();
    else if (key == "sample-period")
      s.sample_period = number();
    else if (key == "t-final")
      s.t_final = number();
    else if (key == "rk4-step")
      s.rk4_step = number();
    else if (key == "max-steps")
      s.max_steps = number();
  }
  return others;
}

std::string scenario_toml(const Scenario& s) {
  toml::table t;
  t.insert("controller", s.controller);
  t.insert("loop", s.loop);
  t.insert("reference-model", s.reference_model);
  t.insert("switching", s.switching);
  t.insert("boundary-layer", s.boundary_layer);
  t.insert("fuzzy-rules", s.fuzzy_rules);
  t.insert("discretization", s.discretization);
  t.insert("prewarp", s.prewarp);
  t.insert("anti-windup", s.anti_windup);
  t.insert("params", s.params);
  t.insert("grade", s.grade);
  t.insert("profile", s.profile);
  t.insert("start", s.start);
  t.insert("engine-map", s.engine_map);
  t.insert("brake", s.brake);
  t.insert("brake-decel", s.brake_decel);
  t.insert("solver", s.solver);
  t.insert("realization", s.realization);
  t.insert("rtol", s.rtol);
  t.insert("sample-period", s.sample_period);
  t.insert("t-final", s.t_final);
  t.insert("rk4-step", s.rk4_step);
  t.insert("max-steps", s.max_steps);
  std::ostringstream os;
  os << t;
  return os.str();
}

sim::GradeProfile grade_from_spec(std::string_view spec, double duration) {
  if (spec == "none") return sim::GradeProfile::none();
  if (spec.starts_with("const:")) {
    const double deg = parse_number(spec.substr(6), "--grade const:DEG");
    if (!(std::abs(deg) < 90.0)) {
      throw std::invalid_argument("--grade '" + core::excerpt(spec) +
                                  "': a grade must lie strictly between -90 and 90 degrees");
    }
    return sim::GradeProfile::constant_deg(deg);
  }
  if (spec.starts_with("random:")) {
    const std::optional<std::uint64_t> seed = unsigned_number(spec.substr(7));
    if (!seed) {
      throw std::invalid_argument("--grade '" + core::excerpt(spec) +
                                  "': expected random:SEED with SEED a non-negative integer");
    }
    sim::RandomGradeOptions o;
    o.duration_s = duration;
    return sim::GradeProfile::random(*seed, o);
  }
  if (!path_exists(spec)) {
    throw std::invalid_argument("--grade '" + core::excerpt(spec) +
                                "': expected none, const:DEG, random:SEED or a CSV file");
  }
  return sim::read_grade_csv(std::string(spec));
}

std::optional<sim::DriveCycle> drive_cycle_of_profile(std::string_view spec) {
  constexpr std::string_view kPrefix = "cycle:";
  if (!spec.starts_with(kPrefix)) return std::nullopt;
  try {
    return sim::parse_drive_cycle(spec.substr(kPrefix.size()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--profile '" + core::excerpt(spec) + "': " + e.what());
  }
}

sim::ReferenceProfile profile_from_spec(std::string_view spec) {
  if (spec == "paper") return sim::paper_drive_profile();
  if (spec == "throttle-sine") return sim::throttle_sine_reference();
  if (const std::optional<sim::DriveCycle> cycle = drive_cycle_of_profile(spec)) {
    return sim::drive_cycle(*cycle);
  }
  if (!path_exists(spec)) {
    throw std::invalid_argument(
        "--profile '" + core::excerpt(spec) + "': expected paper, throttle-sine, cycle:NAME (" +
        core::joined_names(sim::kDriveCycleNames) + ") or a CSV file (t,v_ref)");
  }
  return sim::read_speed_profile_csv(std::string(spec));
}

PreparedScenario::PreparedScenario(const Scenario& scenario)
    : PreparedScenario(scenario, parse_controller_spec(scenario.controller, "--controller")) {}

PreparedScenario::PreparedScenario(Scenario scenario, ControllerSpec controller)
    : PreparedScenario(std::move(scenario), std::move(controller), ScenarioOverrides{}) {}

PreparedScenario::PreparedScenario(Scenario scenario, ControllerSpec controller,
                                   ScenarioOverrides overrides)
    : scenario_(std::move(scenario)),
      spec_(std::move(controller)),
      profile_(sim::paper_drive_profile()),
      grade_(sim::GradeProfile::none()) {
  const Scenario& s = scenario_;
  // A drive cycle runs whole unless a length was asked for, and from rest unless a start was
  // (Scenario::t_final, Scenario::start): both are resolved here, so that scenario() and
  // everything written from it hold the values the run used.
  const std::optional<sim::DriveCycle> cycle = drive_cycle_of_profile(s.profile);
  if (cycle && s.t_final == Scenario{}.t_final) {
    scenario_.t_final = sim::cycle_info(*cycle).duration_s;
  }
  if (s.start == "auto") {
    const bool at_rest = cycle && sim::drive_cycle(*cycle).value(0.0) == 0.0;
    scenario_.start =
        std::string(sim::to_string(at_rest ? sim::StartMode::kStanding : sim::StartMode::kSteady));
  }
  if (s.brake == "auto") {
    scenario_.brake = cycle && s.realization == "sampled" ? "friction" : "none";
  }
  validate_numbers(s);
  validate_names(s);
  if (s.brake != "none" && s.brake != "friction") {
    throw std::invalid_argument("--brake '" + s.brake + "': expected auto, none or friction");
  }
  const bool brake = s.brake == "friction";
  if (brake && s.realization != "sampled") {
    throw std::invalid_argument(
        "--brake friction: the brake runs in the sampled realization only (--realization " +
        s.realization + ")");
  }
  const bool lti_law = spec_.family == ControllerFamily::kLti;
  const bool throttle_only = s.profile == "throttle-sine";
  if (throttle_only) {
    topology_ = sim::LoopTopology::kThrottleOnly;
  } else if (s.loop == "auto") {
    topology_ = lti_law ? sim::LoopTopology::kSingle : sim::LoopTopology::kCascade;
  } else {
    topology_ = s.loop == "single" ? sim::LoopTopology::kSingle : sim::LoopTopology::kCascade;
  }
  if (topology_ == sim::LoopTopology::kSingle &&
      (spec_.family == ControllerFamily::kStfPid || spec_.family == ControllerFamily::kSmMras)) {
    throw std::invalid_argument("--loop single: the " + s.controller +
                                " law outputs a throttle-angle reference; it runs in the cascade");
  }
  if (s.realization == "continuous" &&
      (spec_.family == ControllerFamily::kStfPid || spec_.family == ControllerFamily::kSmMras)) {
    throw std::invalid_argument(
        "--realization continuous: only the pid and LTI controllers have a continuous-time "
        "realization; " +
        s.controller + " runs sampled");
  }
  if (!lti_law && (s.anti_windup != "auto" || s.discretization != "tustin" || s.prewarp > 0.0)) {
    throw std::invalid_argument(
        "--anti-windup/--discretization/--prewarp apply to LTI controllers only; " + s.controller +
        " has its own (see its assumptions)");
  }
  parameters_ = plant::parameters_from_spec(s.params);
  model_options_.vehicle.engine_map = plant::engine_map_from_string(s.engine_map);
  if (!core::is_name(sim::kStartModeNames, s.start)) {
    throw std::invalid_argument("--start '" + s.start + "': expected auto, " +
                                core::joined_names(sim::kStartModeNames));
  }
  const sim::StartMode start = sim::start_mode_from_string(s.start);
  profile_ = overrides.profile ? std::move(*overrides.profile) : profile_from_spec(s.profile);
  grade_ = overrides.grade ? std::move(*overrides.grade) : grade_from_spec(s.grade, s.t_final);
  if (overrides.log_every && *overrides.log_every < 1) {
    throw std::invalid_argument("log_every " + std::to_string(*overrides.log_every) +
                                ": expected >= 1");
  }

  // The controllers are designed on the nominal model and applied unchanged to the plant
  // under test (lower/upper/sampled parameters): the robustness experiment of Table 4.
  control::PiTuningSpec pi_spec;
  pi_spec.sample_period = s.sample_period;
  if (topology_ != sim::LoopTopology::kSingle) {
    pi_ = control::tune_throttle_pi(plant::nominal_parameters(), pi_spec);
    if (pi_->status != control::TuningStatus::kOk) {
      throw NumericalSetupError("inner PI: " + pi_->message);
    }
    throttle_ = std::make_unique<control::PidController>(control::pi_parameters(*pi_));
  }
  // The speed law's output: θ_ref in [0, π/2] in the cascade (from −π/2 with the brake, whose
  // demand is θ_ref below 0), e_a in ±U_B in the single loop.
  const sim::BrakeOptions brake_options{};
  const bool brake_demand = brake && topology_ == sim::LoopTopology::kCascade;
  const double out_lo = topology_ == sim::LoopTopology::kSingle ? -pi_spec.supply_voltage
                        : brake_demand                          ? -brake_options.demand_span
                                                                : 0.0;
  const double out_hi =
      topology_ == sim::LoopTopology::kSingle ? pi_spec.supply_voltage : std::numbers::pi / 2.0;
  const std::string out_text =
      topology_ == sim::LoopTopology::kSingle
          ? "e_a limited to +-" + core::format_number(pi_spec.supply_voltage) + " V (the supply)"
          : (brake_demand ? "theta_ref limited to [-pi/2, pi/2] (below 0: the brake's demand)"
                          : "theta_ref limited to [0, pi/2]");
  if (topology_ != sim::LoopTopology::kThrottleOnly) {
    switch (spec_.family) {
      case ControllerFamily::kPid: {
        control::PidParameters p = control::paper_pid_parameters(s.sample_period);
        p.u_min = out_lo;
        p.u_max = out_hi;
        speed_ = std::make_unique<control::PidController>(p);
        controller_assumptions_ = {{"law", "outer PID Kp 9, Ki 0.1, Kd 0.3 (paper), " + out_text +
                                               ", derivative filter N = 10, clamping anti-windup"}};
        break;
      }
      case ControllerFamily::kStfPid: {
        control::FuzzyPidOptions fo;
        if (spec_.fuzzy_pid) {
          fo = *spec_.fuzzy_pid;
          fo.pid.sample_period = s.sample_period;
        } else {
          fo.rules_file = s.fuzzy_rules;
          fo.pid = control::fuzzy_pid_base_parameters(s.sample_period);
        }
        fo.pid.u_min = out_lo;
        speed_ = std::make_unique<control::FuzzyPidController>(fo);
        controller_assumptions_ = {
            {"law",
             "self-tuning fuzzy PID: Kp, Ki, Kd = 0.1 + 9.9 K' (eq 33), K' from Table 2's 25 "
             "rules (the same table for each output), Mamdani min/max, centroid"},
            {"rules_file", fo.rules_file.empty() ? std::string(control::kDefaultFuzzyRulesName)
                                                 : fo.rules_file.string()},
            {"error_scale_per_m_s", fo.error_scale},
            {"error_rate_scale_s2_per_m", fo.error_rate_scale},
            {"error_rate_filter_s", fo.error_rate_filter_time_constant},
            {"surface", std::string(control::to_string(fo.evaluation)) +
                            " (precomputed 101x101 grid, bilinear; see docs/fuzzy_pid.md)"}};
        break;
      }
      case ControllerFamily::kSmMras: {
        control::SmMrasOptions mo;
        if (spec_.sm_mras) {
          mo = *spec_.sm_mras;
          mo.sample_period = s.sample_period;
        } else {
          mo = control::paper_sm_mras_options(s.reference_model, s.sample_period);
          mo.switching = control::parse_switching_function(s.switching);
          if (mo.switching == control::SwitchingFunction::kSaturation)
            mo.boundary_layer = s.boundary_layer;
        }
        mo.u_min = out_lo;
        speed_ = std::make_unique<control::SmMrasController>(mo);
        controller_assumptions_ = {
            {"law",
             "sliding-mode MRAS (eqs 34-51): u = u_eq + M sw(s), s = y_e + k int y_e, "
             "f2 by its numerical value k1 of eq (28); output theta_ref in " +
                 std::string(brake_demand ? "[-pi/2, pi/2] (below 0: the brake's demand)"
                                          : "[0, pi/2]")},
            {"reference_model", spec_.sm_mras ? mo.reference_model.name : s.reference_model},
            {"k", mo.k},
            {"M", mo.hitting_gain},
            {"switching",
             spec_.sm_mras ? std::string(control::to_string(mo.switching)) : s.switching},
            {"metrics",
             "IAAE/ISAE of y_m - y: exact integrals of the per-sample linear interpolant"}};
        if (mo.switching == control::SwitchingFunction::kSaturation)
          controller_assumptions_.push_back({"boundary_layer", mo.boundary_layer});
        break;
      }
      case ControllerFamily::kLti: {
        control::LtiControllerParameters p;
        p.law = *spec_.law;
        p.sample_period = s.sample_period;
        p.discretization.method = lti::parse_c2d_method(s.discretization);
        p.discretization.prewarp_rad_s = s.prewarp;
        p.u_min = out_lo;
        p.u_max = out_hi;
        p.name = s.controller;
        const double d = p.law.d()(0, 0);
        std::string aw = s.anti_windup;
        if (aw == "auto") {
          if (p.law.nstates() == 0) {
            aw = "none";
          } else {
            // Hanus when it is defined (D != 0 and a minimum-phase controller), else clamping.
            control::LtiControllerParameters trial = p;
            trial.anti_windup = control::LtiAntiWindup::kHanus;
            bool hanus_ok = d != 0.0;
            if (hanus_ok) {
              try {
                control::validate(trial);
              } catch (const std::invalid_argument&) {
                hanus_ok = false;
              }
            }
            aw = hanus_ok ? "hanus" : "clamping";
          }
        }
        p.anti_windup = control::parse_lti_anti_windup(aw);
        try {
          speed_ = std::make_unique<control::LtiController>(p);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument("--controller '" + s.controller + "': " + e.what());
        }
        const auto& discrete = static_cast<const control::LtiController&>(*speed_).discrete();
        controller_assumptions_ = {
            {"law", "LTI controller from the speed error: " + spec_.source + ", order " +
                        std::to_string(p.law.nstates()) + ", " + out_text +
                        "; bumpless start: x = 0 and a bias so that the first output is the "
                        "start's value (it acts on deviations from the trim)"},
            {"anti_windup", aw + (s.anti_windup == "auto" ? " (auto)" : "")},
            {"dcgain", p.law.dcgain()(0, 0)},
            {"realization",
             s.realization == "sampled"
                 ? "discretized in state space by " + s.discretization +
                       (s.prewarp > 0.0
                            ? " prewarped at " + core::format_number(s.prewarp) + " rad/s"
                            : std::string()) +
                       " at h = " + core::format_number(s.sample_period) +
                       " s (balanced realization; discrete dcgain " +
                       core::format_number(discrete.dcgain()(0, 0)) + ")"
                 : "continuous state space, integrated with the plant"}};
        break;
      }
    }
  }
  switch (topology_) {
    case sim::LoopTopology::kCascade:
      loop_description_ =
          "cascade (Fig. 3): the controller maps the speed error to theta_ref, the inner PI "
          "maps theta_ref - theta to e_a";
      break;
    case sim::LoopTopology::kSingle:
      loop_description_ =
          "single (Table 7): the controller maps the speed error straight to the armature "
          "voltage, acting on deviations from the starting trim: e_a = e_a* + u, saturated at "
          "the supply voltage; no theta_ref (nan in the trajectory)";
      break;
    case sim::LoopTopology::kThrottleOnly:
      loop_description_ = "throttle only (Fig. 7): the inner PI tracks the throttle profile";
      break;
  }

  loop_.sample_period = s.sample_period;
  loop_.t_final = s.t_final;
  loop_.start = start;
  loop_.integrator = scenario_integrator(s);
  // The exponential step (Scenario::solver): sampled, a speed loop and a constant grade, the
  // conditions under which simulate_loop takes it.
  const bool exponential_fits = s.realization == "sampled" &&
                                topology_ != sim::LoopTopology::kThrottleOnly &&
                                grade_.knots().size() == 1;
  if (s.solver == "exponential" && !exponential_fits) {
    throw std::invalid_argument(
        "--solver exponential: the exponential step needs a speed loop on a constant grade (" +
        std::string(topology_ == sim::LoopTopology::kThrottleOnly ? "the profile is " + s.profile
                                                                  : "--grade " + s.grade) +
        "); use --solver auto or bs32");
  }
  loop_.exponential_plant =
      exponential_fits && (s.solver == "exponential" || (s.solver == "auto" && cycle));
  loop_.brake = brake_options;
  loop_.brake.enabled = brake;
  loop_.brake.max_deceleration = s.brake_decel;
  // RK4 at the sample period is inaccurate for Table 1's lower column (its throttle stop
  // contact mode is near 1270 rad/s): a quarter period keeps IAE within ~0.1 % of CVODE.
  loop_.integrator.rk4.step = s.rk4_step > 0.0 ? s.rk4_step : s.sample_period / 4.0;
  loop_.log_every = overrides.log_every
                        ? *overrides.log_every
                        : std::max(1, static_cast<int>(std::lround(0.01 / s.sample_period)));
}

ScenarioRun PreparedScenario::run() const { return run(parameters_); }

ScenarioRun PreparedScenario::run_with(const sim::LoopLaws& laws,
                                       const SampleObserver& observer) const {
  if (scenario_.realization != "sampled") {
    throw std::invalid_argument("run_with: the laws run sampled; this scenario's realization is " +
                                scenario_.realization);
  }
  if (sim::topology_of(laws.speed, laws.throttle) != topology_) {
    throw std::invalid_argument(
        "run_with: the laws form a " +
        std::string(sim::to_string(sim::topology_of(laws.speed, laws.throttle))) +
        " loop; this scenario's is " + std::string(sim::to_string(topology_)));
  }
  const plant::HevModel model(parameters_, model_options_);
  sim::ClosedLoopOptions options = loop_;
  options.on_sample = observer;
  ScenarioRun run;
  run.result = sim::simulate_loop(model, laws, profile_, grade_, options);
  return run;
}

ScenarioRun PreparedScenario::run(const plant::Parameters& parameters,
                                  const sim::GradeProfile* grade,
                                  const SampleObserver& observer) const {
  const plant::HevModel model(parameters, model_options_);
  const std::unique_ptr<control::Controller> speed = speed_ ? speed_->clone() : nullptr;
  const std::unique_ptr<control::Controller> throttle = throttle_ ? throttle_->clone() : nullptr;
  const sim::GradeProfile& g = grade != nullptr ? *grade : grade_;
  ScenarioRun run;
  if (scenario_.realization == "continuous") {
    if (observer) {
      throw std::invalid_argument(
          "PreparedScenario::run: an observer needs the sampled realization (continuous has no "
          "samples)");
    }
    run.result =
        sim::simulate_loop_continuous(model, speed.get(), throttle.get(), profile_, g, loop_);
    return run;
  }
  sim::ClosedLoopOptions options = loop_;
  control::AdaptationErrorIntegrals adaptation;
  const bool mras = spec_.family == ControllerFamily::kSmMras;
  if (mras) {
    options.on_sample = [&adaptation, &observer](double t, std::span<const double> x,
                                                 const control::Controller* c) {
      // Null while the standstill hold keeps the law idle: at rest, y_m = y = 0.
      adaptation.add(t, c != nullptr ? c->diagnostics().adaptation_error : 0.0);
      if (observer) observer(t, x, c);
    };
  } else {
    options.on_sample = observer;
  }
  run.result =
      sim::simulate_loop(model, sim::LoopLaws{speed.get(), throttle.get()}, profile_, g, options);
  if (mras) {
    run.iaae = adaptation.iaae();
    run.isae = adaptation.isae();
  }
  return run;
}

}  // namespace hevctl::study
