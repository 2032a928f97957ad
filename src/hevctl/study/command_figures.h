// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The figures of the commands that make data (issue 20): `simulate`, `analyze`, `montecarlo`,
// `hinf`, `reduce` and `kharitonov` draw what they compute, built from the very results their
// CSV and JSON files are written from, as Figure for render_figures (figures.h). Every
// figure's id begins with "fig-", so that its SVG, PNG and long-form CSV stand apart from the
// command's own files under --out.

#include <string>
#include <vector>

#include "hevctl/lti/loop_analysis.h"
#include "hevctl/study/figure.h"
#include "hevctl/study/hinf_design.h"
#include "hevctl/study/kharitonov_study.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// The most rows a time-series figure draws: longer trajectories are drawn at every k-th logged
/// row (k = ceil(rows / kMaxFigureRows)) and the last, each exactly as in trajectory.csv.
inline constexpr std::size_t kMaxFigureRows = 2000;

/// `hevctl simulate`: fig-speed (V and v_ref, m/s), fig-throttle (θ and θ_ref, deg),
/// fig-armature-voltage (e_a, V), fig-grade (β in deg by time, or by distance travelled, the
/// trapezoidal integral of the logged V, where the grade is given by distance), and for a drive
/// cycle fig-cycle-NAME (cycle_tolerance_figure: EPA's band and the violations). The
/// paper's number where the scenario is the paper's: Fig. 8/9/11 (pid/stf-pid/sm-mras on the
/// paper's profile), Fig. 7 (throttle-sine), Fig. 12 (a random grade).
std::vector<Figure> simulation_figures(const PreparedScenario& scenario,
                                       const sim::ClosedLoopResult& result);

/// `hevctl analyze`: fig-step (T's unit step as in step.csv, with the 10 % and 90 % crossings
/// of the rise time, the 2 % settling band and time, and the peak marked), fig-bode (|L| in dB
/// and arg L in deg on bode.csv's grid, the gain and phase margins drawn at their crossovers)
/// and fig-nyquist (L(jω) near −1 with the disk-margin boundary |S + (σ−1)/2| = 1/α, which the
/// curve touches at the disk margin's frequency).
std::vector<Figure> loop_analysis_figures(const lti::LoopAnalysis& analysis);

/// `hevctl montecarlo --mode lti`: fig-mc-histograms, one panel per statistic (OS, RT, ST, GM,
/// PM over the stable samples, as samples.csv) with the nominal value marked; ceil(sqrt(n))
/// bins, between 5 and 30.
std::vector<Figure> lti_monte_carlo_figures(const LtiMonteCarloResult& result,
                                            const std::string& controller);

/// The most samples whose speed traces the nonlinear Monte Carlo keeps for its envelope figure
/// (at most 2001 doubles each, 160 MB at this many); larger runs draw the histograms only.
inline constexpr std::size_t kMaxEnvelopeSamples = 10000;

/// The times of the nonlinear Monte Carlo's speed traces: 0 to t_final, 401 points, or one per
/// 0.05 s up to 2001 points for longer runs.
std::vector<double> monte_carlo_speed_times(const Scenario& scenario);

/// `hevctl montecarlo --mode nonlinear`: fig-mc-histograms (IAE, ISE and, on a drive cycle,
/// RMSSE, DR, ASCR over the runs that finished, as samples.csv, the nominal marked) and, when the
/// samples carry speed traces at `speed_times`, fig-mc-speed-envelope (the reference, the
/// nominal run and the pointwise minimum and maximum of V over the samples).
std::vector<Figure> nonlinear_monte_carlo_figures(const NonlinearMonteCarloResult& result,
                                                  const PreparedScenario& scenario,
                                                  const std::vector<double>& speed_times);

/// `hevctl hinf`: fig-hinf-sigma (σ(W1 S), σ(W2 K S), σ(W3 T) in dB of the designed controller,
/// S = 1/(1 + G K), with γ) and fig-hinf-iterations (the trial γ of every iteration, feasible and
/// infeasible, as iterations.csv, the best marked). Needs a design with status ok.
std::vector<Figure> hinf_figures(const HinfProblem& problem, const HinfDesign& design);

/// `hevctl reduce`: fig-reduce-bode (|C|, arg C of the full and the reduced controller) and
/// fig-reduce-step (the closed-loop unit steps with each).
std::vector<Figure> reduce_figures(const lti::LoopAnalysis& full, const lti::LoopAnalysis& reduced,
                                   const std::string& method, int order);

/// The frequencies (rad/s, ascending, at most 4) of kharitonov_figures' panels: where the
/// centre of the family (the mean of its vertex polynomials) crosses the real or imaginary
/// axis, i.e. where the value set passes the origin closest; {1} when it never does.
std::vector<double> value_set_frequencies(const KharitonovStudy& study);

/// The vertex polynomials whose values span the value set: the four Kharitonov polynomials
/// (eq 58) of the characteristic interval polynomial, or the 16 vertices D_c K_i(D) + N_c K_j(N)
/// of an interval plant under a dynamic controller. Empty when the study has neither.
std::vector<lti::Polynomial> value_set_vertices(const KharitonovStudy& study);

/// `hevctl kharitonov`: fig-value-sets, one panel per value_set_frequencies: the value set
/// {p(jω)} of the family (the convex hull of the vertex polynomials' values: Kharitonov's
/// rectangle, or the polygon of the 16 vertices) and the origin, each panel saying whether the
/// origin is excluded (zero exclusion). No figure when the study has no vertex polynomials.
std::vector<Figure> kharitonov_figures(const KharitonovStudy& study);

/// The convex hull of `points` (x, y), counter-clockwise from the lowest-leftmost, closed (the
/// first point repeated at the end); Andrew's monotone chain.
std::vector<std::pair<double, double>> convex_hull(std::vector<std::pair<double, double>> points);

}  // namespace hevctl::study
