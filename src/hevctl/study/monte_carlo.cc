// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/drive_metrics.h"

namespace hevctl::study {

robust::ParameterBox table1_box() {
  std::vector<std::string> names;
  std::vector<double> lo;
  std::vector<double> hi;
  const std::vector<plant::Parameter> table = plant::parameter_table();
  for (const std::string& name : plant::parameter_names()) {
    for (const plant::Parameter& row : table) {
      if (row.symbol != name || row.derived || !row.interval) continue;
      names.push_back(name);
      lo.push_back(row.interval->lo);
      hi.push_back(row.interval->hi);
    }
  }
  return {names, lo, hi};
}

plant::Parameters parameters_at(const robust::ParameterBox& box, const robust::ParameterVector& x) {
  if (x.size() != box.dimension()) {
    throw std::invalid_argument("parameters_at: a point of dimension " + std::to_string(x.size()) +
                                " for a box of dimension " + std::to_string(box.dimension()));
  }
  plant::Parameters p = plant::nominal_parameters();
  for (std::size_t i = 0; i < x.size(); ++i) plant::set(p, box.names()[i], x[i]);
  plant::validate(p);
  return p;
}

lti::TransferFunction sampled_plant(const plant::Parameters& p) {
  return plant::paper_plant_transfer_function(p, plant::derived_lumped_mechanics(p));
}

LoopFigures loop_figures(const lti::TransferFunction& plant,
                         const lti::TransferFunction& controller) {
  if (!plant.is_proper() || !controller.is_proper()) {
    throw std::invalid_argument("loop_figures: improper plant " + plant.to_string() +
                                " or controller " + controller.to_string());
  }
  const lti::TransferFunction loop = controller * plant;
  const lti::Polynomial characteristic = loop.den() + loop.num();
  if (characteristic.degree() < loop.den().degree() || characteristic.is_zero()) {
    throw std::invalid_argument("loop_figures: the loop is ill-posed (1 + L(inf) = 0) for L = " +
                                loop.to_string());
  }
  LoopFigures f;
  double abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& r : characteristic.roots()) abscissa = std::max(abscissa, r.real());
  f.spectral_abscissa = abscissa;
  f.stable = lti::is_hurwitz(characteristic);
  const lti::StabilityMargins m = lti::stability_margins(loop);
  f.gain_margin_db = m.gain_margin_db;
  f.phase_crossover_rad_s = m.phase_crossover;
  f.phase_margin_deg = m.phase_margin_deg;
  f.gain_crossover_rad_s = m.gain_crossover;
  if (f.stable) {
    const lti::StepInfo s = lti::step_info(lti::TransferFunction(loop.num(), characteristic));
    f.step_status = s.status;
    if (s.status == lti::StepStatus::kOk) {
      f.overshoot_pct = s.overshoot;
      f.rise_time_s = s.rise_time;
      f.settling_time_s = s.settling_time;
    }
  }
  return f;
}

namespace {

std::vector<std::string> lti_assumptions(const robust::ParameterBox& box,
                                         const MonteCarloOptions& o) {
  std::vector<std::string> a;
  a.push_back(
      "sampled plant family: per sample p (the " + std::to_string(box.dimension()) +
      " Table 1 parameters with an interval, independently " +
      std::string(robust::to_string(o.scheme)) +
      " in their printed intervals; theta_0 and g nominal), P = eq (16) with J = N^2 J_m + J_g "
      "and B = N^2 B_m + B_t (eq 6) at p, times eq (27) at p (the vehicle's linmod at the "
      "origin, delta = 1e-5): plant::paper_plant_transfer_function(p, "
      "derived_lumped_mechanics(p)), how eqs (28)-(30) were built");
  a.push_back(
      "R_af, R_p, alpha, F_i and mu are sampled but do not enter this plant (T_a = 0 in eq 14; "
      "drag, idle force and rolling resistance vanish from the origin linearization)");
  a.push_back(
      "Table 1's lower/upper columns: eq (29)/(30) use the printed lumped J, B (lower 0.009, "
      "0.082; upper 0.0502, 1.443); eq (6) at the lower column gives J = 0.0062, B = 0.081, so "
      "the sampled family reaches J below the printed lower bound (see 'table1_columns')");
  a.push_back(
      "figures as hevctl analyze: L = C P, T = L/(1+L), margins as MATLAB margin, step as MATLAB "
      "stepinfo (2 % settling, 10-90 % rise); statistics over the stable samples, numpy-linear "
      "percentiles (Hyndman-Fan type 7); GM = inf (no phase crossover) counted as non-finite");
  a.push_back("seed " + std::to_string(o.seed) +
              ": sample i draws from Philox4x64-10 keyed (seed, stream) at counter (i, block); "
              "results do not depend on the thread count");
  return a;
}

}  // namespace

