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
#include "hevctl/study/run_inputs.h"
#include "hevctl/study/scenario_fields.h"

namespace hevctl::study {

/// A note on how a run was set up, for the output's "assumptions".
using AssumptionValue = std::variant<std::string, double>;
using Assumptions = std::vector<std::pair<std::string, AssumptionValue>>;

/// What a scenario built in code may give in memory beyond its text fields (none of these is
/// a flag or a TOML key; empty: the text field decides, as for `hevctl simulate`).
struct ScenarioOverrides {
  /// The reference in place of Scenario::profile.resolve(). Scenario::profile still
  /// sets the topology (throttle-sine: throttle only), t_final, start and brake for a cycle,
  /// and labels the run.
  std::optional<sim::ReferenceProfile> profile;
  /// The grade in place of Scenario::grade.resolve(t_final) (a label then).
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
  /// As above with the in-memory profile, grade and log decimation of `overrides`.
  PreparedScenario(Scenario scenario, ScenarioOverrides overrides);
  /// As above with `controller` in place of scenario.controller (e.g. a controller designed in
  /// memory), labelled by scenario.controller's text when its own is empty.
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
  const ControllerSpec& controller() const { return scenario_.controller; }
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

}  // namespace hevctl::study
