// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The paper's STF-PID experiments (Section 6): Table 4 (IAE, ISE of PID and STF-PID at Table 1's
// lower, nominal and upper parameters), Table 5 (IAE, ISE, OS, RT, ST, nominal), the data of
// Figs 8–10 (speed responses, the fuzzy gains over time), and the sensitivity of the STF-PID to
// its input scaling gains k_e, k_ė, which the paper does not give (docs/fuzzy_pid.md).

#include <span>
#include <string>
#include <vector>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/study/comparison.h"

namespace hevctl::study {

/// The closed-loop scenario of every run here, run by study::PreparedScenario (the runner of
/// `hevctl simulate`): the paper's drive profile (sim::paper_drive_profile()), a constant
/// grade, the inner PI tuned on the nominal throttle (control::tune_throttle_pi, designed once
/// on the nominal model and applied unchanged to the plant under test, as for Table 4's PID),
/// the outer law sampled at h, integrated by sim::sampled_loop_integrator() (Bogacki–Shampine
/// at rtol 1e-3) or at `rtol` when it is > 0; the trajectory and the gains logged every 10th
/// sample. The runs throw what PreparedScenario throws (std::invalid_argument for bad input,
/// NumericalSetupError when the inner PI cannot be tuned); a numerical failure of the run is
/// its result's status.
/// grade_deg and t_final are data/paper.toml road.beta_deg and drive_profile.duration
/// (study/test/paper_defaults_test.cc checks).
struct FuzzyScenario {
  sim::StartMode start = sim::StartMode::kSteady;
  double grade_deg = 10.0;
  double sample_period = 1e-3;  ///< s
  double rtol = 0.0;
  double t_final = 20.0;  ///< s
  /// Options of the STF-PID (its pid.sample_period is overwritten with sample_period).
  control::FuzzyPidOptions fuzzy;
};

/// One cell of Table 4 or 5: the paper's number beside ours.
struct FuzzyTableRow {
  std::string table;       ///< "Table 4" or "Table 5"
  std::string controller;  ///< "PID" or "STF-PID"
  std::string index;       ///< "IAE", "ISE", "OS", "RT", "ST"
  std::string parameters;  ///< "lower", "nominal", "upper" (Table 1's columns)
  std::string unit;        ///< "m", "m^2/s", "%", "s"
  double paper = 0.0;      ///< from data/paper.toml
  double ours = 0.0;       ///< NaN when the run failed or the metric does not exist
  ComparisonStatus status = ComparisonStatus::kNotComparable;
  std::string note;  ///< run status, step-metric status
};

/// One closed-loop run and the outer controller's gains over time.
struct FuzzyRun {
  sim::ClosedLoopResult result;
  std::vector<double> t;           ///< the sampling instants logged (every 10th sample)
  std::vector<double> kp, ki, kd;  ///< gains in use (eq 33 for STF-PID; constant for PID)
  std::vector<double> kp_normalized, ki_normalized, kd_normalized;  ///< K′ of eq 32 (STF-PID)
};

/// The paper's PID (control::paper_pid_parameters) on `parameters`.
FuzzyRun run_pid(const plant::Parameters& parameters, const FuzzyScenario& scenario = {});
/// The STF-PID (control::FuzzyPidController with scenario.fuzzy) on `parameters`.
FuzzyRun run_stf_pid(const plant::Parameters& parameters, const FuzzyScenario& scenario = {});

/// Table 4: IAE and ISE of PID and STF-PID at lower, nominal, upper (12 rows, paper order:
/// PID IAE, PID ISE, STF-PID IAE, STF-PID ISE, each lower, nominal, upper).
std::vector<FuzzyTableRow> fuzzy_table4(const FuzzyScenario& scenario = {});
/// Table 5: IAE, ISE, OS, RT, ST of PID and STF-PID, nominal (10 rows). OS, RT, ST are
/// sim::step_metrics on the run's first step window (sim::first_step_window).
std::vector<FuzzyTableRow> fuzzy_table5(const FuzzyScenario& scenario = {});

/// The runs behind Table 4 (and Table 5, Figs 8–10): the paper's PID and the STF-PID at
/// Table 1's lower, nominal and upper columns, in that order.
struct FuzzyColumnRuns {
  std::vector<FuzzyRun> pid;      ///< lower, nominal, upper
  std::vector<FuzzyRun> stf_pid;  ///< lower, nominal, upper
};
/// The six runs, spread over `threads` workers (0 = all cores; results do not depend on it).
FuzzyColumnRuns fuzzy_column_runs(const FuzzyScenario& scenario = {}, unsigned threads = 0);
/// Table 4's rows from the runs (as fuzzy_table4(scenario) computes them).
std::vector<FuzzyTableRow> fuzzy_table4(const FuzzyColumnRuns& runs);
/// Table 5's rows from the nominal runs (as fuzzy_table5(scenario) computes them).
std::vector<FuzzyTableRow> fuzzy_table5(const FuzzyColumnRuns& runs);

/// Figs 8–10 (nominal parameters): the PID run (Fig. 8), the STF-PID run with its gains K′
/// over time (Fig. 9), both speeds together (Fig. 10).
struct FuzzyFigures {
  FuzzyRun pid;
  FuzzyRun stf_pid;
};
FuzzyFigures fuzzy_figures(const FuzzyScenario& scenario = {});

/// IAE/ISE/OS of the STF-PID, nominal parameters, for k_e = f_e · scenario.fuzzy.error_scale
/// and k_ė = f_ė · scenario.fuzzy.error_rate_scale over all pairs of `factors` (the default
/// gains at factor 1). Also the fraction of samples at which either scaled input was clamped at
/// the universe's edge.
struct ScalingSensitivityRow {
  double error_scale = 0.0;       ///< k_e, 1/(m/s)
  double error_rate_scale = 0.0;  ///< k_ė, s²/m
  double iae = 0.0;
  double ise = 0.0;
  double overshoot_pct = 0.0;
  double clamped_fraction = 0.0;
  sim::RunStatus status = sim::RunStatus::kOk;
};
std::vector<ScalingSensitivityRow> fuzzy_scaling_sensitivity(const FuzzyScenario& scenario,
                                                             std::span<const double> factors);

}  // namespace hevctl::study
