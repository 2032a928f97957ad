// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/standard_cycles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "hevctl/core/format.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/sim/drive_quality.h"
#include "hevctl/study/nonlinear_table7.h"

namespace hevctl::study {

namespace {

constexpr const char* kCycleColumns[] = {"nominal", "lower", "upper"};
constexpr sim::DriveCycle kStandardCycles[] = {sim::DriveCycle::kNedc, sim::DriveCycle::kWltc3b,
                                               sim::DriveCycle::kFtp75};

// The trajectory at whole seconds (the figure's points): the logged rows whose time is within
// half a log step of an integer.
sim::Trajectory whole_seconds(const sim::Trajectory& t) {
  sim::Trajectory out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::abs(t.t[i] - std::round(t.t[i])) > 1e-6) continue;
    out.push_back({t.t[i], t.v_ref[i], t.v[i], t.theta_ref[i], t.theta[i], t.i_a[i], t.e_a[i],
                   t.F_e[i], t.beta[i]});
  }
  return out;
}

// EPA's band at t: [min v_T − tol, max v_T + tol] over [t − w, t + w] ∩ the target's span,
// the extremes taken on a 0.1 s grid (exact for 1-Hz and 10-Hz tables, whose knots lie on it).
std::pair<double, double> tolerance_band(const sim::ReferenceProfile& target, double t,
                                         double t_end, const sim::DriveQualityOptions& o) {
  double lo = target.value(t);
  double hi = lo;
  const int steps = static_cast<int>(std::lround(o.tolerance_window_s / 0.1));
  for (int k = -steps; k <= steps; ++k) {
    const double s = t + 0.1 * k;
    if (s < 0.0 || s > t_end) continue;
    const double v = target.value(s);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo - o.tolerance_mps, hi + o.tolerance_mps};
}

}  // namespace

StandardCyclesResult standard_cycles(const StandardCyclesOptions& options) {
  StandardCyclesResult out;
  out.scenario.grade.kind = GradeSpec::Kind::kNone;
  out.scenario.brake = std::nullopt;  // auto: friction, a drive cycle in the sampled loop
  const TrimHinfDesign trim = trim_hinf_design();
  if (!trim.ok) throw std::runtime_error("the trim H-infinity design failed: " + trim.message);
  out.lti_note =
      "hinf_trim: the paper's weights W1-W3 (eq 55) on the plant linearized at the "
      "trim of 20 m/s on 10 deg (central differences), hinfopt emulation, gamma " +
      core::format_number(trim.gamma, 4) + "; the best LTI controller on the nonlinear plant";
  out.controllers = {{"pid", "PID (Kp 9, Ki 0.1, Kd 0.3)"},
                     {"stf-pid", "STF-PID (Table 2)"},
                     {"sm-mras", "SM-MRAS (RM-1)"},
                     {"hinf_trim", "H-inf at the trim (single loop)"}};

  // The prepared scenarios, one per (cycle, controller); every (cycle, controller, column) run
  // is independent.
  std::vector<PreparedScenario> prepared;
  for (const sim::DriveCycle cycle : kStandardCycles) {
    StandardCycleStudy study;
    study.cycle = cycle;
    study.name = std::string(sim::to_string(cycle));
    study.target = sim::drive_cycle(cycle);
    study.t_final_s = options.t_final > 0.0
                          ? std::min(options.t_final, sim::cycle_info(cycle).duration_s)
                          : sim::cycle_info(cycle).duration_s;
    out.cycles.push_back(std::move(study));
    for (const auto& [id, label] : out.controllers) {
      Scenario s = out.scenario;
      s.profile.kind = ProfileSpec::Kind::kCycle;
      s.profile.cycle = cycle;
      if (options.t_final > 0.0) s.t_final = options.t_final;
      if (id == kTrimHinfId) {
        ControllerSpec spec;
        spec.text = std::string(kTrimHinfId);
        spec.family = ControllerFamily::kLti;
        spec.law = trim.controller;
        spec.source = "the paper's weights on the trim linearization (hinfopt emulation)";
        prepared.emplace_back(s, std::move(spec));
      } else {
        s.controller = parse_controller_spec(id);
        prepared.emplace_back(s);
      }
    }
  }
  const std::size_t per_cycle = out.controllers.size() * 3;
  const std::size_t n_runs = out.cycles.size() * per_cycle;
  std::vector<StandardCycleRun> runs(n_runs);
  robust::parallel_for(n_runs, options.threads, [&](std::size_t i) {
    const PreparedScenario& p = prepared[i / 3];
    const char* column = kCycleColumns[i % 3];
    const plant::Parameters parameters = plant::parameters_from_spec(column);
    ScenarioRun run = p.run(parameters);
    StandardCycleRun& r = runs[i];
    r.controller = p.scenario().controller.text;
    r.column = column;
    r.metrics = drive_metrics(p, run, parameters);
    r.result = std::move(run.result);
    // 180,000 logged rows a run: keep the figure's 1-s points of the nominal runs only.
    r.result.trajectory = i % 3 == 0 ? whole_seconds(r.result.trajectory) : sim::Trajectory{};
  });
  for (std::size_t i = 0; i < n_runs; ++i) {
    out.cycles[i / per_cycle].runs.push_back(std::move(runs[i]));
  }
  return out;
}

