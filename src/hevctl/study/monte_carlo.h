// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hevctl/lti/step_info.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/robust/parameter_box.h"
#include "hevctl/robust/sampling.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// Table 1's uncertainty box: the 20 parameters that carry an interval (every row but θ0 and
/// g, which have none, and the derived J and B, which follow from eq 6), in parameter_names()
/// order, with the printed bounds in SI units.
robust::ParameterBox table1_box();

/// nominal_parameters() with every coordinate of `box` (names from parameter_names()) set from
/// x, validated (plant::set / validate throw std::invalid_argument).
plant::Parameters parameters_at(const robust::ParameterBox& box, const robust::ParameterVector& x);

/// The plant family the LTI Monte Carlo samples: plant::paper_plant_transfer_function(p,
/// derived_lumped_mechanics(p)) — eq (16) with J = N²J_m + J_g, B = N²B_m + B_t (eq 6) at p, times
/// the vehicle's linmod-at-origin eq (27) at p: how eqs (28)–(30) were built. V/E_a in (m/s)/V.
lti::TransferFunction sampled_plant(const plant::Parameters& p);

/// The figures of Table 7 for one loop, computed exactly as `hevctl analyze` (lti::analyze_loop)
/// does — L = C P, characteristic polynomial den(L) + num(L), T = num(L)/(den(L) + num(L)),
/// lti::stability_margins(L), lti::step_info(T) — without the H∞ norms and gain ranges that
/// analyze adds (not needed here, and most of its cost).
struct LoopFigures {
  bool stable = false;
  /// max Re of the closed-loop poles, 1/s (< 0 iff stable).
  double spectral_abscissa = std::numeric_limits<double>::quiet_NaN();
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  double rise_time_s = std::numeric_limits<double>::quiet_NaN();
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  double gain_margin_db = std::numeric_limits<double>::quiet_NaN();  ///< +inf: no phase crossover
  double phase_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = std::numeric_limits<double>::quiet_NaN();
  double gain_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  lti::StepStatus step_status = lti::StepStatus::kUnstable;
};

/// Throws std::invalid_argument when P, C or L is improper or the loop is ill-posed, as
/// analyze_loop does. Step figures are NaN (status kUnstable) for an unstable loop.
LoopFigures loop_figures(const lti::TransferFunction& plant,
                         const lti::TransferFunction& controller);

