// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Beyond the paper: Table 7's controllers on the nonlinear plant. The P controllers (1e-4 and
// its Routh reduction 6.82e-5) and the H∞ controller of eq (56) were designed on G_N, the
// linmod-at-the-origin plant of eq (28); here they run in the single loop (speed error →
// armature voltage) of the nonlinear HEV model on the paper's drive profile at a 10° grade,
// for Table 1's lower, nominal and upper parameters and over a Monte Carlo of its box. Then
// the same mixed-sensitivity weights are applied to the plant linearized at the trim point
// (20 m/s, 10°, central differences) and that H∞ controller is run the same way.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/study/figure.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

struct NonlinearTable7Options {
  std::size_t monte_carlo_samples = 200;  ///< per controller (1,000 with reproduce --full)
  std::uint64_t seed = 1;
  unsigned threads = 0;  ///< 0 = all cores; results do not depend on it
};

/// One run of a controller on one Table 1 column.
struct NonlinearColumnRun {
  std::string column;  ///< "lower", "nominal", "upper"
  sim::ClosedLoopResult result;
};

/// One controller's runs.
struct NonlinearControllerStudy {
  std::string id;     ///< "P", "P682", "Hinf", "hinf_trim"
  std::string label;  ///< "P 1e-4", "H-inf eq (56)", ...
  std::string spec;   ///< the controller spec (or a description for the trim design)
  std::vector<NonlinearColumnRun> columns;
  NonlinearMonteCarloResult monte_carlo;
};

/// The H∞ design at the trim point.
struct TrimHinfDesign {
  lti::TransferFunction plant;  ///< V/E_a linearized at the trim (central differences)
  bool ok = false;
  std::string message;  ///< the synthesis's status message when not ok
  double gamma = 0.0;   ///< 1/ϑ of the hinfopt emulation
  lti::StateSpace controller;
  /// |G(jω)| of G_N (eq 28) and of the trim plant at ω_c, the gain crossover of the paper's
  /// loop C_hinf·G_N, and their DC gains.
  double crossover_rad_s = 0.0;
  double origin_gain_at_crossover = 0.0;
  double trim_gain_at_crossover = 0.0;
  double origin_dcgain = 0.0;
  double trim_dcgain = 0.0;
};

struct NonlinearTable7Result {
  std::vector<NonlinearControllerStudy> controllers;  ///< P, P682, Hinf, then hinf_trim if ok
  TrimHinfDesign trim;
  Scenario scenario;  ///< the runs' scenario (controller field varies)
};

/// The paper's mixed-sensitivity weights (eq 55) applied to the plant linearized at the trim
/// of 20 m/s on a 10° grade (central differences), with the gains that explain why Table 7's
/// designs on G_N barely act there. ok is false, with the synthesis's message, when it fails.
TrimHinfDesign trim_hinf_design();

/// Runs everything (see the file comment). Columns run the sampled loop (RK4 at h/4, 1 ms
/// sampling); the Monte Carlo runs the continuous realization (CVODE, event-located), its
/// h → 0 limit (the two agree to ~1e-5 relative for these controllers: study_scenario_test).
NonlinearTable7Result nonlinear_table7(const NonlinearTable7Options& options = {});

/// The speed (and e_a) of every controller on the nominal plant, with the reference.
Figure nonlinear_table7_figure(const NonlinearTable7Result& result);
/// IAE histograms of the Monte Carlo, one panel per controller.
Figure nonlinear_table7_monte_carlo_figure(const NonlinearTable7Result& result);

}  // namespace hevctl::study
