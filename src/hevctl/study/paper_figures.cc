// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/paper_figures.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/reference_model.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

namespace {

constexpr const char* kParameterSetLabels[] = {"lower", "nominal", "upper"};

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v);
  for (double& x : out) x *= factor;
  return out;
}

constexpr const char* kTime = "time t (s)";
constexpr const char* kSpeed = "speed V (m/s)";

std::string status_suffix(const sim::ClosedLoopResult& r) {
  return r.status == sim::RunStatus::kOk ? std::string()
                                         : " (" + std::string(sim::to_string(r.status)) + ")";
}

}  // namespace

// --- runs -----------------------------------------------------------------------------------

sim::ClosedLoopResult fig7_throttle_tracking_run() {
  Scenario sc;
  sc.profile.kind = ProfileSpec::Kind::kThrottleSine;  // the throttle-only loop
  sc.grade.kind = GradeSpec::Kind::kNone;
  sc.start = sim::StartMode::kStanding;
  sc.t_final = 6.0;
  ScenarioOverrides overrides;
  overrides.log_every = 5;
  const ControllerSpec controller = sc.controller;  // no speed law in this loop
  return PreparedScenario(std::move(sc), controller, std::move(overrides)).run().result;
}

// --- the paper's figures ----------------------------------------------------------------------

Figure fig6c_figure(const FrequencyFigure& data) {
  Figure f = make_figure(
      "fig06c-singular-values", "6(c)",
      "Singular values of the nominal and perturbed plants and the inverse weights",
      "sigma_max of G_N (eq 28), G_L (eq 29), G_U (eq 30) and of 1/W1, 1/W3 (eq 55) in dB. "
      "The sensitivity must lie below 1/W1 and the complementary sensitivity below 1/W3.");
  FigurePanel p = make_panel("", "frequency w (rad/s)", "singular value (dB)", true);
  int color = 0;
  for (const FrequencySeries& s : data.series) {
    const bool weight = s.name.rfind("1/", 0) == 0;
    p.series.push_back(make_series(s.name, data.omega, s.magnitude_db,
                                   weight ? SeriesStyle::kDashed : SeriesStyle::kLine, color++));
  }
  f.panels.push_back(std::move(p));
  return f;
}

Figure fig7_figure(const sim::ClosedLoopResult& run) {
  Figure f = make_figure(
      "fig07-throttle-tracking", "7",
      "Throttle-angle tracking of the inner PI loop" + status_suffix(run),
      "The inner loop alone (PI tuned on the nominal eq 16, phase margin 70 deg, 1-ms "
      "sampling) tracking hevctl's sinusoidal reference 0.75 + 0.7 sin(pi t - pi/2) rad; the "
      "paper does not give its sinusoid or its PI gains (docs/paper-notes.md).");
  const sim::Trajectory& tr = run.trajectory;
  FigurePanel a = make_panel("(a) throttle angle", kTime, "throttle angle (rad)");
  a.series.push_back(
      make_series("reference theta_ref", tr.t, tr.theta_ref, SeriesStyle::kDashed, 0));
  a.series.push_back(make_series("throttle theta", tr.t, tr.theta, SeriesStyle::kLine, 1));
  FigurePanel b = make_panel("(b) armature voltage", kTime, "armature voltage e_a (V)");
  b.series.push_back(make_series("e_a", tr.t, tr.e_a, SeriesStyle::kLine, 2));
  f.panels.push_back(std::move(a));
  f.panels.push_back(std::move(b));
  return f;
}

namespace {

FigurePanel speed_panel(const std::string& title, const std::vector<FuzzyRun>& runs) {
  FigurePanel p = make_panel(title, kTime, kSpeed);
  if (!runs.empty()) {
    const sim::Trajectory& tr = runs[1].result.trajectory;
    p.series.push_back(make_series("reference", tr.t, tr.v_ref, SeriesStyle::kDashed, 7));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const sim::Trajectory& tr = runs[i].result.trajectory;
    p.series.push_back(
        make_series(std::string(kParameterSetLabels[i]) + status_suffix(runs[i].result), tr.t, tr.v,
                    SeriesStyle::kLine, static_cast<int>(i)));
  }
  return p;
}

constexpr const char* kFuzzyScenario =
    "Nonlinear cascade: the paper's drive profile, constant 10 deg grade, steady start at the "
    "trim of 20 m/s, inner PI tuned on the nominal throttle, 1-ms sampling, Bogacki-Shampine rtol "
    "1e-3, "
    "at Table 1's lower, nominal and upper columns.";

}  // namespace