// shard_range is in shard_range.cc (the shard reader's fuzzer links it alone).

namespace {

void check_sample_range(const MonteCarloOptions& options, std::size_t first, std::size_t last) {
  if (options.samples == 0) {
    throw std::invalid_argument("montecarlo: the number of samples must be positive, got 0");
  }
  if (!(first < last && last <= options.samples)) {
    throw std::invalid_argument("montecarlo: samples [" + std::to_string(first) + ", " +
                                std::to_string(last) + ") outside [0, " +
                                std::to_string(options.samples) + ")");
  }
}

void check_controller(const lti::TransferFunction& controller) {
  if (!controller.is_proper()) {
    throw std::invalid_argument("montecarlo: the controller " + controller.to_string() +
                                " is improper");
  }
}

robust::ParameterVector box_point(const robust::ParameterBox& box, const MonteCarloOptions& o,
                                  std::size_t index) {
  return box.from_unit(robust::sample_point(o.scheme, box.dimension(), o.samples, o.seed, index));
}

}  // namespace

std::vector<LtiSample> lti_monte_carlo_samples(const lti::TransferFunction& controller,
                                               const MonteCarloOptions& options, std::size_t first,
                                               std::size_t last) {
  check_sample_range(options, first, last);
  check_controller(controller);
  const robust::ParameterBox box = table1_box();
  std::vector<LtiSample> samples(last - first);
  std::atomic<std::size_t> done{0};
  robust::parallel_for(samples.size(), options.threads, [&](std::size_t k) {
    LtiSample& s = samples[k];
    s.index = first + k;
    s.x = box_point(box, options, s.index);
    s.figures = loop_figures(sampled_plant(parameters_at(box, s.x)), controller);
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (options.progress) options.progress(d, samples.size());
  });
  return samples;
}

LtiMonteCarloResult lti_monte_carlo(const lti::TransferFunction& controller,
                                    const MonteCarloOptions& options) {
  return lti_monte_carlo_summary(controller, options,
                                 lti_monte_carlo_samples(controller, options, 0, options.samples));
}

std::optional<Table7Controller> table7_controller(const lti::TransferFunction& controller) {
  const auto is = [&controller](const lti::TransferFunction& g) {
    return controller.num() == g.num() && controller.den() == g.den();
  };
  if (is(lti::TransferFunction(1e-4))) return Table7Controller::kP;
  if (is(plant::paper_transfer_function("C_hinf"))) return Table7Controller::kHinf;
  return std::nullopt;
}

LtiMonteCarloResult lti_monte_carlo_summary(const lti::TransferFunction& controller,
                                            const MonteCarloOptions& options,
                                            std::vector<LtiSample> samples) {
  check_controller(controller);
  if (samples.empty()) throw std::invalid_argument("montecarlo: no samples to summarize");
  LtiMonteCarloResult r;
  r.samples = std::move(samples);
  std::vector<double> os, rt, st, gm, pm, sa;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const LoopFigures& f = r.samples[i].figures;
    sa.push_back(f.spectral_abscissa);
    if (f.spectral_abscissa > r.samples[r.worst_index].figures.spectral_abscissa) r.worst_index = i;
    if (!f.stable) continue;
    ++r.stable_count;
    os.push_back(f.overshoot_pct);
    rt.push_back(f.rise_time_s);
    st.push_back(f.settling_time_s);
    gm.push_back(f.gain_margin_db);
    pm.push_back(f.phase_margin_deg);
  }
  r.stable_fraction = static_cast<double>(r.stable_count) / static_cast<double>(r.samples.size());
  r.overshoot_pct = robust::summarize(os);
  r.rise_time_s = robust::summarize(rt);
  r.settling_time_s = robust::summarize(st);
  r.gain_margin_db = robust::summarize(gm);
  r.phase_margin_deg = robust::summarize(pm);
  r.spectral_abscissa = robust::summarize(sa);
  r.nominal = loop_figures(sampled_plant(plant::nominal_parameters()), controller);
  r.paper_rows = table7_controller(controller);
  const std::pair<const char*, plant::TableColumn> columns[] = {
      {"lower", plant::TableColumn::kLower},
      {"nominal", plant::TableColumn::kNominal},
      {"upper", plant::TableColumn::kUpper}};
  for (const auto& column : columns) {
    ColumnFigures c;
    c.column = column.first;
    c.plant = plant::paper_plant_transfer_function(column.second);
    c.figures = loop_figures(c.plant, controller);
    r.columns.push_back(std::move(c));
  }
  r.assumptions = lti_assumptions(r.box, options);
  return r;
}

