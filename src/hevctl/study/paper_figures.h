// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The paper's figures (6c, 7–17) and the figures of the studies beyond it, as study::Figure
// data built from the studies' results. Every builder is a pure function of its input, so
// `hevctl reproduce` builds each figure from the very runs its tables come from.

#include <cstdint>
#include <string>
#include <vector>

#include "hevctl/robust/hinf.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/study/figure.h"
#include "hevctl/study/fuzzy_tables.h"
#include "hevctl/study/hinf_figures.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/mras_tables.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/uncertain_figures.h"

namespace hevctl::study {

/// Fig. 7's experiment: the inner throttle loop alone (the PI tuned on the nominal eq 16 as
/// everywhere, 1-ms sampling, sim::sampled_loop_integrator()) tracking
/// sim::throttle_sine_reference() for 6 s from a standing start on Table 1's nominal
/// parameters, logged every 5th sample: the scenario `--profile throttle-sine --grade none
/// --start standing --t-final 6` run by study::PreparedScenario.
sim::ClosedLoopResult fig7_throttle_tracking_run();

Figure fig6c_figure(const FrequencyFigure& data);
Figure fig7_figure(const sim::ClosedLoopResult& run);
Figure fig8_figure(const FuzzyColumnRuns& runs);
Figure fig9_figure(const FuzzyColumnRuns& runs);
Figure fig10_figure(const FuzzyColumnRuns& runs);
Figure fig11_figure(const std::vector<MrasFigureRun>& runs);
/// `runs` as for Fig. 11; `random_grade_runs`: RM-1 and RM-2 at nominal under the paper's
/// random grade (fig12_random_grade_runs).
Figure fig12_figure(const std::vector<MrasFigureRun>& runs,
                    const std::vector<MrasFigureRun>& random_grade_runs);
/// Fig. 12's second experiment: SM-MRAS with RM-1 and RM-2 on Table 1's nominal parameters
/// under the paper's random grade (sim::GradeProfile::random(seed), variance pi/10 rad^2,
/// clipped to +-30 deg), otherwise as MrasScenario; over `threads` workers.
std::vector<MrasFigureRun> fig12_random_grade_runs(std::uint64_t seed = 1, unsigned threads = 0);
/// Figs 13/15 (step) or 14/16 (Bode) of the uncertain family under `controller_label`.
Figure uncertain_step_figure(const UncertainLoopCurves& curves, const std::string& paper_number,
                             const std::string& id, const std::string& controller_label);
Figure uncertain_bode_figure(const UncertainLoopCurves& curves, const std::string& paper_number,
                             const std::string& id, const std::string& controller_label);
Figure fig17_figure(const Fig17Data& data);

/// Beyond the paper: histograms of OS, ST, GM and PM over the Monte Carlo samples of one loop.
Figure monte_carlo_histogram_figure(const LtiMonteCarloResult& result, const std::string& id,
                                    const std::string& controller_label);
/// Beyond the paper: the closed-loop poles at the nominal point and at the least stable point
/// of the physical box, one panel per loop.
Figure physical_box_figure(const std::vector<PhysicalBoxResult>& cases);
/// Beyond the paper: the hinfopt ϑ trace (feasible and infeasible trials per iteration).
Figure hinfopt_trace_figure(const robust::HinfoptResult& result);

/// Equal-width histogram of the finite values: `bins` bins over [min, max] (a single bin of
/// width 1 around a constant sample); centres in .x, counts in .y, style kBoxes.
FigureSeries histogram_series(const std::vector<double>& values, int bins, std::string label);

}  // namespace hevctl::study
