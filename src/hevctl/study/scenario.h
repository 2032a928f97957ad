// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "hevctl/control/controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/core/limits.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/cycles.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/controller_spec.h"

namespace hevctl::study {

/// One description of a nonlinear closed-loop run, as `hevctl simulate` takes it: every field
/// is the flag of the same name (--controller, --sample-period, …) and the TOML key of the same
/// name in `--config` (with '-' or '_'). `simulate`, `montecarlo --mode nonlinear` (which
/// varies only the parameters, and the grade seed where asked) and `reproduce` run it. The
/// values stay as the user spells them; prepare() validates and resolves them.
struct Scenario {
  /// pid | stf-pid | sm-mras | gain:K | paper:NAME | a TF string | FILE.json (ControllerSpec).
  std::string controller = "pid";
  /// auto | cascade | single. auto: cascade for pid, stf-pid, sm-mras; single for LTI
  /// controllers (the loop of Table 7 they were designed for).
  std::string loop = "auto";
  std::string reference_model = "rm1";  ///< sm-mras: rm1 | rm2 (Table 3)
  std::string switching = "sign";       ///< sm-mras: sign | sat
  double boundary_layer = 0.0;          ///< sm-mras with sat: the layer width φ
  std::string fuzzy_rules;              ///< stf-pid: FLL/FIS file ("" = data/fuzzy/stf_pid.fll)
  /// LTI controllers: how the sampled law is formed (zoh | foh | tustin | matched |
  /// backward-euler) and the Tustin prewarp frequency (rad/s; 0 = none).
  std::string discretization = "tustin";
  double prewarp = 0.0;
  /// LTI controllers: auto | none | hanus | clamping (auto: hanus when the controller has a
  /// direct feedthrough and is minimum phase, clamping otherwise; none for a static gain).
  std::string anti_windup = "auto";
  std::string params = "nominal";  ///< nominal | lower | upper | sample:SEED | FILE.toml
  std::string grade = "const:10";  ///< none | const:DEG | random:SEED | FILE.csv (x,beta_deg)
  /// paper | throttle-sine | cycle:NAME (a standard drive cycle, sim::kDriveCycleNames:
  /// nedc, ftp75, udds, hwfet, us06, wltc3b) | FILE.csv (t,v_ref)
  std::string profile = "paper";
  /// auto | steady | standing. auto: standing when the profile is a drive cycle (each begins
  /// at rest), steady otherwise (the paper's runs start in trim). PreparedScenario resolves
  /// it: its scenario().start is steady or standing.
  std::string start = "auto";
  std::string engine_map = "idle-as-braking";  ///< as-written | idle-as-braking | regenerative
  /// auto | none | friction: the friction brake and standstill hold of sim::BrakeOptions
  /// (sampled realization only). auto: friction for a drive cycle in the sampled realization
  /// (the cycles stop and decelerate harder than the closed throttle), none otherwise (the
  /// paper's plant has no brake). PreparedScenario resolves it to none or friction.
  std::string brake = "auto";
  double brake_decel = 8.0;  ///< the brake's full deceleration a_b, m/s², (0, 20]
  /// auto | exponential | dopri5 | bs32 | cvode | rk4. exponential: the plant's exponential
  /// Adams step over each sample (ClosedLoopOptions::exponential_plant; sampled, a speed loop,
  /// a constant grade), bs32 at the same rtol for the samples it declines. auto: exponential
  /// for a drive cycle where it applies, else bs32 sampled; dopri5 continuous
  /// (sim::sampled_loop_integrator() and sim::continuous_loop_integrator()).
  /// PreparedScenario::loop_options().exponential_plant says which was chosen.
  std::string solver = "auto";
  std::string realization = "sampled";  ///< sampled | continuous
  /// Relative tolerance of dopri5, bs32 and cvode, [core::kMinRtol, 1) = [1e-13, 1); 0: the
  /// default of the solver chosen (1e-3 for bs32 sampled, 1e-7 for dopri5 continuous, 1e-6
  /// otherwise).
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

/// The integrator a scenario runs with: its solver and rtol with "auto" and 0 resolved.
sim::IntegratorOptions scenario_integrator(const Scenario& s);

/// The names of Scenario's fields as flags/TOML keys, in declaration order.
const std::vector<std::string_view>& scenario_keys();

/// Applies a TOML document (keys of scenario_keys(), '-' or '_'; strings and numbers as in
/// Scenario) to `scenario`, skipping the keys in `given` (set on the command line, which wins).
/// Keys not in scenario_keys() are left to the caller: they are returned. Throws
/// std::invalid_argument naming `source` and the key for a wrong type or unparsable TOML, and
/// naming both spellings when a key is given twice ('t-final' and 't_final').
std::vector<std::string> apply_scenario_toml(Scenario& scenario, std::string_view toml_text,
                                             std::string_view source,
                                             const std::set<std::string>& given);

/// `scenario` as a TOML document of every scenario_keys() key, which apply_scenario_toml reads
/// back to the same Scenario (numbers in shortest round-trip form): how a campaign's shards
/// carry their scenario to the merge.
std::string scenario_toml(const Scenario& scenario);

/// A note on how a run was set up, for the output's "assumptions".
using AssumptionValue = std::variant<std::string, double>;
using Assumptions = std::vector<std::pair<std::string, AssumptionValue>>;

/// What a scenario built in code may give in memory beyond its text fields (none of these is
/// a flag or a TOML key; empty: the text field decides, as for `hevctl simulate`).
struct ScenarioOverrides {
  /// The reference in place of profile_from_spec(Scenario::profile). Scenario::profile still
  /// sets the topology (throttle-sine: throttle only), t_final, start and brake for a cycle,
  /// and labels the run.
  std::optional<sim::ReferenceProfile> profile;
  /// The grade in place of grade_from_spec(Scenario::grade, t_final) (a label then).
  std::optional<sim::GradeProfile> grade;
  /// Trajectory rows every `log_every` samples, >= 1 (default: lround(0.01 s / h), 10 ms).
  std::optional<int> log_every;
};

/// What the runner calls at every controller sample of the sampled realization
/// (ClosedLoopOptions::on_sample): t_k, the plant state, the speed law in use (null in the
/// throttle-only loop and while the brake's standstill hold keeps it idle). Must not throw.
using SampleObserver =
    std::function<void(double t, std::span<const double> x, const control::Controller* speed_law)>;

/// What one run gives.
struct ScenarioRun {
  sim::ClosedLoopResult result;
  /// SM-MRAS only: ∫|y_m − y| dt and ∫(y_m − y)² dt (Table 6's IAAE/ISAE); NaN otherwise.
  double iaae = std::numeric_limits<double>::quiet_NaN();
  double isae = std::numeric_limits<double>::quiet_NaN();
};

/// A validated scenario with its controllers designed (on the nominal parameters, once): run()
/// applies them unchanged to any plant, which is the robustness experiment. run() is const and
/// thread-safe (each run works on clones of the laws).
class PreparedScenario {
 public:
  /// Validates every field and resolves the profile, the grade, the controller spec, the inner
  /// PI and the laws. Throws std::invalid_argument naming the flag and quoting the value for
  /// bad input; NumericalSetupError (below) when the inner PI cannot be tuned.
  explicit PreparedScenario(const Scenario& scenario);
  /// As above with the controller given as a resolved spec (e.g. a controller designed in
  /// memory); scenario.controller is then only its label.
  PreparedScenario(Scenario scenario, ControllerSpec controller);
  /// As above with the in-memory profile, grade and log decimation of `overrides`.
  PreparedScenario(Scenario scenario, ControllerSpec controller, ScenarioOverrides overrides);

