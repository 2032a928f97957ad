// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The paper's sliding-mode MRAS experiments (Section 4 and 6): Table 3 (step metrics of the
// reference models), Table 6 (IAAE, ISAE of the adaptation error for RM-1/RM-2 on the lower,
// nominal and upper plants) and the data of Figs 11–12 (responses, adaptation error, road
// grade over time). Data in, data out: nothing here prints or writes files.

#include <span>
#include <string>
#include <vector>

#include "hevctl/control/sm_mras.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/profiles.h"

namespace hevctl::study {

/// One Table 3 entry of one reference model: the paper's printed value beside the exact value
/// (lti::step_info on the continuous model, MATLAB stepinfo definitions: RT 10–90 %, ST 2 %)
/// and the textbook second-order estimate (Ogata, "Modern Control Engineering", 5th ed., §5-3:
/// OS = exp(−πξ/√(1−ξ²)), ST ≈ 4/(ξωn), RT_{10–90} ≈ (1 − 0.4167ξ + 2.917ξ²)/ωn; the ramp
/// error of the unity-feedback loop whose closed loop is the model, 2ξ/ωn).
struct Table3Row {
  std::string model;     ///< "rm1", "rm2"
  std::string quantity;  ///< "ST", "OS", "RT", "E_ss_step", "E_ss_ramp"
  std::string unit;      ///< "s", "%", "1"
  double paper = 0.0;    ///< as printed (RT: Table 3's fourth value, see the note)
  double exact = 0.0;
  double textbook = 0.0;
  /// Which of exact / textbook the printed value agrees with to its digits ("exact",
  /// "textbook", "both", "neither"), and why.
  std::string matches;
  std::string note;
};

/// The rows of Table 3 for RM-1 and RM-2 (ξ and ωn from data/paper.toml), 5 quantities each.
std::vector<Table3Row> table3_reference_models();

/// The closed-loop scenario of the SM-MRAS runs, run by study::PreparedScenario (the runner of
/// `hevctl simulate`). Defaults: the paper's drive profile over 20 s, steady start at the
/// trim of 20 m/s, a constant 10° grade (the grade of Fig. 2 and of `hevctl simulate`'s
/// default), inner PI tuned on the nominal throttle (tune_throttle_pi, as `hevctl simulate`
/// does), h = 1 ms, sim::sampled_loop_integrator() (Bogacki–Shampine at rtol 1e-3, or at
/// `rtol` when it is > 0), the trajectory logged every 10th sample. The controller is designed
/// on eq (28) and applied unchanged to the plant under test.
struct MrasScenario {
  sim::ReferenceProfile profile = sim::paper_drive_profile();
  sim::GradeProfile grade = sim::GradeProfile::constant_deg(plant::paper_value("road.beta_deg"));
  sim::StartMode start = sim::StartMode::kSteady;
  double sample_period = 1e-3;                                    ///< h, s
  double t_final = plant::paper_value("drive_profile.duration");  ///< s
  double rtol = 0.0;                                              ///< 0: the integrator's default
  int log_every = 10;  ///< the trajectory's rows, every `log_every` samples
  /// Figure series are recorded every `series_every` samples (and at the last one).
  int series_every = 10;
};

/// A time series for Figs 11–12 (every `series_every` samples).
struct MrasSeries {
  std::vector<double> t;                   ///< s
  std::vector<double> reference;           ///< r, m/s (the drive profile)
  std::vector<double> model_output;        ///< y_m, m/s (the desired trajectory)
  std::vector<double> speed;               ///< y = V, m/s
  std::vector<double> adaptation_error;    ///< y_e = y_m − y, m/s (Fig. 12)
  std::vector<double> sliding_variable;    ///< s (eq 37), m/s
  std::vector<double> equivalent_control;  ///< u_eq, rad
  std::vector<double> switching_control;   ///< u_s, rad
  std::vector<double> theta_ref;           ///< u = θ_ref, rad
  std::vector<double> theta;               ///< θ, rad
  std::vector<double> grade;               ///< β, rad (Fig. 12)
};

/// One SM-MRAS run of the nonlinear simulator.
struct MrasRun {
  sim::ClosedLoopResult loop;  ///< status, trajectory (the loop's log), r − V metrics
  double iaae = 0.0;           ///< ∫|y_m − V| dt over the run, m (per-sample, see below)
  double isae = 0.0;           ///< ∫(y_m − V)² dt, m²/s
  double max_abs_error = 0.0;  ///< max |y_m − V| at the samples, m/s
  /// Fraction of samples at which θ_ref was at a limit (0 or π/2).
  double saturated_fraction = 0.0;
  /// Sign changes of u_s per second (chattering frequency of the switching term).
  double switching_rate = 0.0;
  MrasSeries series;
};

/// Runs the cascade with SmMrasController(controller) outside (its sample period and lower
/// output limit the scenario's) and the tuned inner PI inside on HevModel(parameters). IAAE
/// and ISAE are accumulated at every controller sample (h = 1 ms) by
/// control::AdaptationErrorIntegrals in PreparedScenario::run's observer (an O(h²)
/// quadrature, not the 10-ms log). Throws what PreparedScenario throws (std::invalid_argument
/// for bad input, NumericalSetupError when the inner PI cannot be tuned); numerical failure of
/// the run comes back as loop.status.
MrasRun run_sm_mras(const plant::Parameters& parameters, const control::SmMrasOptions& controller,
                    const MrasScenario& scenario = {});

/// One Table 6 cell pair: IAAE and ISAE of one reference model on one parameter column.
struct Table6Row {
  std::string model;   ///< "rm1", "rm2"
  std::string column;  ///< "lower", "nominal", "upper"
  double iaae_paper = 0.0;
  double iaae = 0.0;
  double isae_paper = 0.0;
  double isae = 0.0;
  sim::RunStatus status = sim::RunStatus::kOk;
  std::string message;
  double saturated_fraction = 0.0;
  double switching_rate = 0.0;
};

/// Table 6: paper_sm_mras_options(rm) with the given switching overrides for rm1, rm2 on
/// Table 1's lower, nominal and upper parameters (six runs, in that order).
/// `configure` may adjust the paper options of each run (NULL: the paper's values as printed).
std::vector<Table6Row> table6_sm_mras(const MrasScenario& scenario = {},
                                      void (*configure)(control::SmMrasOptions&) = nullptr);

/// The runs behind Figs 11–12: for each of rm1, rm2 the lower, nominal and upper plants
/// (Fig. 11(a)/(b)), with the adaptation error and the grade in each run's series (Fig. 12).
struct MrasFigureRun {
  std::string model;
  std::string column;
  MrasRun run;
};
std::vector<MrasFigureRun> fig11_12_sm_mras(const MrasScenario& scenario = {});

/// The SM-MRAS runs of Table 6 and Figs 11–12 (RM-1 then RM-2, each lower, nominal, upper),
/// spread over `threads` workers.
std::vector<MrasFigureRun> sm_mras_column_runs(const MrasScenario& scenario = {},
                                               unsigned threads = 0);
/// Table 6's rows from those runs (as table6_sm_mras(scenario) computes them).
std::vector<Table6Row> table6_sm_mras(const std::vector<MrasFigureRun>& runs);

}  // namespace hevctl::study
