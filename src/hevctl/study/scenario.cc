// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/scenario.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/lti_controller.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/plant/vehicle_model.h"

namespace hevctl::study {

namespace {

// The scenario with `controller` in place of its own, keeping the scenario's label for it
// where the spec has none.
Scenario with_controller(Scenario scenario, ControllerSpec controller) {
  if (controller.text.empty()) controller.text = scenario.controller.text;
  scenario.controller = std::move(controller);
  return scenario;
}

}  // namespace

PreparedScenario::PreparedScenario(const Scenario& scenario)
    : PreparedScenario(scenario, ScenarioOverrides{}) {}

PreparedScenario::PreparedScenario(Scenario scenario, ControllerSpec controller)
    : PreparedScenario(with_controller(std::move(scenario), std::move(controller)),
                       ScenarioOverrides{}) {}

PreparedScenario::PreparedScenario(Scenario scenario, ControllerSpec controller,
                                   ScenarioOverrides overrides)
    : PreparedScenario(with_controller(std::move(scenario), std::move(controller)),
                       std::move(overrides)) {}

PreparedScenario::PreparedScenario(Scenario scenario, ScenarioOverrides overrides)
    : scenario_(std::move(scenario)),
      profile_(sim::paper_drive_profile()),
      grade_(sim::GradeProfile::none()) {
  const Scenario& s = scenario_;
  const ControllerSpec& spec = s.controller;
  const std::string& label = spec.text;
  // A drive cycle runs whole unless a length was asked for, and from rest unless a start was
  // (Scenario::t_final, Scenario::start): both are resolved here, so that scenario() and
  // everything written from it hold the values the run used.
  const std::optional<sim::DriveCycle> cycle = s.profile.drive_cycle();
  if (cycle && s.t_final == Scenario{}.t_final) {
    scenario_.t_final = sim::cycle_info(*cycle).duration_s;
  }
  if (!s.start) {
    const bool at_rest = cycle && sim::drive_cycle(*cycle).value(0.0) == 0.0;
    scenario_.start = at_rest ? sim::StartMode::kStanding : sim::StartMode::kSteady;
  }
  if (!s.brake) {
    scenario_.brake = cycle && s.realization == Realization::kSampled ? BrakeChoice::kFriction
                                                                      : BrakeChoice::kNone;
  }
  validate(s);
  const bool brake = s.brake == BrakeChoice::kFriction;
  const bool lti_law = spec.family == ControllerFamily::kLti;
  const bool sampled_only =
      spec.family == ControllerFamily::kStfPid || spec.family == ControllerFamily::kSmMras;
  if (s.profile.kind == ProfileSpec::Kind::kThrottleSine) {
    topology_ = sim::LoopTopology::kThrottleOnly;
  } else if (!s.loop) {
    topology_ = lti_law ? sim::LoopTopology::kSingle : sim::LoopTopology::kCascade;
  } else {
    topology_ =
        *s.loop == LoopChoice::kSingle ? sim::LoopTopology::kSingle : sim::LoopTopology::kCascade;
  }
  if (topology_ == sim::LoopTopology::kSingle && sampled_only) {
    throw core::OptionError("loop", "single: the " + label +
                                        " law outputs a throttle-angle reference; it runs in the "
                                        "cascade");
  }
  if (s.realization == Realization::kContinuous && sampled_only) {
    throw core::OptionError("realization",
                            "continuous: only the pid and LTI controllers have a continuous-time "
                            "realization; " +
                                label + " runs sampled");
  }
  if (!lti_law &&
      (s.anti_windup || s.discretization != lti::C2dMethod::kTustin || s.prewarp > 0.0)) {
    throw core::OptionError("anti-windup",
                            "/{discretization}/{prewarp} apply to LTI controllers only; " + label +
                                " has its own (see its assumptions)");
  }
  parameters_ = s.params.values;
  model_options_.vehicle.engine_map = s.engine_map;
  const sim::StartMode start = *scenario_.start;
  profile_ = overrides.profile ? std::move(*overrides.profile) : s.profile.resolve();
  grade_ = overrides.grade ? std::move(*overrides.grade) : s.grade.resolve(s.t_final);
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
    switch (spec.family) {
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
        if (spec.fuzzy_pid) {
          fo = *spec.fuzzy_pid;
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
        if (spec.sm_mras) {
          mo = *spec.sm_mras;
          mo.sample_period = s.sample_period;
        } else {
          mo = control::paper_sm_mras_options(
              core::name_of(kReferenceModelChoiceNames, s.reference_model), s.sample_period);
          mo.switching = s.switching;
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
            {"reference_model", spec.sm_mras ? mo.reference_model.name
                                             : std::string(core::name_of(kReferenceModelChoiceNames,
                                                                         s.reference_model))},
            {"k", mo.k},
            {"M", mo.hitting_gain},
            {"switching", std::string(control::to_string(mo.switching))},
            {"metrics",
             "IAAE/ISAE of y_m - y: exact integrals of the per-sample linear interpolant"}};
        if (mo.switching == control::SwitchingFunction::kSaturation)
          controller_assumptions_.push_back({"boundary_layer", mo.boundary_layer});
        break;
      }
      case ControllerFamily::kLti: {
        control::LtiControllerParameters p;
        p.law = *spec.law;
        p.sample_period = s.sample_period;
        p.discretization.method = s.discretization;
        p.discretization.prewarp_rad_s = s.prewarp;
        p.u_min = out_lo;
        p.u_max = out_hi;
        p.name = label;
        const double d = p.law.d()(0, 0);
        control::LtiAntiWindup aw = control::LtiAntiWindup::kNone;
        if (s.anti_windup) {
          aw = *s.anti_windup;
        } else if (p.law.nstates() > 0) {
          {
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
            aw = hanus_ok ? control::LtiAntiWindup::kHanus : control::LtiAntiWindup::kClamping;
          }
        }
        p.anti_windup = aw;
        try {
          speed_ = std::make_unique<control::LtiController>(p);
        } catch (const std::invalid_argument& e) {
          throw core::OptionError("controller", "'" + core::excerpt(label) + "': " + e.what());
        }
        const auto& discrete = static_cast<const control::LtiController&>(*speed_).discrete();
        controller_assumptions_ = {
            {"law", "LTI controller from the speed error: " + spec.source + ", order " +
                        std::to_string(p.law.nstates()) + ", " + out_text +
                        "; bumpless start: x = 0 and a bias so that the first output is the "
                        "start's value (it acts on deviations from the trim)"},
            {"anti_windup", std::string(control::to_string(aw)) + (s.anti_windup ? "" : " (auto)")},
            {"dcgain", p.law.dcgain()(0, 0)},
            {"realization",
             s.realization == Realization::kSampled
                 ? "discretized in state space by " +
                       std::string(lti::to_string(s.discretization)) +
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

  loop_.realization = s.realization == Realization::kContinuous ? sim::LoopRealization::kContinuous
                                                                : sim::LoopRealization::kSampled;
  loop_.sample_period = s.sample_period;
  loop_.t_final = s.t_final;
  loop_.start = start;
  loop_.integrator = scenario_integrator(s);
  // The exponential step (Scenario::solver): sampled, a speed loop and a constant grade, the
  // conditions under which sim::simulate takes it.
  const bool exponential_fits = s.realization == Realization::kSampled &&
                                topology_ != sim::LoopTopology::kThrottleOnly &&
                                grade_.knots().size() == 1;
  if (s.solver == SolverChoice::kExponential && !exponential_fits) {
    throw core::OptionError(
        "solver",
        "exponential: the exponential step needs a speed loop on a constant grade (" +
            (topology_ == sim::LoopTopology::kThrottleOnly ? "the profile is " + s.profile.text()
                                                           : "{grade} " + s.grade.text()) +
            "); use {solver} auto or bs32");
  }
  loop_.exponential_plant =
      exponential_fits && (s.solver == SolverChoice::kExponential || (!s.solver && cycle));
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
  if (scenario_.realization != Realization::kSampled) {
    throw std::invalid_argument(
        "run_with: the laws run sampled; this scenario's realization is " +
        std::string(core::name_of(kRealizationNames, scenario_.realization)));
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
  run.result = sim::simulate(model, laws, profile_, grade_, options);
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
  if (scenario_.realization == Realization::kContinuous) {
    if (observer) {
      throw std::invalid_argument(
          "PreparedScenario::run: an observer needs the sampled realization (continuous has no "
          "samples)");
    }
    run.result =
        sim::simulate(model, sim::LoopLaws{speed.get(), throttle.get()}, profile_, g, loop_);
    return run;
  }
  sim::ClosedLoopOptions options = loop_;
  control::AdaptationErrorIntegrals adaptation;
  const bool mras = scenario_.controller.family == ControllerFamily::kSmMras;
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
      sim::simulate(model, sim::LoopLaws{speed.get(), throttle.get()}, profile_, g, options);
  if (mras) {
    run.iaae = adaptation.iaae();
    run.isae = adaptation.isae();
  }
  return run;
}

}  // namespace hevctl::study
