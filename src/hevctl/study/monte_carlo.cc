// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/sim/profiles.h"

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
              ": sample i uses SplitMix64 stream mix64(mix64(seed) + i); "
              "results do not depend on the thread count");
  return a;
}

}  // namespace

LtiMonteCarloResult lti_monte_carlo(const lti::TransferFunction& controller,
                                    const MonteCarloOptions& options) {
  if (options.samples == 0) {
    throw std::invalid_argument("montecarlo: the number of samples must be positive, got 0");
  }
  if (!controller.is_proper()) {
    throw std::invalid_argument("montecarlo: the controller " + controller.to_string() +
                                " is improper");
  }
  LtiMonteCarloResult r;
  const std::vector<robust::ParameterVector> points =
      robust::sample_box(r.box, options.scheme, options.samples, options.seed);
  r.samples.resize(points.size());
  std::atomic<std::size_t> done{0};
  robust::parallel_for(points.size(), options.threads, [&](std::size_t i) {
    r.samples[i].x = points[i];
    r.samples[i].figures = loop_figures(sampled_plant(parameters_at(r.box, points[i])), controller);
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (options.progress) options.progress(d, points.size());
  });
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

NonlinearSample run_nonlinear(const plant::Parameters& p, const NonlinearOptions& o) {
  NonlinearSample s;
  const control::PiTuning pi = control::tune_throttle_pi(p);
  if (pi.status != control::TuningStatus::kOk) {
    s.status = "pi-tuning-failed";
    return s;
  }
  const plant::HevModel model(p);
  control::PidController outer(control::paper_pid_parameters());
  control::PidController inner(control::pi_parameters(pi));
  sim::ClosedLoopOptions co;
  co.integrator.method = o.integrator;
  co.integrator.rk4.step = o.rk4_step;
  co.integrator.cvode.rtol = o.cvode_rtol;
  co.log_every = 1000;
  const sim::ClosedLoopResult r =
      sim::simulate_cascade(model, &outer, inner, sim::paper_drive_profile(),
                            sim::GradeProfile::constant_deg(o.grade_deg), co);
  s.ok = r.status == sim::RunStatus::kOk;
  s.status = std::string(sim::to_string(r.status));
  if (s.ok) {
    s.iae = r.integral.iae;
    s.ise = r.integral.ise;
  }
  return s;
}

}  // namespace

NonlinearMonteCarloResult nonlinear_monte_carlo(const MonteCarloOptions& options,
                                                const NonlinearOptions& nonlinear) {
  if (options.samples == 0) {
    throw std::invalid_argument("montecarlo: the number of samples must be positive, got 0");
  }
  if (!(nonlinear.rk4_step > 0.0) || !(nonlinear.cvode_rtol > 0.0) ||
      !std::isfinite(nonlinear.grade_deg)) {
    throw std::invalid_argument("montecarlo: bad nonlinear options (rk4 step " +
                                std::to_string(nonlinear.rk4_step) + " s, rtol " +
                                std::to_string(nonlinear.cvode_rtol) + ", grade " +
                                std::to_string(nonlinear.grade_deg) + " deg)");
  }
  NonlinearMonteCarloResult r;
  const std::vector<robust::ParameterVector> points =
      robust::sample_box(r.box, options.scheme, options.samples, options.seed);
  r.samples.resize(points.size());
  std::atomic<std::size_t> done{0};
  robust::parallel_for(points.size(), options.threads, [&](std::size_t i) {
    r.samples[i] = run_nonlinear(parameters_at(r.box, points[i]), nonlinear);
    r.samples[i].x = points[i];
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (options.progress) options.progress(d, points.size());
  });
  std::vector<double> iae, ise;
  bool have_worst = false;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const NonlinearSample& s = r.samples[i];
    if (!s.ok) continue;
    ++r.ok_count;
    iae.push_back(s.iae);
    ise.push_back(s.ise);
    if (!have_worst || s.iae > r.samples[r.worst_index].iae) {
      r.worst_index = i;
      have_worst = true;
    }
  }
  r.ok_fraction = static_cast<double>(r.ok_count) / static_cast<double>(r.samples.size());
  r.iae = robust::summarize(iae);
  r.ise = robust::summarize(ise);
  r.nominal = run_nonlinear(plant::nominal_parameters(), nonlinear);
  r.assumptions = {
      "per sample p (Table 1 box, " + std::string(robust::to_string(options.scheme)) + ", seed " +
          std::to_string(options.seed) +
          "): the nonlinear HevModel(p) (default HevOptions), outer PID Kp 9 Ki 0.1 Kd 0.3 "
          "(paper_pid_parameters), inner PI tune_throttle_pi(p) (lambda rule, PM 70 deg, 12 V), "
          "sampled at 1 ms, paper drive profile 20 s, steady start at its trim",
      "constant grade " + std::to_string(nonlinear.grade_deg) + " deg; integrator " +
          std::string(sim::to_string(nonlinear.integrator)) +
          (nonlinear.integrator == sim::IntegratorMethod::kRk4
               ? " step " + std::to_string(nonlinear.rk4_step) + " s"
               : " rtol " + std::to_string(nonlinear.cvode_rtol)),
      "IAE = int |v_ref - V| dt (m), ISE = int (v_ref - V)^2 dt (m^2/s) from the quadrature "
      "states; statistics over the runs that finished ok (infeasible starts, divergence and "
      "solver failures are counted, not errors); numpy-linear percentiles",
  };
  return r;
}

}  // namespace hevctl::study