namespace {

// V at each of `times` (ascending), linear between the logged rows, held past the ends.
std::vector<double> speed_at(const sim::Trajectory& tr, const std::vector<double>& times) {
  std::vector<double> out;
  if (tr.empty()) return out;
  out.reserve(times.size());
  for (double t : times) {
    const auto it = std::upper_bound(tr.t.begin(), tr.t.end(), t);
    if (it == tr.t.begin()) {
      out.push_back(tr.v.front());
      continue;
    }
    if (it == tr.t.end()) {
      out.push_back(tr.v.back());
      continue;
    }
    const auto k = static_cast<std::size_t>(it - tr.t.begin());
    const double w = (t - tr.t[k - 1]) / (tr.t[k] - tr.t[k - 1]);
    out.push_back(tr.v[k - 1] + w * (tr.v[k] - tr.v[k - 1]));
  }
  return out;
}

NonlinearSample run_nonlinear(const PreparedScenario& scenario, const plant::Parameters& p,
                              const sim::GradeProfile* grade,
                              const std::vector<double>& speed_times) {
  NonlinearSample s;
  const ScenarioRun run = scenario.run(p, grade);
  const sim::ClosedLoopResult& r = run.result;
  s.ok = r.status == sim::RunStatus::kOk;
  s.status = std::string(sim::to_string(r.status));
  if (s.ok) {
    s.iae = r.integral.iae;
    s.ise = r.integral.ise;
    if (!speed_times.empty()) s.speed = speed_at(r.trajectory, speed_times);
    if (const std::optional<DriveMetrics> d = drive_metrics(scenario, run, p)) {
      s.rmsse_mps = d->quality.ratings.rmsse_mps;
      s.dr_pct = d->quality.ratings.dr_pct;
      s.ascr_pct = d->quality.ratings.ascr_pct;
      s.trace_violations = d->quality.tolerance.violations;
    }
    if (r.step.status == sim::StepMetricsStatus::kOk) {
      s.overshoot_pct = r.step.overshoot_pct;
      s.rise_time_s = r.step.rise_time;
      s.settling_time_s = r.step.settling_time;
    }
  }
  return s;
}

}  // namespace

namespace {
// "bs32 rtol 0.001": the integrator with the scenario's "auto" resolved.
std::string integrator_text(const PreparedScenario& scenario, bool random_grade) {
  const sim::IntegratorOptions& o = scenario.loop_options().integrator;
  if (scenario.loop_options().exponential_plant) {
    // sim::simulate takes the exponential step on a constant grade only.
    const std::string fallback =
        std::string(sim::to_string(o.method)) + " rtol " + core::format_value(o.erk.rtol);
    return random_grade ? fallback + " (the exponential step needs a constant grade)"
                        : "exponential (" + fallback + " for the samples it declines)";
  }
  switch (o.method) {
    case sim::IntegratorMethod::kRk4:
      return "rk4 step " + core::format_value(o.rk4.step) + " s";
    case sim::IntegratorMethod::kCvodeBdf:
      return "cvode rtol " + core::format_value(o.cvode.rtol);
    case sim::IntegratorMethod::kDopri5:
    case sim::IntegratorMethod::kBs32:
      break;
  }
  return std::string(sim::to_string(o.method)) + " rtol " + core::format_value(o.erk.rtol);
}
}  // namespace