Figure fig8_figure(const FuzzyColumnRuns& runs) {
  Figure f = make_figure("fig08-pid-speed", "8",
                         "Speed response with the paper's PID (Kp 9, Ki 0.1, Kd 0.3)",
                         std::string(kFuzzyScenario) + " The numbers are Table 4's PID row.");
  f.panels.push_back(speed_panel("", runs.pid));
  FigurePanel th = make_panel("throttle angle (nominal)", kTime, "throttle angle theta (rad)");
  const sim::Trajectory& tr = runs.pid[1].result.trajectory;
  th.series.push_back(make_series("theta_ref", tr.t, tr.theta_ref, SeriesStyle::kDashed, 0));
  th.series.push_back(make_series("theta", tr.t, tr.theta, SeriesStyle::kLine, 1));
  f.panels.push_back(std::move(th));
  return f;
}

Figure fig9_figure(const FuzzyColumnRuns& runs) {
  Figure f = make_figure(
      "fig09-stf-pid-speed", "9", "Speed response with the self-tuning fuzzy PID",
      std::string(kFuzzyScenario) +
          " Lower panel: the normalized gains K'_p, K'_i, K'_d (eq 32) of the nominal run.");
  f.panels.push_back(speed_panel("", runs.stf_pid));
  FigurePanel g = make_panel("fuzzy gains (nominal)", kTime, "normalized gain K' (1)");
  const FuzzyRun& n = runs.stf_pid[1];
  g.series.push_back(make_series("K'_p", n.t, n.kp_normalized, SeriesStyle::kLine, 0));
  g.series.push_back(make_series("K'_i", n.t, n.ki_normalized, SeriesStyle::kLine, 1));
  g.series.push_back(make_series("K'_d", n.t, n.kd_normalized, SeriesStyle::kDashed, 2));
  g.y_range = std::pair{-0.05, 1.05};
  f.panels.push_back(std::move(g));
  return f;
}

Figure fig10_figure(const FuzzyColumnRuns& runs) {
  Figure f =
      make_figure("fig10-pid-vs-stf-pid", "10", "PID and STF-PID at the nominal parameters",
                  std::string(kFuzzyScenario) + " Nominal column only; lower panel: speed error.");
  const sim::Trajectory& pid = runs.pid[1].result.trajectory;
  const sim::Trajectory& stf = runs.stf_pid[1].result.trajectory;
  FigurePanel p = make_panel("", kTime, kSpeed);
  p.series.push_back(make_series("reference", pid.t, pid.v_ref, SeriesStyle::kDashed, 7));
  p.series.push_back(make_series("PID", pid.t, pid.v, SeriesStyle::kLine, 0));
  p.series.push_back(make_series("STF-PID", stf.t, stf.v, SeriesStyle::kLine, 1));
  FigurePanel e = make_panel("", kTime, "speed error v_ref - V (m/s)");
  std::vector<double> e_pid(pid.t.size());
  std::vector<double> e_stf(stf.t.size());
  for (std::size_t i = 0; i < pid.t.size(); ++i) e_pid[i] = pid.v_ref[i] - pid.v[i];
  for (std::size_t i = 0; i < stf.t.size(); ++i) e_stf[i] = stf.v_ref[i] - stf.v[i];
  e.series.push_back(make_series("PID", pid.t, e_pid, SeriesStyle::kLine, 0));
  e.series.push_back(make_series("STF-PID", stf.t, e_stf, SeriesStyle::kLine, 1));
  f.panels.push_back(std::move(p));
  f.panels.push_back(std::move(e));
  return f;
}

namespace {

constexpr const char* kMrasScenario =
    "SM-MRAS (eqs 34-51, k = 2e10, M = 0.01, sign switching) outside the tuned inner PI; the "
    "paper's drive profile, constant 10 deg grade, steady start, 1-ms sampling, CVODE.";

}  // namespace

