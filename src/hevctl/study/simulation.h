// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl simulate` as data: one run of a Scenario and everything its outputs say about it, as
// structs. report serializes a SimulationResult (metrics.json, --json), the CLI prints its
// summary from it, and Python returns it as an object: none of them computes anything.
#pragma once

#include <optional>
#include <string>

#include "hevctl/control/tuning.h"
#include "hevctl/plant/vehicle_model.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/study/drive_metrics.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// The integrator a run used, as its outputs report it.
struct SolverReport {
  /// "exponential" when the exponential step ran (then `fallback` is the integrator of the
  /// samples it declined), else the integrator.
  std::string name;
  std::optional<sim::IntegratorMethod> fallback;
  long exponential_steps = 0;
  std::optional<double> rtol;        ///< none for rk4
  std::optional<double> rk4_step_s;  ///< rk4 only
  sim::OdeCounters counters;
  long events = 0;
};

/// How a run was set up: the records of metrics.json's "assumptions".
struct RunAssumptions {
  Assumptions controller;  ///< PreparedScenario::controller_assumptions()
  std::string controller_name;
  sim::LoopTopology loop = sim::LoopTopology::kCascade;
  std::string loop_description;
  double sample_period_s = 0.0;
  Realization realization = Realization::kSampled;
  std::string params;  ///< the parameter choice as spelled (nominal, sample:7, FILE.toml)
  plant::EngineMap engine_map = plant::EngineMap::kIdleAsBraking;
  /// The friction brake's full deceleration, m/s², when the run has the brake.
  std::optional<double> brake_decel_mps2;
  std::string grade;    ///< the grade profile's description
  std::string profile;  ///< the reference's name
  sim::StartMode start = sim::StartMode::kSteady;
  double t_final_s = 0.0;
  std::optional<control::PiTuning> inner_pi;
};

/// The realization in words ("sampled-data: controllers every sample period, zero-order hold").
std::string realization_description(Realization realization);
/// The brake in words: the friction brake of `decel` m/s², or the paper's plant without one.
std::string brake_description(const std::optional<double>& decel_mps2);
/// What the metrics are and how they are computed (metrics.json's assumptions.metrics).
std::string_view simulation_metrics_description();
/// The inner PI's tuning rule in words.
std::string_view inner_pi_rule_description();

/// One run and what is known about it.
struct SimulationResult {
  ScenarioRun run;  ///< the trajectory, status, integral and step metrics, counters
  /// SAE J2951, trace tolerance, energy and the closed-throttle limit (speed loops that ran).
  std::optional<DriveMetrics> drive;
  /// SM-MRAS: run.iaae and run.isae are Table 6's IAAE/ISAE of the run.
  bool has_adaptation_metrics = false;
  /// The friction brake's figures (run.result.brake_holds, braking_time_s), when the run had it.
  bool brake = false;
  SolverReport solver;
  RunAssumptions assumptions;
};

/// Runs `prepared` on its own parameters. `repeat` > 1 runs it again (identical results) and
/// reports the median integration time as run.result.elapsed_s (timing studies).
SimulationResult simulate(const PreparedScenario& prepared, int repeat = 1);

/// Prepares and runs `scenario` (PreparedScenario's errors).
SimulationResult simulate(const Scenario& scenario);

}  // namespace hevctl::study