Figure cycle_tolerance_figure(sim::DriveCycle cycle, const sim::ReferenceProfile& target,
                              double t_final_s, const std::vector<CycleTrace>& traces) {
  const sim::CycleInfo info = sim::cycle_info(cycle);
  Figure f;
  f.id = "cycle-" + std::string(sim::to_string(cycle));
  f.title = info.name + ": target and EPA's tolerance band";
  const sim::DriveQualityOptions o;
  std::vector<double> t;
  std::vector<double> v_ref;
  std::vector<double> lo;
  std::vector<double> hi;
  std::vector<double> lo_offset;
  std::vector<double> hi_offset;
  const double t_end = t_final_s;
  for (double s = 0.0; s <= t_end + 1e-9; s += 1.0) {
    const double r = target.value(s);
    const auto [l, h] = tolerance_band(target, s, t_end, o);
    t.push_back(s);
    v_ref.push_back(r);
    lo.push_back(l);
    hi.push_back(h);
    lo_offset.push_back(l - r);
    hi_offset.push_back(h - r);
  }
  FigurePanel speed = make_panel("(a) speed", "time t (s)", "speed V (m/s)");
  // The cycle's range: a controller that runs away leaves through the top.
  speed.y_range = std::pair{-2.0, 1.15 * info.max_speed_mps};
  speed.series.push_back({"target v_ref", t, v_ref, SeriesStyle::kLine, 0});
  speed.series.push_back({"EPA band", t, lo, SeriesStyle::kDashed, 0});
  speed.series.push_back({"", t, hi, SeriesStyle::kDashed, 0});
  FigurePanel error = make_panel("(b) speed error and the band (dots: outside the band)",
                                 "time t (s)", "v - v_ref (m/s)");
  error.y_range = std::pair{-3.0, 3.0};  // ±3 m/s: the band is ±0.89 m/s and more on ramps
  error.series.push_back({"EPA band - v_ref", t, lo_offset, SeriesStyle::kDashed, 0});
  error.series.push_back({"", t, hi_offset, SeriesStyle::kDashed, 0});
  int color = 1;
  for (const CycleTrace& trace : traces) {
    const sim::Trajectory tr = whole_seconds(*trace.trajectory);
    std::vector<double> err(tr.size());
    std::vector<double> out_t;
    std::vector<double> out_err;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      err[i] = tr.v[i] - tr.v_ref[i];
      const auto [l, h] = tolerance_band(target, tr.t[i], t_end, o);
      if (tr.v[i] < l || tr.v[i] > h) {
        out_t.push_back(tr.t[i]);
        out_err.push_back(err[i]);
      }
    }
    speed.series.push_back({trace.label, tr.t, tr.v, SeriesStyle::kLine, color});
    error.series.push_back({trace.label, tr.t, err, SeriesStyle::kLine, color});
    if (!out_t.empty()) {
      error.series.push_back({"", out_t, out_err, SeriesStyle::kPoints, color});
    }
    ++color;
  }
  // The legends right of the axes, never over the traces (a cycle's fast phases come last,
  // where a key inside at the top right hid WLTC's 22-36 m/s extra-high phase), padded to one
  // width (gnuplot sizes a key by its longest label's characters) so that both panels' time
  // axes line up. The points outside the band carry their controller's colour and no label
  // of their own (the panel's title says what they are), so that the keys stay narrow.
  const auto longest = [](const FigurePanel& p) {
    std::size_t n = 0;
    for (const FigureSeries& s : p.series) n = std::max(n, s.label.size());
    return n;
  };
  const std::size_t width = std::max(longest(speed), longest(error));
  for (FigurePanel* p : {&speed, &error}) {
    p->key_position = "outside right top vertical width " + std::to_string(width - longest(*p));
  }
  f.panels.push_back(std::move(speed));
  f.panels.push_back(std::move(error));
  return f;
}

Figure standard_cycle_figure(const StandardCyclesResult& result, const StandardCycleStudy& cycle) {
  std::vector<CycleTrace> traces;
  for (const auto& [id, label] : result.controllers) {
    for (const StandardCycleRun& run : cycle.runs) {
      if (run.controller != id || run.column != "nominal") continue;
      traces.push_back({label, &run.result.trajectory});
    }
  }
  Figure f = cycle_tolerance_figure(cycle.cycle, cycle.target, cycle.t_final_s, traces);
  const sim::CycleInfo info = sim::cycle_info(cycle.cycle);
  f.id = "cycles-" + cycle.name;
  f.title = info.name + ": target, EPA's tolerance band and the controllers (nominal)";
  f.caption =
      "The " + info.name +
      " cycle driven from standstill on a level road at Table 1's nominal parameters, sampled "
      "at 1 ms, with the friction brake and standstill hold: the paper's PID, STF-PID and "
      "SM-MRAS in the cascade, and the H-infinity design on the trim linearization in the single "
      "loop. The band is EPA's: 2 mph (0.894 m/s) beyond the target's highest and lowest speed "
      "within +/-1 s. (b) shows v - v_ref and the band's offsets from v_ref; the points outside "
      "the band are marked (at the plotted 1-s points; the counted violations are checked on a "
      "0.01-s grid, study/drive_metrics.h). Both panels are clipped to the cycle's range and "
      "to +/-3 m/s: the SM-MRAS (sign switching, the paper's gains) saturates wide open within "
      "the first minutes and runs away to the vehicle's top speed (137.6 m/s), with or "
      "without the brake, and leaves through the top. Beyond the paper.";
  return f;
}

}  // namespace hevctl::study