Figure fig11_figure(const std::vector<MrasFigureRun>& runs) {
  Figure f = make_figure(
      "fig11-sm-mras-speed", "11", "SM-MRAS speed response for RM-1 and RM-2",
      std::string(kMrasScenario) +
          " y_m is the reference model's output (Table 3), V the vehicle speed at Table 1's "
          "lower, nominal and upper columns.");
  for (const char* model : {"rm1", "rm2"}) {
    FigurePanel p = make_panel(std::string(model == std::string_view("rm1") ? "(a) " : "(b) ") +
                                   std::string(control::paper_reference_model_names(model).label),
                               kTime, kSpeed);
    bool first = true;
    int color = 0;
    for (const MrasFigureRun& r : runs) {
      if (r.model != model) continue;
      const MrasSeries& s = r.run.series;
      if (first && r.column == plant::to_string(plant::TableColumn::kNominal)) {
        p.series.push_back(make_series("reference r", s.t, s.reference, SeriesStyle::kDashed, 7));
        p.series.push_back(
            make_series("model output y_m", s.t, s.model_output, SeriesStyle::kLine, 6));
        first = false;
      }
      p.series.push_back(make_series("V, " + r.column + status_suffix(r.run.loop), s.t, s.speed,
                                     SeriesStyle::kLine, color++));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

std::vector<MrasFigureRun> fig12_random_grade_runs(std::uint64_t seed, unsigned threads) {
  MrasScenario scenario;
  scenario.grade = sim::GradeProfile::random(seed);
  std::vector<MrasFigureRun> runs(2);
  robust::parallel_for(2, threads, [&](std::size_t k) {
    const char* model = k == 0 ? "rm1" : "rm2";
    runs[k] = {
        model, "nominal",
        run_sm_mras(plant::nominal_parameters(),
                    control::paper_sm_mras_options(model, scenario.sample_period), scenario)};
  });
  return runs;
}

Figure fig12_figure(const std::vector<MrasFigureRun>& runs,
                    const std::vector<MrasFigureRun>& random_grade_runs) {
  Figure f = make_figure(
      "fig12-adaptation-error", "12", "Adaptation error y_m - V and road grade",
      std::string(kMrasScenario) +
          " Nominal parameters. (a) under the constant 10 deg grade of Tables 4-6; (b) under "
          "the paper's random grade (variance pi/10 rad^2, clipped to Table 1's +-30 deg, "
          "seed 1; its spectrum is hevctl's choice, sim/profiles.h), shown in (c).");
  FigurePanel e = make_panel("(a) adaptation error, constant 10 deg grade", kTime, "y_m - V (m/s)");
  FigurePanel er = make_panel("(b) adaptation error, random grade", kTime, "y_m - V (m/s)");
  FigurePanel g = make_panel("(c) random road grade", kTime, "grade beta (deg)");
  int color = 0;
  for (const MrasFigureRun& r : runs) {
    if (r.column != "nominal") continue;
    const MrasSeries& s = r.run.series;
    const std::string name(control::paper_reference_model_names(r.model).label);
    e.series.push_back(make_series(name + status_suffix(r.run.loop), s.t, s.adaptation_error,
                                   SeriesStyle::kLine, color++));
  }
  color = 0;
  for (const MrasFigureRun& r : random_grade_runs) {
    const MrasSeries& s = r.run.series;
    const std::string name(control::paper_reference_model_names(r.model).label);
    er.series.push_back(make_series(name + status_suffix(r.run.loop), s.t, s.adaptation_error,
                                    SeriesStyle::kLine, color));
    if (color == 0) g.series.push_back(make_series("beta", s.t, scaled(s.grade, kDegPerRad)));
    ++color;
  }
  f.panels.push_back(std::move(e));
  f.panels.push_back(std::move(er));
  f.panels.push_back(std::move(g));
  return f;
}

Figure uncertain_step_figure(const UncertainLoopCurves& curves, const std::string& paper_number,
                             const std::string& id, const std::string& controller_label) {
  Figure f = make_figure(
      id, paper_number, "Step response of the uncertain system with " + controller_label,
      std::to_string(curves.step.size()) +
          " uniform samples of Table 1's box (seed 1; the samples of Table 7 'Uncertain'), "
          "plant eq (16) x eq (27) with J, B from eq (6); closed-loop unit step of "
          "C P/(1 + C P).");
  FigurePanel p = make_panel("", kTime, "speed V (m/s per m/s)");
  const std::vector<double> t = to_std_vector(curves.t);
  for (std::size_t i = 0; i < curves.step.size(); ++i) {
    p.series.push_back(make_series(i == 0 ? "samples" : "", t, to_std_vector(curves.step[i]),
                                   SeriesStyle::kLine, 0));
  }
  f.panels.push_back(std::move(p));
  return f;
}

Figure uncertain_bode_figure(const UncertainLoopCurves& curves, const std::string& paper_number,
                             const std::string& id, const std::string& controller_label) {
  Figure f =
      make_figure(id, paper_number, "Bode plot of the uncertain loop with " + controller_label,
                  "Open loop L = C P over the same " + std::to_string(curves.step.size()) +
                      " samples as the step figure (phase unwrapped).");
  FigurePanel m = make_panel("(a) magnitude", "frequency w (rad/s)", "|L(jw)| (dB)", true);
  FigurePanel ph = make_panel("(b) phase", "frequency w (rad/s)", "arg L(jw) (deg)", true);
  const std::vector<double> w = to_std_vector(curves.omega);
  for (std::size_t i = 0; i < curves.magnitude_db.size(); ++i) {
    const std::string label = i == 0 ? "samples" : "";
    m.series.push_back(
        make_series(label, w, to_std_vector(curves.magnitude_db[i]), SeriesStyle::kLine, 0));
    ph.series.push_back(
        make_series(label, w, to_std_vector(curves.phase_deg[i]), SeriesStyle::kLine, 0));
  }
  f.panels.push_back(std::move(m));
  f.panels.push_back(std::move(ph));
  return f;
}

Figure fig17_figure(const Fig17Data& data) {
  Figure f = make_figure(
      "fig17-reduced-controllers", "17",
      "Singular values of the original and reduced H-infinity controllers",
      "C56 is eq (56); C_ours our hinfopt controller on eqs (28), (55); C_r2, C_r1, C_r0 the "
      "Routh-table reductions of eq (56) (Appendix). Lower panel: the loops with G_N.");
  FigurePanel c = make_panel("(a) controllers", "frequency w (rad/s)", "singular value (dB)", true);
  FigurePanel l = make_panel("(b) loops G_N C", "frequency w (rad/s)", "singular value (dB)", true);
  int cc = 0;
  int lc = 0;
  for (const FrequencySeries& s : data.figure.series) {
    const bool loop = s.name.rfind("G_N*", 0) == 0;
    const bool reduced = s.name.find("_r") != std::string::npos;
    FigurePanel& p = loop ? l : c;
    int& color = loop ? lc : cc;
    p.series.push_back(make_series(s.name, data.figure.omega, s.magnitude_db,
                                   reduced ? SeriesStyle::kDashed : SeriesStyle::kLine, color++));
  }
  f.panels.push_back(std::move(c));
  f.panels.push_back(std::move(l));
  return f;
}

// --- beyond the paper -------------------------------------------------------------------------

FigureSeries histogram_series(const std::vector<double>& values, int bins, std::string label) {
  if (bins < 1) throw std::invalid_argument("histogram_series: bins must be >= 1");
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  FigureSeries s;
  s.label = std::move(label);
  s.style = SeriesStyle::kBoxes;
  if (finite.empty()) return s;
  const auto [lo_it, hi_it] = std::minmax_element(finite.begin(), finite.end());
  double lo = *lo_it;
  double hi = *hi_it;
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    lo -= 0.5;
    hi += 0.5;
    bins = 1;
  }
  const double width = (hi - lo) / bins;
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  for (double v : finite) {
    auto k = static_cast<std::size_t>((v - lo) / width);
    k = std::min(k, counts.size() - 1);
    counts[k] += 1.0;
  }
  for (int k = 0; k < bins; ++k) s.x.push_back(lo + (k + 0.5) * width);
  s.y = std::move(counts);
  return s;
}

Figure monte_carlo_histogram_figure(const LtiMonteCarloResult& result, const std::string& id,
                                    const std::string& controller_label) {
  Figure f = make_figure(
      id, "", "Monte Carlo over Table 1's box: " + controller_label,
      std::to_string(result.samples.size()) + " uniform samples of Table 1's box (seed 1), " +
          std::to_string(result.stable_count) +
          " with a stable loop; histograms over the stable ones (30 bins). Beyond the paper, "
          "which draws 20 (Table 7).");
  const struct {
    const char* title;
    const char* xlabel;
    double LoopFigures::*field;
  } panels[] = {{"(a) overshoot", "overshoot OS (%)", &LoopFigures::overshoot_pct},
                {"(b) settling time", "settling time ST, 2 % (s)", &LoopFigures::settling_time_s},
                {"(c) gain margin", "gain margin GM (dB)", &LoopFigures::gain_margin_db},
                {"(d) phase margin", "phase margin PM (deg)", &LoopFigures::phase_margin_deg}};
  int color = 0;
  for (const auto& spec : panels) {
    std::vector<double> v;
    v.reserve(result.samples.size());
    for (const LtiSample& s : result.samples)
      if (s.figures.stable) v.push_back(s.figures.*spec.field);
    FigurePanel p = make_panel(spec.title, spec.xlabel, "samples (count)");
    FigureSeries h = histogram_series(v, 30, "");
    h.color = color++;
    p.series.push_back(std::move(h));
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure physical_box_figure(const std::vector<PhysicalBoxResult>& cases) {
  Figure f = make_figure(
      "physical-box-worst-case", "", "Least stable closed loop over the physical parameter box",
      "For each loop: the closed-loop unit-step response at Table 1 nominal and at the point of "
      "the physical box (J, B derived from eq 6) with the largest closed-loop spectral "
      "abscissa, found over every vertex, 4096 Sobol' samples and compass searches. Beyond the "
      "paper, whose Kharitonov analysis bounds the polynomial coefficients instead.");
  const plant::Parameters nominal = plant::nominal_parameters();
  const lti::TransferFunction nominal_plant =
      plant::paper_plant_transfer_function(nominal, plant::derived_lumped_mechanics(nominal));
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(601, 0.0, 300.0);
  for (const PhysicalBoxResult& c : cases) {
    char title[160];
    std::snprintf(title, sizeof title, "%s: worst spectral abscissa %.4g 1/s (nominal %.4g 1/s)",
                  c.controller_label.c_str(), c.worst_spectral_abscissa,
                  c.nominal_spectral_abscissa);
    FigurePanel p = make_panel(title, kTime, "speed V (m/s per m/s)");
    const lti::TransferFunction* plants[] = {&nominal_plant, &c.worst_plant};
    for (int which = 0; which < 2; ++which) {
      const lti::StateSpace closed =
          lti::ss(lti::feedback(c.controller * *plants[which], lti::TransferFunction(1.0)));
      std::vector<double> y(static_cast<std::size_t>(t.size()));
      for (Eigen::Index k = 0; k < t.size(); ++k)
        y[static_cast<std::size_t>(k)] = lti::step_value(closed, t(k));
      p.series.push_back(make_series(which == 0 ? "nominal" : "worst point", to_std_vector(t), y,
                                     which == 0 ? SeriesStyle::kDashed : SeriesStyle::kLine,
                                     which));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure hinfopt_trace_figure(const robust::HinfoptResult& result) {
  Figure f = make_figure(
      "hinfopt-trace", "", "hinfopt's bisection on vartheta = 1/gamma",
      "Each iteration of the hinfopt emulation (SB10FD at gamma = 1/vartheta, then the "
      "closed-loop stability and bounded-real-lemma checks) on eqs (28), (55). The paper "
      "reports vartheta = 0.76563 at iteration 7 of 9.");
  FigurePanel p = make_panel("", "iteration", "vartheta = 1/gamma (1)");
  FigureSeries ok = make_series("feasible", {}, {}, SeriesStyle::kPoints, 2);
  FigureSeries bad = make_series("infeasible", {}, {}, SeriesStyle::kPoints, 1);
  FigureSeries all = make_series("trial", {}, {}, SeriesStyle::kLine, 7);
  for (const robust::HinfoptIterate& it : result.iterations) {
    FigureSeries& s = it.feasible ? ok : bad;
    s.x.push_back(it.iteration);
    s.y.push_back(it.vartheta);
    all.x.push_back(it.iteration);
    all.y.push_back(it.vartheta);
  }
  p.series.push_back(std::move(all));
  p.series.push_back(std::move(ok));
  p.series.push_back(std::move(bad));
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace hevctl::study
