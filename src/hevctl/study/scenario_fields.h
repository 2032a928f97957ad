// SPDX-License-Identifier: GPL-3.0-or-later
// study::Scenario, the typed description of one nonlinear closed-loop run, and its field table:
// the one list of its options that drives `hevctl simulate`'s flags, the TOML of `--config`
// and of a campaign's shards, validation, Python's keyword arguments and docs/cli.md's table.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/control/lti_controller.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/vehicle_model.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/run_inputs.h"

namespace hevctl::study {

/// The loop a speed controller runs in (`--loop`; auto is std::nullopt: cascade for pid,
/// stf-pid and sm-mras, single for LTI controllers, the loop of Table 7 they were designed
/// for).
enum class LoopChoice { kCascade, kSingle };
inline constexpr core::NameTable<LoopChoice, 2> kLoopChoiceNames = {{
    {LoopChoice::kCascade, "cascade"},
    {LoopChoice::kSingle, "single"},
}};

/// How the controllers run (`--realization`).
enum class Realization {
  kSampled,     ///< at the sample period, ZOH to the plant
  kContinuous,  ///< the PID and LTI laws as ODE states integrated with the plant
};
inline constexpr core::NameTable<Realization, 2> kRealizationNames = {{
    {Realization::kSampled, "sampled"},
    {Realization::kContinuous, "continuous"},
}};

/// The integrator (`--solver`; auto is std::nullopt: exponential for a drive cycle where it
/// applies, else bs32 sampled; dopri5 continuous). kExponential: the plant's exponential Adams
/// step over each sample (sampled, a speed loop, a constant grade), bs32 at the same rtol for
/// the samples it declines.
enum class SolverChoice { kExponential, kDopri5, kBs32, kCvode, kRk4 };
inline constexpr core::NameTable<SolverChoice, 5> kSolverChoiceNames = {{
    {SolverChoice::kExponential, "exponential"},
    {SolverChoice::kDopri5, "dopri5"},
    {SolverChoice::kBs32, "bs32"},
    {SolverChoice::kCvode, "cvode"},
    {SolverChoice::kRk4, "rk4"},
}};

/// The friction brake and standstill hold of sim::BrakeOptions (`--brake`; auto is
/// std::nullopt: friction for a drive cycle in the sampled realization, none otherwise).
enum class BrakeChoice { kNone, kFriction };
inline constexpr core::NameTable<BrakeChoice, 2> kBrakeChoiceNames = {{
    {BrakeChoice::kNone, "none"},
    {BrakeChoice::kFriction, "friction"},
}};

/// The SM-MRAS reference model of Table 3 (`--reference-model`).
enum class ReferenceModelChoice { kRm1, kRm2 };
inline constexpr core::NameTable<ReferenceModelChoice, 2> kReferenceModelChoiceNames = {{
    {ReferenceModelChoice::kRm1, "rm1"},
    {ReferenceModelChoice::kRm2, "rm2"},
}};

/// One description of a nonlinear closed-loop run, typed: `hevctl simulate` parses its flags
/// and `--config` into it through scenario_fields(), Python builds it from keyword arguments
/// or objects, and studies build it in code. `simulate`, `montecarlo --mode nonlinear` (which
/// varies the parameters, and the grade seed where asked) and `reproduce` run it through
/// PreparedScenario, which validates it and resolves what is auto.
struct Scenario {
  /// pid | stf-pid | sm-mras | gain:K | paper:NAME | a TF string | FILE.json (ControllerSpec).
  ControllerSpec controller = pid_controller_spec();
  std::optional<LoopChoice> loop;                                            ///< nullopt: auto
  ReferenceModelChoice reference_model = ReferenceModelChoice::kRm1;         ///< sm-mras
  control::SwitchingFunction switching = control::SwitchingFunction::kSign;  ///< sm-mras
  double boundary_layer = 0.0;        ///< sm-mras with sat: the layer width φ
  std::filesystem::path fuzzy_rules;  ///< stf-pid: FLL/FIS file (empty: data/fuzzy/stf_pid.fll)
  /// LTI controllers: how the sampled law is formed, and the Tustin prewarp frequency (rad/s;
  /// 0 = none).
  lti::C2dMethod discretization = lti::C2dMethod::kTustin;
  double prewarp = 0.0;
  /// LTI controllers; nullopt: auto (hanus when the controller has a direct feedthrough and is
  /// minimum phase, clamping otherwise; none for a static gain).
  std::optional<control::LtiAntiWindup> anti_windup;
  ParameterChoice params;  ///< the plant's parameters (nominal)
  GradeSpec grade;         ///< const:10
  ProfileSpec profile;     ///< paper
  /// nullopt: auto (standing when the profile is a drive cycle, which begins at rest; steady
  /// otherwise). PreparedScenario resolves it.
  std::optional<sim::StartMode> start;
  plant::EngineMap engine_map = plant::EngineMap::kIdleAsBraking;
  /// nullopt: auto (friction for a drive cycle in the sampled realization, none otherwise);
  /// sampled realization only. PreparedScenario resolves it.
  std::optional<BrakeChoice> brake;
  double brake_decel = 8.0;            ///< the brake's full deceleration a_b, m/s², (0, 20]
  std::optional<SolverChoice> solver;  ///< nullopt: auto
  Realization realization = Realization::kSampled;
  /// Relative tolerance of dopri5, bs32 and cvode, [core::kMinRtol, 1); 0: the default of the
  /// solver chosen (1e-3 for bs32 sampled, 1e-7 for dopri5 continuous, 1e-6 otherwise).
  double rtol = 0.0;
  double sample_period = 1e-3;  ///< h, s, (0, 0.1]
  /// s, (0, 1e5]. With a drive cycle as the profile, t_final left at this default (the
  /// paper's 20 s) means the whole cycle: PreparedScenario sets it to the cycle's duration (so
  /// a cycle's first 20 s are asked for as, e.g., 20.001).
  double t_final = 20.0;
  double rk4_step = 0.0;  ///< s, [0, h] (0: h/4)
  /// The most controller samples (t_final / h) and RK4 steps (t_final / rk4_step) the run
  /// may take, >= 1 (core::kMaxRunSteps, 1e8: about 45 s and 1.8 GB at the default h);
  /// PreparedScenario refuses a longer run before it starts.
  double max_steps = core::kMaxRunSteps;
};

/// The field table of Scenario, in the order of its members: keys as flags (without "--") and
/// TOML keys ('-' or '_').
const core::FieldTable<Scenario>& scenario_fields();

/// Sets the field `key` of `scenario` from text, as the flag --KEY would (tests, bindings, code
/// that holds an option as typed). Throws core::OptionError for a bad value and
/// std::invalid_argument for an unknown key.
inline void set_option(Scenario& scenario, std::string_view key, std::string_view text) {
  scenario_fields().set_text(scenario, key, text);
}

/// Checks every field and the rules between them that need no file or design (the ranges, the
/// step budget, solver and brake against the realization, prewarp against the discretization
/// and the Nyquist frequency). Throws core::OptionError naming the key.
void validate(const Scenario& scenario);

/// The integrator a scenario runs with: its solver and rtol with auto and 0 resolved.
sim::IntegratorOptions scenario_integrator(const Scenario& s);

/// Applies a TOML document (scenario_fields() keys) to `scenario`, skipping the keys in
/// `given` (set on the command line, which wins); returns the document's other keys for the
/// caller (see study::apply_toml).
std::vector<std::string> apply_scenario_toml(Scenario& scenario, std::string_view toml_text,
                                             std::string_view source,
                                             const std::set<std::string>& given);

/// `scenario` as a TOML document of every field, which apply_scenario_toml reads back to the
/// same Scenario: how a campaign's shards carry their scenario to the merge. A controller or
/// parameter set given in memory has no text to carry (it is written as its label).
std::string scenario_toml(const Scenario& scenario);

/// The names of Scenario's fields as flags/TOML keys, in table order.
std::vector<std::string_view> scenario_keys();

}  // namespace hevctl::study
