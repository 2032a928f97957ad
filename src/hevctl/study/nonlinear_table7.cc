// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/nonlinear_table7.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "hevctl/lti/frequency.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/plant/trim.h"
#include "hevctl/robust/hinf.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/study/hinf_figures.h"
#include "hevctl/study/paper_figures.h"

namespace hevctl::study {

namespace {

// The paper's drive profile at a constant 10° grade from the trim of 20 m/s, sampled at 1 ms
// (simulate's defaults: Dormand-Prince at rtol 1e-6).
Scenario table7_scenario() { return Scenario{}; }

}  // namespace

TrimHinfDesign trim_hinf_design() {
  TrimHinfDesign d;
  const plant::HevModel model(plant::nominal_parameters());
  // The trim: the drive profile's start speed (m/s) on the constant grade of Fig. 2 (deg).
  const double trim_speed = plant::paper_value("drive_profile.speeds[0]");
  const double trim_grade_deg = plant::paper_value("road.beta_deg");
  const plant::TrimResult trim =
      plant::trim(model, trim_speed, trim_grade_deg * std::numbers::pi / 180.0);
  if (!trim.feasible()) {
    d.message = "no trim at 20 m/s, 10 deg: " + trim.message;
    return d;
  }
  d.plant = plant::linearize(model, plant::Subsystem::kPlant, plant::trim_point(trim),
                             plant::LinearizationMethod::kCentral)
                .tf;
  const lti::TransferFunction g_n = plant::paper_transfer_function("G_N");
  const lti::TransferFunction c_hinf = plant::paper_transfer_function("C_hinf");
  const lti::StabilityMargins m = lti::stability_margins(c_hinf * g_n);
  d.crossover_rad_s = m.gain_crossover;
  const std::complex<double> jw(0.0, d.crossover_rad_s);
  d.origin_gain_at_crossover = std::abs(g_n(jw));
  d.trim_gain_at_crossover = std::abs(d.plant(jw));
  d.origin_dcgain = g_n.dcgain();
  d.trim_dcgain = d.plant.dcgain();
  const robust::HinfoptResult r = robust::hinfopt(d.plant, paper_weights());
  d.ok = r.status == robust::HinfStatus::kOk;
  d.message = r.message;
  if (d.ok) {
    d.gamma = 1.0 / r.vartheta;
    d.controller = r.controller;
  }
  return d;
}

NonlinearTable7Result nonlinear_table7(const NonlinearTable7Options& options) {
  NonlinearTable7Result out;
  out.scenario = table7_scenario();
  out.trim = trim_hinf_design();
  struct Case {
    const char* id;
    const char* label;
    const char* spec;
  };
  const Case cases[] = {{"P", "P 1e-4 (Table 7)", "gain:1e-4"},
                        {"P682", "P 6.82e-5 (Routh r0)", "gain:6.82e-5"},
                        {"Hinf", "H-inf eq (56)", "paper:C_hinf"}};
  std::vector<std::pair<NonlinearControllerStudy, ControllerSpec>> runs_to_do;
  for (const Case& c : cases) {
    NonlinearControllerStudy s;
    s.id = c.id;
    s.label = c.label;
    s.spec = c.spec;
    runs_to_do.emplace_back(std::move(s), parse_controller_spec(c.spec));
  }
  if (out.trim.ok) {
    NonlinearControllerStudy s;
    s.id = "hinf_trim";
    s.label = "H-inf at the trim";
    s.spec = "mixsyn(W1, W2, W3) on the plant linearized at 20 m/s, 10 deg";
    ControllerSpec spec;
    spec.text = "hinf_trim";
    spec.family = ControllerFamily::kLti;
    spec.law = out.trim.controller;
    spec.source = "the paper's weights on the trim linearization (hinfopt emulation)";
    runs_to_do.emplace_back(std::move(s), std::move(spec));
  }

  const char* columns[] = {"lower", "nominal", "upper"};
  // Every (controller, column) run is independent: in parallel, results by index.
  std::vector<PreparedScenario> sampled;
  std::vector<PreparedScenario> continuous;
  for (const auto& [study, spec] : runs_to_do) {
    Scenario s = out.scenario;
    s.controller = spec;
    sampled.emplace_back(s, spec);
    s.realization = Realization::kContinuous;
    s.solver = SolverChoice::kCvode;
    continuous.emplace_back(s, spec);
  }
  const std::size_t n_runs = runs_to_do.size() * 3;
  std::vector<sim::ClosedLoopResult> runs(n_runs);
  robust::parallel_for(n_runs, options.threads, [&](std::size_t i) {
    runs[i] = sampled[i / 3].run(plant::parameters_from_spec(columns[i % 3])).result;
  });
  MonteCarloOptions mc;
  mc.samples = options.monte_carlo_samples;
  mc.seed = options.seed;
  mc.threads = options.threads;
  for (std::size_t k = 0; k < runs_to_do.size(); ++k) {
    NonlinearControllerStudy s = std::move(runs_to_do[k].first);
    for (std::size_t c = 0; c < 3; ++c)
      s.columns.push_back({columns[c], std::move(runs[3 * k + c])});
    s.monte_carlo = nonlinear_monte_carlo(continuous[k], mc);
    out.controllers.push_back(std::move(s));
  }
  return out;
}

Figure nonlinear_table7_figure(const NonlinearTable7Result& result) {
  Figure f = make_figure(
      "nonlinear-table7", "",
      "Table 7's controllers on the nonlinear plant (single loop, nominal, 10 deg grade)",
      "The P controllers (1e-4, 6.82e-5) and the H-infinity controller of eq (56), designed on "
      "G_N (linmod at the origin, eq 28), drive the nonlinear HEV model through the armature "
      "voltage on the paper's drive profile, from the trim of 20 m/s on a 10 deg grade, sampled "
      "at 1 ms. At the trim the plant's gain near crossover is hundreds of times smaller than "
      "G_N's, so these gains barely move the vehicle; the H-infinity design with the same "
      "weights on the trim linearization is shown beside them. Beyond the paper.");
  FigurePanel speed = make_panel("(a) speed", "time t (s)", "speed V (m/s)");
  FigurePanel voltage =
      make_panel("(b) armature voltage", "time t (s)", "armature voltage e_a (V)");
  bool reference = false;
  int color = 1;
  for (const NonlinearControllerStudy& c : result.controllers) {
    for (const NonlinearColumnRun& run : c.columns) {
      if (run.column != "nominal") continue;
      const sim::Trajectory& t = run.result.trajectory;
      if (!reference) {
        speed.series.push_back({"reference v_ref", t.t, t.v_ref, SeriesStyle::kDashed, 0});
        reference = true;
      }
      speed.series.push_back({c.label, t.t, t.v, SeriesStyle::kLine, color});
      voltage.series.push_back({c.label, t.t, t.e_a, SeriesStyle::kLine, color});
      ++color;
    }
  }
  f.panels.push_back(std::move(speed));
  f.panels.push_back(std::move(voltage));
  return f;
}

Figure nonlinear_table7_monte_carlo_figure(const NonlinearTable7Result& result) {
  Figure f;
  f.id = "nonlinear-table7-mc";
  f.title = "Nonlinear Monte Carlo over Table 1's box: IAE of Table 7's controllers";
  const std::size_t n =
      result.controllers.empty() ? 0 : result.controllers.front().monte_carlo.samples.size();
  f.caption = std::to_string(n) +
              " uniform samples of Table 1's box per controller (seed 1), each run on the "
              "nonlinear plant in the single loop (continuous realization), paper profile, 10 "
              "deg grade; histograms of IAE over the runs that finished (30 bins). Beyond the "
              "paper.";
  int color = 1;
  for (const NonlinearControllerStudy& c : result.controllers) {
    std::vector<double> iae;
    for (const NonlinearSample& s : c.monte_carlo.samples)
      if (s.ok) iae.push_back(s.iae);
    FigurePanel p = make_panel(c.label, "IAE (m)", "samples (count)");
    FigureSeries h = histogram_series(iae, 30, "");
    h.color = color++;
    p.series.push_back(std::move(h));
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace hevctl::study
