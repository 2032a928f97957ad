// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/scenario_fields.h"

#include <cmath>
#include <numbers>

#include "hevctl/core/format.h"
#include "hevctl/study/options_toml.h"

namespace hevctl::study {

namespace {

using core::format_value;
using core::OptionError;

std::string expected_rtol(double) {
  return "expected " + format_value(core::kMinRtol) +
         " <= rtol < 1 (or 0: the solver's default); below 1e-13, about 500 ulps of a double, "
         "the integrators' error estimate is round-off and cannot be honoured";
}

core::FieldTable<Scenario> make_fields() {
  using S = Scenario;
  std::vector<core::Field<S>> f;
  f.push_back(core::text_field<S>(
      "controller",
      "pid | stf-pid | sm-mras | gain:K | paper:NAME | a transfer function | FILE.json",
      "pid | stf-pid | sm-mras | gain:K | paper:NAME (e.g. paper:C_hinf, paper:C_hinf_r2) | a "
      "transfer function | FILE.json from hinf/reduce --out",
      [](S& s, std::string_view text) {
        try {
          s.controller = parse_controller_spec(text);
        } catch (const std::invalid_argument& e) {
          throw OptionError("controller", e.what(), OptionError::Verbatim{});
        }
      },
      [](const S& s) { return s.controller.text; }));
  f.push_back(core::optional_name_field<S>(
      "loop", &S::loop, kLoopChoiceNames, "auto",
      "auto | cascade (controller -> theta_ref -> inner PI -> e_a) | single (controller -> e_a, "
      "Table 7's loop); auto: cascade for pid/stf-pid/sm-mras, single for LTI controllers",
      "expected auto, cascade or single"));
  f.push_back(core::name_field<S>("reference-model", &S::reference_model,
                                  kReferenceModelChoiceNames, "sm-mras: rm1|rm2 (Table 3)",
                                  "expected rm1 or rm2 (Table 3)"));
  f.push_back(core::name_field<S>("switching", &S::switching, control::kSwitchingFunctionNames,
                                  "sm-mras: sign (paper) | sat (boundary layer)"));
  f.push_back(core::number_field<S>("boundary-layer", &S::boundary_layer, "", ">= 0",
                                    "sm-mras with sat: layer width phi"));
  f.push_back(core::text_field<S>(
      "fuzzy-rules", "an FLL or FIS file",
      "stf-pid: FLL or FIS rule base (default "
      "data/fuzzy/stf_pid.fll)",
      [](S& s, std::string_view text) { s.fuzzy_rules = std::filesystem::path(std::string(text)); },
      [](const S& s) { return s.fuzzy_rules.string(); }));
  f.push_back(core::name_field<S>(
      "discretization", &S::discretization, lti::kC2dMethodNames,
      "LTI controllers, sampled: zoh | foh | tustin | matched | backward-euler"));
  f.push_back(core::number_field<S>(
      "prewarp", &S::prewarp, "rad/s", ">= 0, below pi/h",
      "LTI controllers, tustin: prewarp frequency, rad/s (0: none)", [](double x) {
        return x >= 0.0 && std::isfinite(x)
                   ? std::string()
                   : std::string("expected a finite frequency >= 0 rad/s (0: none)");
      }));
  f.push_back(core::optional_name_field<S>(
      "anti-windup", &S::anti_windup, control::kLtiAntiWindupNames, "auto",
      "LTI controllers: auto | none | hanus | clamping (auto: hanus if D != 0 and minimum "
      "phase, else clamping)",
      "expected auto, none, hanus or clamping"));
  f.push_back(core::text_field<S>(
      "params", "nominal | lower | upper | sample:SEED | FILE.toml",
      "nominal|lower|upper|sample:SEED|FILE.toml",
      [](S& s, std::string_view text) {
        try {
          s.params = parse_parameter_choice(text);
        } catch (const OptionError&) {
          throw;
        } catch (const std::invalid_argument& e) {
          throw OptionError("params", e.what(), OptionError::Verbatim{});
        }
      },
      [](const S& s) { return s.params.text(); }));
  f.push_back(core::text_field<S>(
      "grade", "none | const:DEG | random:SEED | FILE.csv", "none|const:DEG|random:SEED|FILE.csv",
      [](S& s, std::string_view text) { s.grade = parse_grade(text); },
      [](const S& s) { return s.grade.text(); }));
  f.push_back(core::text_field<S>(
      "profile", "paper | throttle-sine | cycle:NAME | FILE.csv",
      "paper | throttle-sine | cycle:NAME (a drive cycle: nedc, ftp75, udds, hwfet, us06, "
      "wltc3b; `hevctl cycles` lists them) | FILE.csv (t,v_ref)",
      [](S& s, std::string_view text) { s.profile = parse_profile(text); },
      [](const S& s) { return s.profile.text(); }));
  f.push_back(core::optional_name_field<S>(
      "start", &S::start, sim::kStartModeNames, "auto",
      "auto | steady (in trim at r(0)) | standing (at rest); auto: standing for a drive cycle, "
      "steady otherwise"));
  f.push_back(core::name_field<S>("engine-map", &S::engine_map, plant::kEngineMapNames,
                                  "as-written|idle-as-braking|regenerative"));
  f.push_back(core::optional_name_field<S>(
      "brake", &S::brake, kBrakeChoiceNames, "auto",
      "auto | none | friction (a friction brake commanded by theta_ref below 0, and a "
      "standstill hold; sampled only); auto: friction for a drive cycle, none otherwise",
      "expected auto, none or friction"));
  f.push_back(core::number_field<S>("brake-decel", &S::brake_decel, "m/s^2", "(0, 20]",
                                    "the friction brake's full deceleration, m/s^2", [](double x) {
                                      return x > 0.0 && x <= 20.0
                                                 ? std::string()
                                                 : std::string("expected 0 < a_b <= 20 m/s^2");
                                    }));
  f.push_back(core::optional_name_field<S>(
      "solver", &S::solver, kSolverChoiceNames, "auto",
      "auto (exponential for a drive cycle where it applies, else bs32 sampled; dopri5 "
      "continuous) | exponential (the plant's exponential Adams step a sample, sampled, a speed "
      "loop on a constant grade; bs32 for the samples it declines) | dopri5 (Dormand-Prince "
      "5(4)) | bs32 (Bogacki-Shampine 3(2)) | cvode (BDF, for stiff cases) | rk4 (fixed step)"));
  f.push_back(core::name_field<S>(
      "realization", &S::realization, kRealizationNames,
      "sampled (controllers at the sample period, ZOH) | continuous (PID/LTI laws as ODE "
      "states)",
      "expected sampled or continuous"));
  f.push_back(core::number_field<S>(
      "rtol", &S::rtol, "", "0 or [1e-13, 1)",
      "relative tolerance of dopri5, bs32 and cvode, >= 1e-13 (default: 1e-3 for bs32 sampled, "
      "1e-7 for dopri5 continuous, 1e-6 for any other solver and realization)",
      [](double x) {
        return x == 0.0 || (x >= core::kMinRtol && x < 1.0) ? std::string() : expected_rtol(x);
      }));
  f.push_back(core::number_field<S>(
      "sample-period", &S::sample_period, "s", "(0, 0.1]", "controller period, s", [](double x) {
        return x > 0.0 && x <= 0.1 ? std::string() : std::string("expected 0 < h <= 0.1 s");
      }));
  f.push_back(core::number_field<S>(
      "t-final", &S::t_final, "s", "(0, 1e5]",
      "run length, s; with --profile cycle:NAME the default means the cycle's duration",
      [](double x) {
        return x > 0.0 && x <= 1e5 ? std::string() : std::string("expected 0 < t_final <= 1e5 s");
      }));
  f.push_back(core::number_field<S>("rk4-step", &S::rk4_step, "s", "[0, sample-period]",
                                    "RK4 step, s (default: a quarter of the sample period)"));
  f.push_back(core::number_field<S>(
      "max-steps", &S::max_steps, "", ">= 1",
      "the most samples (t-final / sample-period) and RK4 steps a run may take; a longer run "
      "is refused before it starts (docs/cli.md, Limits)",
      [](double x) {
        return x >= 1.0 && std::isfinite(x) ? std::string()
                                            : std::string("expected a finite number >= 1");
      }));
  return core::FieldTable<S>(std::move(f));
}

}  // namespace

const core::FieldTable<Scenario>& scenario_fields() {
  static const core::FieldTable<Scenario> kFields = make_fields();
  return kFields;
}

std::vector<std::string_view> scenario_keys() {
  std::vector<std::string_view> keys;
  for (const auto& f : scenario_fields().fields()) keys.push_back(f.key);
  return keys;
}

void validate(const Scenario& s) {
  const core::FieldTable<Scenario>& table = scenario_fields();
  // The order of the checks is the order errors were reported in before the table: the
  // numbers first.
  table.at("rtol").check(s);
  table.at("sample-period").check(s);
  table.at("t-final").check(s);
  if (!(s.rk4_step >= 0.0 && s.rk4_step <= s.sample_period)) {
    throw OptionError("rk4-step", format_value(s.rk4_step) +
                                      ": expected 0 <= h <= the sample period " +
                                      format_value(s.sample_period) + " s (0: a quarter of it)");
  }
  // Bounded before it starts (core/limits.h): the samples and the RK4 steps of the run.
  table.at("max-steps").check(s);
  const double samples = s.t_final / s.sample_period;
  if (samples > s.max_steps) {
    throw OptionError("sample-period",
                      format_value(s.sample_period) + " with {t-final} " + format_value(s.t_final) +
                          ": " + format_value(std::ceil(samples)) +
                          " samples, beyond the limit of " + format_value(s.max_steps) +
                          " ({max-steps} N lifts it; core::kMaxRunSteps, docs/cli.md)");
  }
  if (s.solver == SolverChoice::kRk4 && s.rk4_step > 0.0 && s.t_final / s.rk4_step > s.max_steps) {
    throw OptionError(
        "rk4-step", format_value(s.rk4_step) + " with {t-final} " + format_value(s.t_final) + ": " +
                        format_value(std::ceil(s.t_final / s.rk4_step)) +
                        " RK4 steps, beyond the limit of " + format_value(s.max_steps) +
                        " ({max-steps} N lifts it; core::kMaxRunSteps, docs/cli.md)");
  }
  table.at("brake-decel").check(s);
  table.at("prewarp").check(s);
  const std::string_view realization = core::name_of(kRealizationNames, s.realization);
  if (s.solver == SolverChoice::kExponential && s.realization != Realization::kSampled) {
    throw OptionError("solver",
                      "exponential: the exponential step runs in the sampled realization only "
                      "({realization} " +
                          std::string(realization) + ")");
  }
  if (s.prewarp > 0.0 && s.discretization != lti::C2dMethod::kTustin) {
    throw OptionError("prewarp", format_value(s.prewarp) +
                                     ": a prewarp frequency needs {discretization} tustin, not " +
                                     std::string(lti::to_string(s.discretization)));
  }
  if (s.prewarp > 0.0 && s.prewarp >= std::numbers::pi / s.sample_period) {
    throw OptionError("prewarp", format_value(s.prewarp) +
                                     ": must lie below the Nyquist frequency pi/h = " +
                                     format_value(std::numbers::pi / s.sample_period) + " rad/s");
  }
  if (s.brake == BrakeChoice::kFriction && s.realization != Realization::kSampled) {
    throw OptionError("brake",
                      "friction: the brake runs in the sampled realization only ({realization} " +
                          std::string(realization) + ")");
  }
}

sim::IntegratorOptions scenario_integrator(const Scenario& s) {
  const bool continuous = s.realization == Realization::kContinuous;
  sim::IntegratorOptions o =
      continuous ? sim::continuous_loop_integrator() : sim::sampled_loop_integrator();
  // exponential: its fallback is the sampled loop's own default (bs32 at rtol 1e-3).
  if (s.solver && *s.solver != SolverChoice::kExponential) {
    const sim::IntegratorMethod method =
        *s.solver == SolverChoice::kDopri5  ? sim::IntegratorMethod::kDopri5
        : *s.solver == SolverChoice::kBs32  ? sim::IntegratorMethod::kBs32
        : *s.solver == SolverChoice::kCvode ? sim::IntegratorMethod::kCvodeBdf
                                            : sim::IntegratorMethod::kRk4;
    if (method != o.method) {
      o.method = method;
      o.erk.rtol = 1e-6;  // any other solver than the realization's own default
    }
  }
  o.cvode.rtol = o.erk.rtol;
  if (s.rtol > 0.0) o.cvode.rtol = o.erk.rtol = s.rtol;
  return o;
}

std::vector<std::string> apply_scenario_toml(Scenario& scenario, std::string_view toml_text,
                                             std::string_view source,
                                             const std::set<std::string>& given) {
  return apply_toml(scenario_fields(), scenario, toml_text, source, given);
}

std::string scenario_toml(const Scenario& scenario) { return to_toml(scenario_fields(), scenario); }

}  // namespace hevctl::study