std::vector<NonlinearSample> nonlinear_monte_carlo_samples(const PreparedScenario& scenario,
                                                           const MonteCarloOptions& options,
                                                           const NonlinearOptions& nonlinear,
                                                           std::size_t first, std::size_t last) {
  check_sample_range(options, first, last);
  const robust::ParameterBox box = table1_box();
  std::vector<NonlinearSample> samples(last - first);
  std::atomic<std::size_t> done{0};
  robust::parallel_for(samples.size(), options.threads, [&](std::size_t k) {
    const std::size_t i = first + k;
    std::uint64_t grade_seed = 0;
    std::optional<sim::GradeProfile> grade;
    if (nonlinear.random_grade_per_sample) {
      grade_seed = robust::sample_generator(options.seed, i, robust::kGradeStream).next();
      sim::RandomGradeOptions go;
      go.duration_s = scenario.scenario().t_final;
      grade = sim::GradeProfile::random(grade_seed, go);
    }
    const robust::ParameterVector x = box_point(box, options, i);
    samples[k] = run_nonlinear(scenario, parameters_at(box, x), grade ? &*grade : nullptr,
                               nonlinear.speed_times);
    samples[k].index = i;
    samples[k].x = x;
    samples[k].grade_seed = grade_seed;
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (options.progress) options.progress(d, samples.size());
  });
  return samples;
}

NonlinearMonteCarloResult nonlinear_monte_carlo(const PreparedScenario& scenario,
                                                const MonteCarloOptions& options,
                                                const NonlinearOptions& nonlinear) {
  return nonlinear_monte_carlo_summary(
      scenario, options, nonlinear,
      nonlinear_monte_carlo_samples(scenario, options, nonlinear, 0, options.samples));
}

NonlinearMonteCarloResult nonlinear_monte_carlo_summary(const PreparedScenario& scenario,
                                                        const MonteCarloOptions& options,
                                                        const NonlinearOptions& nonlinear,
                                                        std::vector<NonlinearSample> samples) {
  if (samples.empty()) throw std::invalid_argument("montecarlo: no samples to summarize");
  NonlinearMonteCarloResult r;
  r.samples = std::move(samples);
  std::vector<double> iae, ise, rmsse, dr, ascr, violations;
  bool have_worst = false;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const NonlinearSample& s = r.samples[i];
    if (!s.ok) continue;
    ++r.ok_count;
    iae.push_back(s.iae);
    ise.push_back(s.ise);
    if (!std::isnan(s.rmsse_mps)) {
      rmsse.push_back(s.rmsse_mps);
      dr.push_back(s.dr_pct);
      ascr.push_back(s.ascr_pct);
      violations.push_back(s.trace_violations);
    }
    if (!have_worst || s.iae > r.samples[r.worst_index].iae) {
      r.worst_index = i;
      have_worst = true;
    }
  }
  r.ok_fraction = static_cast<double>(r.ok_count) / static_cast<double>(r.samples.size());
  r.iae = robust::summarize(iae);
  r.ise = robust::summarize(ise);
  r.rmsse = robust::summarize(rmsse);
  r.dr = robust::summarize(dr);
  r.ascr = robust::summarize(ascr);
  r.trace_violations = robust::summarize(violations);
  r.nominal = run_nonlinear(scenario, plant::nominal_parameters(), nullptr, nonlinear.speed_times);
  const Scenario& sc = scenario.scenario();
  r.assumptions = {
      "per sample p (Table 1 box, " + std::string(robust::to_string(options.scheme)) + ", seed " +
          std::to_string(options.seed) + "): the nonlinear HevModel(p), engine map " +
          std::string(plant::to_string(sc.engine_map)) +
          ", with the scenario's controllers designed once on the nominal "
          "parameters and applied unchanged: controller " +
          sc.controller.text + " in the " + std::string(sim::to_string(scenario.topology())) +
          " loop (" + scenario.loop_description() + ")",
      "profile " + scenario.profile().name() + ", " + core::format_value(sc.t_final) + " s" +
          ", start " + std::string(sim::to_string(sc.start.value_or(sim::StartMode::kSteady))) +
          ", " + std::string(core::name_of(kRealizationNames, sc.realization)) +
          " realization, sample period " + core::format_value(sc.sample_period) + " s" +
          ", solver " + integrator_text(scenario, nonlinear.random_grade_per_sample),
      nonlinear.random_grade_per_sample
          ? "grade: a random grade per sample (the paper's spectrum), seeded from (seed, index)"
          : "grade: " + scenario.grade().description() + " for every sample",
      "IAE = int |v_ref - V| dt (m), ISE = int (v_ref - V)^2 dt (m^2/s) from the quadrature "
      "states; statistics over the runs that finished ok (infeasible starts, divergence and "
      "solver failures are counted, not errors); numpy-linear percentiles",
  };
  return r;
}

}  // namespace hevctl::study