/// Sampling of a Monte Carlo run.
struct MonteCarloOptions {
  std::size_t samples = 20;
  std::uint64_t seed = 1;
  /// Sample i of table1_box() by `scheme`; uniform draws come from
  /// robust::sample_generator(seed, i), so sample i is the same in every run and thread count.
  robust::SamplingScheme scheme = robust::SamplingScheme::kUniform;
  unsigned threads = 0;  ///< 0 = all cores; results do not depend on it
  /// Called after each sample with (done, total), from worker threads (must be thread-safe).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// A Table 1 row evaluated as the paper did (eqs 28–30): the column's parameters with the
/// J and B that Table 1 prints (plant::paper_plant_transfer_function(column)).
struct ColumnFigures {
  std::string column;  ///< "lower", "nominal", "upper"
  lti::TransferFunction plant;
  LoopFigures figures;
};

struct LtiSample {
  std::size_t index = 0;      ///< the sample's index in the run (its Philox counter)
  robust::ParameterVector x;  ///< in table1_box() order
  LoopFigures figures;
};

/// The two controllers whose Monte Carlo rows Table 7 prints.
enum class Table7Controller {
  kP,     ///< the static gain 1e-4 (gain:1e-4)
  kHinf,  ///< eq (56)'s C_hinf (paper:C_hinf)
};
/// Which of them `controller` is, by value (its numerator and denominator); nullopt for any
/// other controller.
std::optional<Table7Controller> table7_controller(const lti::TransferFunction& controller);

/// The LTI Monte Carlo: Table 7's "Uncertain" rows.
struct LtiMonteCarloResult {
  robust::ParameterBox box = table1_box();
  std::vector<LtiSample> samples;
  std::size_t stable_count = 0;
  double stable_fraction = 0.0;
  /// Over the stable samples only (an unstable loop has no step response, and its margins
  /// describe no stable loop); non-finite values (GM = inf without a phase crossover) are
  /// counted in Statistics::non_finite and left out.
  robust::Statistics overshoot_pct, rise_time_s, settling_time_s, gain_margin_db, phase_margin_deg;
  /// Over all samples.
  robust::Statistics spectral_abscissa;
  /// The sample with the largest spectral abscissa (least stable), lowest index on ties.
  std::size_t worst_index = 0;
  /// The nominal parameters through the sampled family (eq 28 up to its rounding).
  LoopFigures nominal;
  /// lower, nominal, upper as eqs (29), (28), (30) were built.
  std::vector<ColumnFigures> columns;
  /// The modelling choices, for the JSON "assumptions".
  std::vector<std::string> assumptions;
  /// table7_controller() of the run's controller: the paper's rows to print beside ours.
  std::optional<Table7Controller> paper_rows;
};

/// Samples table1_box(), maps each sample through sampled_plant() under `controller`, and
/// summarizes loop_figures(). Throws std::invalid_argument for samples = 0 or an improper
/// controller; unstable samples are counted, not errors.
LtiMonteCarloResult lti_monte_carlo(const lti::TransferFunction& controller,
                                    const MonteCarloOptions& options);

/// The samples [first, last) of that run (a shard's share; 0 <= first < last <= samples), each
/// the same as in the whole run.
std::vector<LtiSample> lti_monte_carlo_samples(const lti::TransferFunction& controller,
                                               const MonteCarloOptions& options, std::size_t first,
                                               std::size_t last);
/// The run's result from its samples (in index order; a merge of shards passes them all, or,
/// with missing shards, those it has): lti_monte_carlo(c, o) is
/// lti_monte_carlo_summary(c, o, lti_monte_carlo_samples(c, o, 0, o.samples)).
LtiMonteCarloResult lti_monte_carlo_summary(const lti::TransferFunction& controller,
                                            const MonteCarloOptions& options,
                                            std::vector<LtiSample> samples);

/// Shard `shard` of `shards` (0 <= shard < shards <= samples) of a run of `samples`: the
/// contiguous index range [⌊shard·samples/shards⌋, ⌊(shard+1)·samples/shards⌋).
std::pair<std::size_t, std::size_t> shard_range(std::size_t samples, std::size_t shard,
                                                std::size_t shards);

/// How the nonlinear Monte Carlo varies a sample beyond its parameters.
struct NonlinearOptions {
  /// false: every sample runs the scenario's own grade; true: sample i runs a random grade
  /// (sim::GradeProfile::random, the paper's spectrum) seeded from
  /// robust::sample_generator(seed, i, robust::kGradeStream), the same sample in any run, thread
  /// count or shard.
  bool random_grade_per_sample = false;
  /// Times (s, ascending) at which each run's speed V is kept in NonlinearSample::speed (the
  /// logged trajectory interpolated linearly; held at its ends): the traces behind the
  /// envelope figure. Empty (the default): no traces are kept.
  std::vector<double> speed_times;
};

struct NonlinearSample {
  std::size_t index = 0;  ///< the sample's index in the run (its Philox counter)
  robust::ParameterVector x;
  bool ok = false;
  std::string status;  ///< "ok", the sim::RunStatus name, or "pi-tuning-failed"
  double iae = std::numeric_limits<double>::quiet_NaN();  ///< ∫|v_ref − V| dt, m
  double ise = std::numeric_limits<double>::quiet_NaN();  ///< ∫(v_ref − V)² dt, m²/s
  /// The first step's figures (sim::step_metrics; NaN where undefined).
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  double rise_time_s = std::numeric_limits<double>::quiet_NaN();
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t grade_seed = 0;  ///< the random grade's seed (random_grade_per_sample only)
  /// Drive quality of the run (study::drive_metrics; NaN where undefined): SAE J2951's RMSSE
  /// (m/s), DR and ASCR (%), and EPA's trace violations (excursions of 2 s or more).
  double rmsse_mps = std::numeric_limits<double>::quiet_NaN();
  double dr_pct = std::numeric_limits<double>::quiet_NaN();
  double ascr_pct = std::numeric_limits<double>::quiet_NaN();
  double trace_violations = std::numeric_limits<double>::quiet_NaN();
  /// V (m/s) at NonlinearOptions::speed_times for a run that finished ok; empty otherwise.
  std::vector<double> speed;
};

struct NonlinearMonteCarloResult {
  robust::ParameterBox box = table1_box();
  std::vector<NonlinearSample> samples;
  std::size_t ok_count = 0;
  double ok_fraction = 0.0;
  robust::Statistics iae, ise;  ///< over the ok runs
  /// The drive-quality figures over the ok runs (NonlinearSample).
  robust::Statistics rmsse, dr, ascr, trace_violations;
  std::size_t worst_index = 0;  ///< largest IAE among ok runs (0 when none)
  NonlinearSample nominal;
  std::vector<std::string> assumptions;
};

/// Per sample p of table1_box(): `scenario` run on HevModel(p) (PreparedScenario::run), with
/// the scenario's controllers designed once on the nominal parameters — the robustness
/// experiment. The nominal run uses plant::nominal_parameters(). Throws std::invalid_argument
/// for samples = 0.
NonlinearMonteCarloResult nonlinear_monte_carlo(const PreparedScenario& scenario,
                                                const MonteCarloOptions& options,
                                                const NonlinearOptions& nonlinear = {});

/// The samples [first, last) of that run, as lti_monte_carlo_samples.
std::vector<NonlinearSample> nonlinear_monte_carlo_samples(const PreparedScenario& scenario,
                                                           const MonteCarloOptions& options,
                                                           const NonlinearOptions& nonlinear,
                                                           std::size_t first, std::size_t last);
/// The run's result from its samples, as lti_monte_carlo_summary (runs the nominal plant).
NonlinearMonteCarloResult nonlinear_monte_carlo_summary(const PreparedScenario& scenario,
                                                        const MonteCarloOptions& options,
                                                        const NonlinearOptions& nonlinear,
                                                        std::vector<NonlinearSample> samples);

}  // namespace hevctl::study