  /// The run on the scenario's own parameters (Scenario::params).
  ScenarioRun run() const;
  /// The run on `parameters`, optionally with another grade (e.g. a per-sample random grade)
  /// and an observer of every sample (what a study records beside the trajectory: a law's
  /// diagnostics). Throws std::invalid_argument for an observer in the continuous
  /// realization, which has no samples.
  ScenarioRun run(const plant::Parameters& parameters, const sim::GradeProfile* grade = nullptr,
                  const SampleObserver& observer = {}) const;

  /// The sampled loop of this scenario with `laws` in place of its own (of the same topology):
  /// a law built elsewhere from the same design (a compiled controller, software in the loop)
  /// or a recording wrapper around a clone of speed_law()/throttle_law(). The laws are reset
  /// by the simulator. Throws std::invalid_argument when the scenario's realization is
  /// continuous or the laws present another topology.
  /// `observer` as for run().
  ScenarioRun run_with(const sim::LoopLaws& laws, const SampleObserver& observer = {}) const;

  /// The designed laws (null where the topology has none): the speed law of the cascade or
  /// the single loop, and the inner throttle PI.
  const control::Controller* speed_law() const { return speed_.get(); }
  const control::Controller* throttle_law() const { return throttle_.get(); }

  const Scenario& scenario() const { return scenario_; }
  const ControllerSpec& controller() const { return spec_; }
  sim::LoopTopology topology() const { return topology_; }
  const plant::Parameters& parameters() const { return parameters_; }
  const sim::ReferenceProfile& profile() const { return profile_; }
  const sim::GradeProfile& grade() const { return grade_; }
  const sim::ClosedLoopOptions& loop_options() const { return loop_; }
  /// The inner PI (cascade and throttle-only loops).
  const std::optional<control::PiTuning>& inner_pi() const { return pi_; }
  /// How the controller was set up (law, gains, limits, anti-windup, discretization).
  const Assumptions& controller_assumptions() const { return controller_assumptions_; }
  /// The loop in words ("single: the controller maps the speed error to e_a = e_a* + u ...").
  const std::string& loop_description() const { return loop_description_; }

 private:
  Scenario scenario_;
  ControllerSpec spec_;
  sim::LoopTopology topology_ = sim::LoopTopology::kCascade;
  plant::Parameters parameters_;
  plant::HevOptions model_options_;
  sim::ReferenceProfile profile_;
  sim::GradeProfile grade_;
  sim::ClosedLoopOptions loop_;
  std::optional<control::PiTuning> pi_;
  std::unique_ptr<control::Controller> speed_;
  std::unique_ptr<control::Controller> throttle_;
  Assumptions controller_assumptions_;
  std::string loop_description_;
};

/// The inner PI could not be tuned (a numerical outcome of the setup, exit 1 in the CLI).
class NumericalSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `--grade` as a profile: none | const:DEG | random:SEED | FILE.csv; `duration` sets the
/// random grade's length. Throws std::invalid_argument naming --grade.
sim::GradeProfile grade_from_spec(std::string_view spec, double duration);
/// `--profile` as a reference: paper | throttle-sine | cycle:NAME | FILE.csv. Throws
/// std::invalid_argument naming --profile (for cycle:NAME, with the valid names).
sim::ReferenceProfile profile_from_spec(std::string_view spec);
/// The drive cycle a `--profile` spec names (cycle:NAME), or nullopt for any other spec.
/// Throws std::invalid_argument naming --profile for an unknown NAME.
std::optional<sim::DriveCycle> drive_cycle_of_profile(std::string_view spec);

}  // namespace hevctl::study
