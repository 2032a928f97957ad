// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/command_figures.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <optional>
#include <utility>

#include "hevctl/core/format.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/study/hinf_figures.h"
#include "hevctl/study/paper_figures.h"
#include "hevctl/study/standard_cycles.h"

namespace hevctl::study {

namespace {

constexpr int kGrey = 7;   // the palette's slot for references
constexpr int kBlack = 6;  // marks

std::string num(double x, int digits = 4) { return core::format_number(x, digits); }

// The logged rows a time-series figure draws (kMaxFigureRows).
std::vector<std::size_t> figure_rows(std::size_t n) {
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  const std::size_t stride = (n + kMaxFigureRows - 1) / kMaxFigureRows;
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

std::vector<double> pick(const std::vector<double>& column, const std::vector<std::size_t>& rows,
                         double scale = 1.0) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t i : rows) out.push_back(scale * column[i]);
  return out;
}

std::string scenario_text(const PreparedScenario& p) {
  const Scenario& s = p.scenario();
  return "controller " + s.controller.text + " (" + std::string(sim::to_string(p.topology())) +
         " loop, " + std::string(core::name_of(kRealizationNames, s.realization)) + "), profile " +
         s.profile.text() + ", grade " + s.grade.text() + ", parameters " + s.params.text() + ", " +
         core::format_value(s.t_final) + " s";
}

// A curve of simulate's time figures: a column of trajectory.csv at the figure's rows, scaled
// (rad to deg) by `scale`.
struct TrajectoryCurve {
  const char* label;
  std::vector<double> sim::Trajectory::*column;
  double scale;
  SeriesStyle style;
  int color;
};

// One of simulate's figures of trajectory columns over time (one panel).
struct TrajectoryFigure {
  const char* id;
  const char* title;
  std::string paper_number;
  std::string caption_tail;  // after "hevctl simulate: <the scenario>"
  const char* ylabel;
  std::vector<TrajectoryCurve> curves;
};

// A vertical mark at x from y0 to y1 (two points).
FigureSeries vertical(std::string label, double x, double y0, double y1, SeriesStyle style,
                      int color) {
  return make_series(std::move(label), {x, x}, {y0, y1}, style, color);
}

// The span a step figure shows: to three settling times (or 1.5 peak times, 5 rise times),
// within the response's own horizon, which lti::step_response extends over slow tails.
double step_window(const lti::StepInfo& s, double t_end) {
  double w = 0.0;
  for (double x : {3.0 * s.settling_time, 1.5 * s.peak_time, 5.0 * s.rise_time})
    if (std::isfinite(x)) w = std::max(w, x);
  return w > 0.0 ? std::min(w, t_end) : t_end;
}

// The rows of a step response up to `window` (every one, or every k-th past kMaxFigureRows).
void step_rows(const lti::TimeResponse& r, double window, std::vector<double>& t,
               std::vector<double>& y) {
  Eigen::Index n = 0;
  while (n < r.t.size() && r.t(n) <= window) ++n;
  const std::size_t stride = (static_cast<std::size_t>(n) + kMaxFigureRows - 1) / kMaxFigureRows;
  for (Eigen::Index k = 0; k < n;
       k += static_cast<Eigen::Index>(std::max<std::size_t>(stride, 1))) {
    t.push_back(r.t(k));
    y.push_back(r.y(k, 0));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// simulate

std::vector<Figure> simulation_figures(const PreparedScenario& scenario,
                                       const sim::ClosedLoopResult& result) {
  const Scenario& sc = scenario.scenario();
  const sim::Trajectory& tr = result.trajectory;
  const std::vector<std::size_t> rows = figure_rows(tr.size());
  const std::vector<double> t = pick(tr.t, rows);
  const std::string what = scenario_text(scenario);
  std::string speed_number;  // the paper's Figs 8, 9 and 11 draw its profile
  if (sc.profile.kind == ProfileSpec::Kind::kPaper) {
    if (sc.controller.family == ControllerFamily::kPid) speed_number = "8";
    if (sc.controller.family == ControllerFamily::kStfPid) speed_number = "9";
    if (sc.controller.family == ControllerFamily::kSmMras) speed_number = "11";
  }
  const TrajectoryFigure time_figures[] = {
      {"fig-speed",
       "Vehicle speed and its reference",
       speed_number,
       ". The points are trajectory.csv's rows (every row up to " + std::to_string(kMaxFigureRows) +
           ", else every k-th and the last).",
       "speed V (m/s)",
       {{"reference v_ref", &sim::Trajectory::v_ref, 1.0, SeriesStyle::kDashed, kGrey},
        {"speed V", &sim::Trajectory::v, 1.0, SeriesStyle::kLine, 0}}},
      {"fig-throttle",
       "Throttle angle and its reference",
       sc.profile.kind == ProfileSpec::Kind::kThrottleSine ? "7" : "",
       ". theta and theta_ref of trajectory.csv (rad) in degrees; the single loop has no "
       "throttle reference.",
       "throttle angle theta (deg)",
       {{"reference theta_ref", &sim::Trajectory::theta_ref, kDegPerRad, SeriesStyle::kDashed,
         kGrey},
        {"throttle angle theta", &sim::Trajectory::theta, kDegPerRad, SeriesStyle::kLine, 1}}},
      {"fig-armature-voltage",
       "Armature voltage of the throttle's DC motor",
       "",
       ". e_a of trajectory.csv.",
       "armature voltage e_a (V)",
       {{"armature voltage e_a", &sim::Trajectory::e_a, 1.0, SeriesStyle::kLine, 2}}}};
  std::vector<Figure> out;
  for (const TrajectoryFigure& spec : time_figures) {
    Figure f = make_figure(spec.id, spec.paper_number, spec.title,
                           "hevctl simulate: " + what + spec.caption_tail);
    FigurePanel p = make_panel("", "time t (s)", spec.ylabel);
    for (const TrajectoryCurve& c : spec.curves) {
      p.series.push_back(
          make_series(c.label, t, pick(tr.*c.column, rows, c.scale), c.style, c.color));
    }
    f.panels.push_back(std::move(p));
    out.push_back(std::move(f));
  }

  Figure grade;
  grade.id = "fig-grade";
  grade.title = "Road grade";
  if (sc.grade.kind == GradeSpec::Kind::kRandom) grade.paper_number = "12";
  {
    const bool by_distance = scenario.grade().domain() == sim::GradeDomain::kDistance;
    std::vector<double> x = t;
    if (by_distance) {
      // The distance travelled at each logged row: the trapezoidal integral of V.
      std::vector<double> distance(tr.size(), 0.0);
      for (std::size_t i = 1; i < tr.size(); ++i)
        distance[i] = distance[i - 1] + 0.5 * (tr.v[i] + tr.v[i - 1]) * (tr.t[i] - tr.t[i - 1]);
      x = pick(distance, rows);
    }
    grade.caption = "hevctl simulate: " + what + ". beta of trajectory.csv (rad) in degrees" +
                    (by_distance ? std::string(", by the distance travelled (the trapezoidal "
                                               "integral of trajectory.csv's v)")
                                 : std::string(", by time")) +
                    "; " + scenario.grade().description() + ".";
    FigurePanel p = make_panel("", by_distance ? "distance travelled x (m)" : "time t (s)",
                               "road grade beta (deg)");
    p.series.push_back(
        make_series("road grade beta", x, pick(tr.beta, rows, kDegPerRad), SeriesStyle::kLine, 4));
    grade.panels.push_back(std::move(p));
  }
  out.push_back(std::move(grade));

  if (const std::optional<sim::DriveCycle> cycle = sc.profile.drive_cycle()) {
    if (!tr.empty()) {
      Figure f = cycle_tolerance_figure(*cycle, scenario.profile(), tr.t.back(),
                                        {{"speed V (" + sc.controller.text + ")", &tr}});
      f.id = "fig-" + f.id;
      f.caption = "hevctl simulate: " + what +
                  ". The band is EPA's: 2 mph (0.894 m/s) beyond the target's highest and "
                  "lowest speed within +/-1 s; the points outside it are marked, at the "
                  "trajectory's rows at whole seconds (metrics.json counts the violations on a "
                  "0.01-s grid). Both panels are clipped to the cycle's range and to +/-3 m/s.";
      out.push_back(std::move(f));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// analyze

namespace {

Figure loop_step_figure(const lti::LoopAnalysis& a, const std::string& id,
                        const std::string& caption_prefix) {
  const lti::StepInfo& s = a.step;
  Figure f = make_figure(
      id, "", "Closed-loop unit step response T = L/(1 + L)",
      caption_prefix +
          " The response is step.csv's (lti::step_response on T's realization), drawn to "
          "three settling times; rise time "
          "10 %-90 % of the final value, settling within 2 % (MATLAB stepinfo), overshoot "
          "relative to the final value. The paper's Figs 13 and 15 draw the same for G_N, "
          "G_L and G_U (hevctl reproduce).");
  FigurePanel p = make_panel("", "time t (s)", "output y (per unit step)");
  if (!a.stable) {
    p.title = "unstable closed loop: no step response";
    f.panels.push_back(std::move(p));
    return f;
  }
  const lti::TimeResponse r = lti::step_response(lti::ss(a.closed_loop));
  std::vector<double> t;
  std::vector<double> y;
  step_rows(r, step_window(s, r.t.size() > 0 ? r.t(r.t.size() - 1) : 1.0), t, y);
  const double t_end = t.empty() ? 1.0 : t.back();
  p.series.push_back(make_series("step response y", t, y, SeriesStyle::kLine, 0));
  if (s.status == lti::StepStatus::kOk && std::isfinite(s.final_value)) {
    const double yf = s.final_value;
    p.series.push_back(
        make_series("final value " + num(yf), {0.0, t_end}, {yf, yf}, SeriesStyle::kDashed, kGrey));
    p.series.push_back(
        make_series("2 % band", {0.0, t_end}, {0.98 * yf, 0.98 * yf}, SeriesStyle::kDashed, 5));
    p.series.push_back(
        make_series("", {0.0, t_end}, {1.02 * yf, 1.02 * yf}, SeriesStyle::kDashed, 5));
    // The 10 % crossing on the grid (linear between samples); the 90 % one is RT later.
    double t10 = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 1; k < t.size(); ++k) {
      const double lo = 0.1 * yf;
      if ((y[k - 1] - lo) * (y[k] - lo) <= 0.0 && y[k] != y[k - 1]) {
        t10 = t[k - 1] + (lo - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
        break;
      }
    }
    if (std::isfinite(t10) && std::isfinite(s.rise_time)) {
      p.series.push_back(make_series("rise 10-90 %: RT = " + num(s.rise_time) + " s",
                                     {t10, t10 + s.rise_time}, {0.1 * yf, 0.9 * yf},
                                     SeriesStyle::kPoints, 2));
    }
    if (std::isfinite(s.settling_time)) {
      const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
      p.series.push_back(vertical("settling (2 %): ST = " + num(s.settling_time) + " s",
                                  s.settling_time, std::min(0.0, *lo), std::max(yf, *hi),
                                  SeriesStyle::kDashed, 3));
    }
    if (std::isfinite(s.peak_time) && std::isfinite(s.peak)) {
      p.series.push_back(make_series("peak: OS = " + num(s.overshoot) + " %", {s.peak_time},
                                     {s.peak}, SeriesStyle::kPoints, 1));
    }
  }
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace

std::vector<Figure> loop_analysis_figures(const lti::LoopAnalysis& a) {
  const std::string loop_text = "hevctl analyze: P(s) = " + a.plant.to_string() +
                                ", C(s) = " + a.controller.to_string() +
                                ", unity negative feedback, L = C P.";
  std::vector<Figure> out;
  out.push_back(loop_step_figure(a, "fig-step", loop_text));

  // Bode of L on bode.csv's grid, the margins at their crossovers.
  const lti::Bode b = lti::bode(a.loop, lti::default_frequencies(a.loop, 1000));
  const std::vector<double> w = to_std_vector(b.omega);
  const lti::StabilityMargins& m = a.margins;
  Figure bode = make_figure(
      "fig-bode", "", "Bode diagram of the loop L = C P with its stability margins",
      loop_text +
          " bode.csv's 1000 frequencies. The gain margin GM is drawn at the phase "
          "crossover (arg L = -180 deg) from |L| to 0 dB, the phase margin PM at the gain "
          "crossover (|L| = 0 dB) from -180 deg to arg L, as MATLAB margin. The paper's "
          "Figs 14 and 16 draw the same for G_N, G_L and G_U (hevctl reproduce).");
  FigurePanel mag =
      make_panel("(a) magnitude", "frequency omega (rad/s)", "|L(j omega)| (dB)", true);
  FigurePanel phase =
      make_panel("(b) phase", "frequency omega (rad/s)", "arg L(j omega) (deg)", true);
  mag.key_position = "bottom left";
  phase.key_position = "bottom left";
  mag.series.push_back(make_series("|L|", w, to_std_vector(b.magnitude_db), SeriesStyle::kLine, 0));
  phase.series.push_back(
      make_series("arg L", w, to_std_vector(b.phase_deg), SeriesStyle::kLine, 0));
  if (!w.empty()) {
    mag.series.push_back(
        make_series("0 dB", {w.front(), w.back()}, {0.0, 0.0}, SeriesStyle::kDashed, kGrey));
  }
  // The phase at a crossover on the curve's own branch (bode's unwrapping) at that frequency.
  auto phase_at = [&](double omega) {
    Eigen::VectorXd grid(2);
    grid << w.front(), omega;
    return lti::bode(a.loop, grid).phase_deg(1);
  };
  auto branch_180 = [](double phase_deg) {
    return -180.0 + 360.0 * std::round((phase_deg + 180.0) / 360.0);
  };
  if (std::isfinite(m.phase_crossover) && m.phase_crossover > 0.0 && !w.empty()) {
    const double ph = phase_at(m.phase_crossover);
    const double mag_db =
        20.0 * std::log10(std::abs(a.loop(std::complex<double>(0.0, m.phase_crossover))));
    const std::string label =
        "GM = " + num(m.gain_margin_db) + " dB at " + num(m.phase_crossover) + " rad/s";
    mag.series.push_back(vertical(label, m.phase_crossover, mag_db, 0.0, SeriesStyle::kLine, 1));
    phase.series.push_back(make_series("phase crossover", {m.phase_crossover}, {branch_180(ph)},
                                       SeriesStyle::kPoints, 1));
  }
  if (std::isfinite(m.gain_crossover) && m.gain_crossover > 0.0 && !w.empty()) {
    const double ph = phase_at(m.gain_crossover);
    const std::string label =
        "PM = " + num(m.phase_margin_deg) + " deg at " + num(m.gain_crossover) + " rad/s";
    phase.series.push_back(
        vertical(label, m.gain_crossover, branch_180(ph), ph, SeriesStyle::kLine, 2));
    mag.series.push_back(
        make_series("gain crossover", {m.gain_crossover}, {0.0}, SeriesStyle::kPoints, 2));
  }
  if (!w.empty()) {
    // The -180 deg line on the branch of the phase crossover (or the gain crossover's).
    double ref = -180.0;
    if (std::isfinite(m.phase_crossover) && m.phase_crossover > 0.0) {
      ref = branch_180(phase_at(m.phase_crossover));
    } else if (std::isfinite(m.gain_crossover) && m.gain_crossover > 0.0) {
      ref = branch_180(phase_at(m.gain_crossover));
    }
    phase.series.push_back(make_series(num(ref) + " deg", {w.front(), w.back()}, {ref, ref},
                                       SeriesStyle::kDashed, kGrey));
  }
  bode.panels.push_back(std::move(mag));
  bode.panels.push_back(std::move(phase));
  out.push_back(std::move(bode));

  // Nyquist near -1 with the disk margin's boundary.
  const lti::DiskMargin& dm = a.disk_margin;
  Figure nyquist = make_figure(
      "fig-nyquist", "", "Nyquist diagram of L near -1 with the disk margin",
      loop_text +
          " L(j omega) on bode.csv's frequencies (omega > 0; its mirror image for omega < 0 "
          "dashed). The disk margin (Seiler, Packard & Gahinet 2020; MATLAB diskmargin) alpha = "
          "1/||S + (sigma-1)/2||inf: the boundary drawn is |S + (sigma-1)/2| = 1/alpha mapped "
          "into the L plane, which the curve touches at the disk margin's frequency; loop gain "
          "and phase variations inside the disk [gain_min, gain_max] x +-phase_margin are "
          "tolerated.");
  FigurePanel np = make_panel("", "Re L(j omega)", "Im L(j omega)");
  std::vector<double> re(w.size());
  std::vector<double> im(w.size());
  std::vector<double> im_mirror(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::complex<double> l = a.loop(std::complex<double>(0.0, w[k]));
    re[k] = l.real();
    im[k] = l.imag();
    im_mirror[k] = -l.imag();
  }
  np.series.push_back(make_series("L(j omega), omega > 0", re, im, SeriesStyle::kLine, 0));
  np.series.push_back(make_series("omega < 0", re, im_mirror, SeriesStyle::kDashed, 0));
  double radius = 2.0;
  if (dm.closed_loop_stable && dm.alpha > 0.0 && std::isfinite(dm.alpha)) {
    const double c = (1.0 - dm.skew) / 2.0;
    const double r = 1.0 / dm.alpha;
    std::vector<double> bx;
    std::vector<double> by;
    for (int k = 0; k <= 360; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 360.0;
      const std::complex<double> s = c + r * std::polar(1.0, phi);
      const std::complex<double> l = 1.0 / s - 1.0;
      bx.push_back(l.real());
      by.push_back(l.imag());
    }
    np.series.push_back(make_series("disk margin boundary: alpha = " + num(dm.alpha) + ", gain [" +
                                        num(dm.gain_min) + ", " + num(dm.gain_max) + "], phase +-" +
                                        num(dm.phase_margin_deg) + " deg",
                                    bx, by, SeriesStyle::kDashed, 1));
    if (std::isfinite(dm.frequency_rad_s) && dm.frequency_rad_s > 0.0) {
      const std::complex<double> l = a.loop(std::complex<double>(0.0, dm.frequency_rad_s));
      np.series.push_back(make_series("touches at " + num(dm.frequency_rad_s) + " rad/s",
                                      {l.real()}, {l.imag()}, SeriesStyle::kPoints, 1));
      radius = std::max(radius, 1.3 * std::abs(l + 1.0));
    }
    // The whole boundary where it is a circle of moderate size (it is the outside of a circle or
    // a half-plane beyond it).
    for (std::size_t k = 0; k < bx.size(); ++k) {
      const double d = std::hypot(bx[k] + 1.0, by[k]);
      if (d < 20.0) radius = std::max(radius, 1.05 * d);
    }
  } else {
    np.title = "no disk margin: " + dm.message;
  }
  radius = std::min(radius, 20.0);
  np.series.push_back(
      make_series("critical point -1", {-1.0}, {0.0}, SeriesStyle::kPoints, kBlack));
  np.key_position = "top left";
  np.x_range = std::pair{-1.0 - radius, -1.0 + radius};
  np.y_range = std::pair{-radius, radius};
  nyquist.panels.push_back(std::move(np));
  out.push_back(std::move(nyquist));
  return out;
}

// ---------------------------------------------------------------------------------------------
// montecarlo

namespace {

struct HistogramSpec {
  std::string title;
  std::string xlabel;
  std::string unit;
  std::vector<double> values;
  double nominal;
};

int histogram_bins(std::size_t n) {
  const auto b = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  return std::clamp(b, 5, 30);
}

Figure histogram_figure(const std::string& title, const std::string& caption,
                        const std::vector<HistogramSpec>& specs) {
  Figure f = make_figure("fig-mc-histograms", "", title, caption);
  int color = 0;
  for (const HistogramSpec& s : specs) {
    FigurePanel p = make_panel(s.title, s.xlabel, "samples (count)");
    std::size_t finite = 0;
    for (double v : s.values) finite += std::isfinite(v) ? 1 : 0;
    FigureSeries h = histogram_series(s.values, histogram_bins(finite), "");
    h.color = color++ % 6;
    double top = 1.0;
    for (double c : h.y) top = std::max(top, c);
    p.series.push_back(std::move(h));
    if (std::isfinite(s.nominal)) {
      p.series.push_back(vertical("nominal " + num(s.nominal) + s.unit, s.nominal, 0.0, top,
                                  SeriesStyle::kDashed, kBlack));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace

std::vector<Figure> lti_monte_carlo_figures(const LtiMonteCarloResult& r,
                                            const std::string& controller) {
  std::vector<HistogramSpec> specs = {
      {"(a) overshoot", "overshoot OS (%)", " %", {}, r.nominal.overshoot_pct},
      {"(b) rise time", "rise time RT, 10-90 % (s)", " s", {}, r.nominal.rise_time_s},
      {"(c) settling time", "settling time ST, 2 % (s)", " s", {}, r.nominal.settling_time_s},
      {"(d) gain margin", "gain margin GM (dB)", " dB", {}, r.nominal.gain_margin_db},
      {"(e) phase margin", "phase margin PM (deg)", " deg", {}, r.nominal.phase_margin_deg}};
  for (const LtiSample& s : r.samples) {
    if (!s.figures.stable) continue;
    specs[0].values.push_back(s.figures.overshoot_pct);
    specs[1].values.push_back(s.figures.rise_time_s);
    specs[2].values.push_back(s.figures.settling_time_s);
    specs[3].values.push_back(s.figures.gain_margin_db);
    specs[4].values.push_back(s.figures.phase_margin_deg);
  }
  const std::string caption =
      "hevctl montecarlo --mode lti: controller " + controller + ", " +
      std::to_string(r.samples.size()) + " samples of Table 1's box, " +
      std::to_string(r.stable_count) +
      " with a stable loop; histograms of samples.csv's figures over the stable samples "
      "(ceil(sqrt(n)) bins, 5 to 30; non-finite values, e.g. GM without a phase crossover, left "
      "out), the nominal parameters' value dashed. The paper's Table 7 draws 20 samples.";
  return {histogram_figure("Monte Carlo over Table 1's box (" + controller + ")", caption, specs)};
}

std::vector<double> monte_carlo_speed_times(const Scenario& scenario) {
  const double t_final = scenario.t_final;
  const auto by_step = static_cast<int>(std::floor(t_final / 0.05)) + 1;
  const int n = std::clamp(by_step, 401, 2001);
  std::vector<double> times(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) times[static_cast<std::size_t>(k)] = t_final * k / (n - 1);
  return times;
}

std::vector<Figure> nonlinear_monte_carlo_figures(const NonlinearMonteCarloResult& r,
                                                  const PreparedScenario& scenario,
                                                  const std::vector<double>& speed_times) {
  const std::string controller = scenario.scenario().controller.text;
  std::vector<HistogramSpec> specs = {
      {"(a) IAE", "IAE = int |v_ref - V| dt (m)", " m", {}, r.nominal.iae},
      {"(b) ISE", "ISE = int (v_ref - V)^2 dt (m^2/s)", " m^2/s", {}, r.nominal.ise}};
  HistogramSpec rmsse{"(c) RMSSE (SAE J2951)", "RMSSE (m/s)", " m/s", {}, r.nominal.rmsse_mps};
  HistogramSpec dr{"(d) DR (SAE J2951)", "drive rating DR (%)", " %", {}, r.nominal.dr_pct};
  HistogramSpec ascr{"(e) ASCR (SAE J2951)", "ASCR (%)", " %", {}, r.nominal.ascr_pct};
  bool drive_quality = false;
  for (const NonlinearSample& s : r.samples) {
    if (!s.ok) continue;
    specs[0].values.push_back(s.iae);
    specs[1].values.push_back(s.ise);
    if (!std::isnan(s.rmsse_mps)) {
      drive_quality = true;
      rmsse.values.push_back(s.rmsse_mps);
      dr.values.push_back(s.dr_pct);
      ascr.values.push_back(s.ascr_pct);
    }
  }
  if (drive_quality) {
    specs.push_back(std::move(rmsse));
    specs.push_back(std::move(dr));
    specs.push_back(std::move(ascr));
  }
  const std::string what = scenario_text(scenario);
  std::vector<Figure> out;
  out.push_back(histogram_figure(
      "Nonlinear Monte Carlo over Table 1's box (" + controller + ")",
      "hevctl montecarlo --mode nonlinear: " + what + "; " + std::to_string(r.samples.size()) +
          " samples of Table 1's box, " + std::to_string(r.ok_count) +
          " finished; histograms of samples.csv's figures over those (ceil(sqrt(n)) bins, 5 to "
          "30), the nominal run's value dashed.",
      specs));

  bool traces = !speed_times.empty() && r.nominal.speed.size() == speed_times.size();
  std::size_t n_traces = 0;
  for (const NonlinearSample& s : r.samples) {
    if (!s.ok) continue;
    traces = traces && s.speed.size() == speed_times.size();
    ++n_traces;
  }
  if (traces && n_traces > 0) {
    std::vector<double> lo(speed_times.size(), std::numeric_limits<double>::infinity());
    std::vector<double> hi(speed_times.size(), -std::numeric_limits<double>::infinity());
    for (const NonlinearSample& s : r.samples) {
      if (!s.ok) continue;
      for (std::size_t k = 0; k < speed_times.size(); ++k) {
        lo[k] = std::min(lo[k], s.speed[k]);
        hi[k] = std::max(hi[k], s.speed[k]);
      }
    }
    std::vector<double> ref(speed_times.size());
    for (std::size_t k = 0; k < speed_times.size(); ++k)
      ref[k] = scenario.profile().value(speed_times[k]);
    Figure env = make_figure(
        "fig-mc-speed-envelope", "",
        "Envelope of the speed over the Monte Carlo samples (" + controller + ")",
        "hevctl montecarlo --mode nonlinear: " + what +
            "; the pointwise minimum and "
            "maximum of V over the " +
            std::to_string(n_traces) +
            " runs that finished, each run's logged trajectory interpolated linearly at " +
            std::to_string(speed_times.size()) + " equally spaced times, and the nominal run.");
    FigurePanel p = make_panel("", "time t (s)", "speed V (m/s)");
    p.series.push_back(
        make_series("reference v_ref", speed_times, ref, SeriesStyle::kDashed, kGrey));
    p.series.push_back(
        make_series("envelope of the samples (min, max)", speed_times, lo, SeriesStyle::kLine, 5));
    p.series.push_back(make_series("", speed_times, hi, SeriesStyle::kLine, 5));
    p.series.push_back(make_series("nominal", speed_times, r.nominal.speed, SeriesStyle::kLine, 0));
    env.panels.push_back(std::move(p));
    out.push_back(std::move(env));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// hinf

std::vector<Figure> hinf_figures(const HinfProblem& problem, const HinfDesign& design) {
  const Eigen::VectorXd grid = hinf_figure_frequencies();
  const std::vector<double> w = to_std_vector(grid);
  const robust::MixsynWeights& weights = problem.weights;
  Figure sigma = make_figure(
      "fig-hinf-sigma", "", "Weighted closed-loop singular values of the H-infinity design",
      "hevctl hinf: G(s) = " + problem.g.to_string() + " (" + problem.plant_spec +
          "), weights W1 = " + problem.w1_spec + ", W2 = " + problem.w2_spec +
          ", W3 = " + problem.w3_spec + ", method " + std::string(to_string(problem.method)) +
          "; the controller K of controller.json, S = 1/(1 + G K), T = G K/(1 + G K), on 401 "
          "frequencies from 1e-4 to 1e4 rad/s. The design bounds each channel by gamma (eq 53); "
          "the peaks are the certificate's channel norms. A dropped weight has no curve.");
  FigurePanel p = make_panel("", "frequency omega (rad/s)", "singular value (dB)", true);
  p.key_position = "bottom left";
  std::vector<double> ws(w.size());
  std::vector<double> wks(w.size());
  std::vector<double> wt(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::complex<double> s(0.0, w[k]);
    const std::complex<double> g = problem.g(s);
    const std::complex<double> kk = design.controller(s)(0, 0);
    const std::complex<double> sens = 1.0 / (1.0 + g * kk);
    auto db = [](std::complex<double> x) { return 20.0 * std::log10(std::abs(x)); };
    if (weights.w1) ws[k] = db((*weights.w1)(s)*sens);
    if (weights.w2) wks[k] = db((*weights.w2)(s)*kk * sens);
    if (weights.w3) wt[k] = db((*weights.w3)(s)*g * kk * sens);
  }
  if (weights.w1) p.series.push_back(make_series("sigma(W1 S)", w, ws, SeriesStyle::kLine, 0));
  if (weights.w2) p.series.push_back(make_series("sigma(W2 K S)", w, wks, SeriesStyle::kLine, 1));
  if (weights.w3) p.series.push_back(make_series("sigma(W3 T)", w, wt, SeriesStyle::kLine, 2));
  const double gamma_db = 20.0 * std::log10(design.gamma);
  p.series.push_back(make_series("gamma = " + num(design.gamma, 6), {w.front(), w.back()},
                                 {gamma_db, gamma_db}, SeriesStyle::kDashed, kBlack));
  sigma.panels.push_back(std::move(p));

  const bool hinfopt = problem.method == HinfMethod::kHinfopt;
  Figure trace =
      make_figure("fig-hinf-iterations", "", "The gamma iteration",
                  std::string("hevctl hinf: every trial of ") +
                      (hinfopt ? "the hinfopt emulation (bisection on vartheta = 1/gamma, eq 54; "
                                 "the paper: vartheta = 0.76563 at iteration 7 of 9)"
                               : "the bisection on gamma (mixsyn)") +
                      ", as iterations.csv: gamma = 1/vartheta for hinfopt; feasible trials "
                      "(SB10FD, closed-loop stability, bounded-real test) and infeasible ones, the "
                      "best marked.");
  FigurePanel tp = make_panel("", "iteration", "trial gamma (1)");
  FigureSeries all = make_series("trial", {}, {}, SeriesStyle::kLine, kGrey);
  FigureSeries ok = make_series("feasible", {}, {}, SeriesStyle::kPoints, 2);
  FigureSeries bad = make_series("infeasible", {}, {}, SeriesStyle::kPoints, 1);
  FigureSeries best =
      make_series("best: gamma = " + num(design.gamma, 6), {}, {}, SeriesStyle::kPoints, kBlack);
  for (const HinfTraceRow& row : design.trace) {
    const double gamma = hinfopt ? 1.0 / row.value : row.value;
    all.x.push_back(row.iteration);
    all.y.push_back(gamma);
    FigureSeries& s = row.feasible ? ok : bad;
    s.x.push_back(row.iteration);
    s.y.push_back(gamma);
    if (row.iteration == design.best_iteration) {
      best.x.push_back(row.iteration);
      best.y.push_back(gamma);
    }
  }
  tp.series.push_back(std::move(all));
  tp.series.push_back(std::move(ok));
  tp.series.push_back(std::move(bad));
  tp.series.push_back(std::move(best));
  trace.panels.push_back(std::move(tp));
  return {std::move(sigma), std::move(trace)};
}

// ---------------------------------------------------------------------------------------------
// reduce

std::vector<Figure> reduce_figures(const lti::LoopAnalysis& full, const lti::LoopAnalysis& reduced,
                                   const std::string& method, int order) {
  const std::string what =
      "hevctl reduce --method " + method + " --order " + std::to_string(order) +
      ": C(s) = " + full.controller.to_string() + ", C_r(s) = " + reduced.controller.to_string() +
      " (controller.json's num/den), plant P(s) = " + full.plant.to_string() + ".";
  const Eigen::VectorXd grid = lti::default_frequencies(full.controller, 500);
  const std::vector<double> w = to_std_vector(grid);
  const lti::Bode bf = lti::bode(full.controller, grid);
  const lti::Bode br = lti::bode(reduced.controller, grid);
  Figure bode =
      make_figure("fig-reduce-bode", "", "Bode diagram of the full and the reduced controller",
                  what +
                      " The paper's Fig. 17 compares the singular values of eq (56) and its Routh "
                      "reductions (hevctl reproduce).");
  FigurePanel mag =
      make_panel("(a) magnitude", "frequency omega (rad/s)", "|C(j omega)| (dB)", true);
  FigurePanel ph = make_panel("(b) phase", "frequency omega (rad/s)", "arg C(j omega) (deg)", true);
  const std::string full_label =
      "full C (order " + std::to_string(full.controller.den().degree()) + ")";
  const std::string red_label = "reduced C_r (order " + std::to_string(order) + ")";
  mag.series.push_back(
      make_series(full_label, w, to_std_vector(bf.magnitude_db), SeriesStyle::kLine, 0));
  mag.series.push_back(
      make_series(red_label, w, to_std_vector(br.magnitude_db), SeriesStyle::kDashed, 1));
  ph.series.push_back(
      make_series(full_label, w, to_std_vector(bf.phase_deg), SeriesStyle::kLine, 0));
  ph.series.push_back(
      make_series(red_label, w, to_std_vector(br.phase_deg), SeriesStyle::kDashed, 1));
  bode.panels.push_back(std::move(mag));
  bode.panels.push_back(std::move(ph));

  Figure step = make_figure(
      "fig-reduce-step", "", "Closed-loop unit steps with the full and the reduced controller",
      what +
          " Unity negative feedback of C P and of C_r P (lti::step_response), drawn to "
          "three settling times of the slower.");
  FigurePanel sp = make_panel("", "time t (s)", "output y (per unit step)");
  const lti::LoopAnalysis* loops[] = {&full, &reduced};
  double window = 0.0;
  for (const lti::LoopAnalysis* a : loops) {
    if (a->stable)
      window = std::max(window, step_window(a->step, std::numeric_limits<double>::infinity()));
  }
  for (int k = 0; k < 2; ++k) {
    const lti::LoopAnalysis& a = *loops[k];
    const std::string label = k == 0 ? full_label : red_label;
    if (!a.stable) {
      sp.series.push_back(make_series(label + ": unstable", {}, {}, SeriesStyle::kLine, k));
      continue;
    }
    const lti::TimeResponse r = lti::step_response(lti::ss(a.closed_loop));
    std::vector<double> t;
    std::vector<double> y;
    step_rows(r, std::isfinite(window) && window > 0.0 ? window : r.t(r.t.size() - 1), t, y);
    sp.series.push_back(make_series(
        label + ": OS " + num(a.step.overshoot) + " %, ST " + num(a.step.settling_time) + " s", t,
        y, k == 0 ? SeriesStyle::kLine : SeriesStyle::kDashed, k));
  }
  step.panels.push_back(std::move(sp));
  return {std::move(bode), std::move(step)};
}

// ---------------------------------------------------------------------------------------------
// kharitonov

std::vector<lti::Polynomial> value_set_vertices(const KharitonovStudy& st) {
  std::vector<lti::Polynomial> out;
  if (st.generalized) {
    for (const auto& row : st.generalized->vertices)
      for (const lti::Polynomial& p : row) out.push_back(p);
  } else if (st.analysis) {
    for (const lti::Polynomial& p : st.analysis->polynomials) out.push_back(p);
  }
  return out;
}

std::vector<double> value_set_frequencies(const KharitonovStudy& st) {
  const std::vector<lti::Polynomial> vertices = value_set_vertices(st);
  if (vertices.empty()) return {1.0};
  // The centre polynomial, coefficients by power (lowest first).
  std::vector<double> centre;
  for (const lti::Polynomial& p : vertices) {
    if (p.degree() + 1 > static_cast<int>(centre.size()))
      centre.resize(static_cast<std::size_t>(p.degree() + 1), 0.0);
    for (int k = 0; k <= p.degree(); ++k)
      centre[static_cast<std::size_t>(k)] +=
          p.coefficient(k) / static_cast<double>(vertices.size());
  }
  const int n = static_cast<int>(centre.size()) - 1;
  // Re c(jw) = sum_{k even} a_k (-1)^{k/2} w^k; Im c(jw) = sum_{k odd} a_k (-1)^{(k-1)/2} w^k.
  std::vector<double> candidates;
  for (int parity = 0; parity < 2; ++parity) {
    std::vector<double> coeffs(static_cast<std::size_t>(n + 1), 0.0);  // highest power first
    for (int k = parity; k <= n; k += 2) {
      const double sign = ((k - parity) / 2) % 2 == 0 ? 1.0 : -1.0;
      coeffs[static_cast<std::size_t>(n - k)] = sign * centre[static_cast<std::size_t>(k)];
    }
    while (!coeffs.empty() && coeffs.front() == 0.0) coeffs.erase(coeffs.begin());
    if (coeffs.size() < 2) continue;
    for (const std::complex<double>& r : lti::Polynomial(coeffs).roots()) {
      if (r.real() > 0.0 && std::abs(r.imag()) <= 1e-9 * std::abs(r))
        candidates.push_back(r.real());
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<double> out;
  for (double w : candidates) {
    if (out.empty() || w > out.back() * (1.0 + 1e-9)) out.push_back(w);
    if (out.size() == 4) break;
  }
  if (out.empty()) out.push_back(1.0);
  return out;
}

std::vector<std::pair<double, double>> convex_hull(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) {
    if (!pts.empty()) pts.push_back(pts.front());
    return pts;
  }
  auto cross = [](const std::pair<double, double>& o, const std::pair<double, double>& a,
                  const std::pair<double, double>& b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = pts.size() - 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k);  // the last point is the first again: closed
  return hull;
}

std::vector<Figure> kharitonov_figures(const KharitonovStudy& st) {
  const std::vector<lti::Polynomial> vertices = value_set_vertices(st);
  if (vertices.empty()) return {};
  const bool generalized = st.generalized.has_value();
  Figure f = make_figure(
      "fig-value-sets", "", "Value sets of the characteristic polynomial family (zero exclusion)",
      std::string("hevctl kharitonov (") + st.problem.source + "): the value set {p(j omega)} of " +
          (generalized
               ? "the closed-loop family D_c D + N_c N of the interval plant under the "
                 "controller: the convex hull of its 16 vertex polynomials' values (a Minkowski "
                 "sum of two rotated rectangles)"
               : "the interval polynomial: Kharitonov's rectangle, its corners the four "
                 "Kharitonov polynomials (eq 58) of the JSON's polynomials") +
          ", at the frequencies where the family's centre crosses an axis, and the origin. The "
          "family is robustly stable iff one member is and the origin stays outside at every "
          "omega (the zero-exclusion theorem); the verdict over all omega: " +
          (st.robustly_stable ? "robustly stable." : "not robustly stable (" + st.failing + ")."));
  const std::vector<double> freqs = value_set_frequencies(st);
  char letter = 'a';
  for (double w : freqs) {
    std::vector<std::pair<double, double>> points;
    for (const lti::Polynomial& p : vertices) {
      const std::complex<double> v = p.at_jw(w);
      points.emplace_back(v.real(), v.imag());
    }
    const std::vector<std::pair<double, double>> hull = convex_hull(points);
    bool inside = hull.size() >= 4;
    double scale = 0.0;
    for (const auto& [x, y] : hull) scale = std::max(scale, std::hypot(x, y));
    for (std::size_t i = 0; inside && i + 1 < hull.size(); ++i) {
      const auto& a = hull[i];
      const auto& b = hull[i + 1];
      // Counter-clockwise: the origin is inside (or on) iff it is left of every edge.
      const double c =
          (b.first - a.first) * (0.0 - a.second) - (b.second - a.second) * (0.0 - a.first);
      inside = c >= -1e-12 * scale * scale;
    }
    std::string title = std::string("(") + letter++ + ") omega = " + num(w, 6) + " rad/s: origin " +
                        (inside ? "inside the value set" : "excluded");
    FigurePanel p = make_panel(std::move(title), "Re p(j omega) (1)", "Im p(j omega) (1)");
    FigureSeries set = make_series("value set", {}, {}, SeriesStyle::kLine, inside ? 1 : 0);
    for (const auto& [x, y] : hull) {
      set.x.push_back(x);
      set.y.push_back(y);
    }
    FigureSeries vert = make_series(generalized ? "16 vertex polynomials" : "p1..p4 (eq 58)", {},
                                    {}, SeriesStyle::kPoints, inside ? 1 : 0);
    for (const auto& [x, y] : points) {
      vert.x.push_back(x);
      vert.y.push_back(y);
    }
    p.series.push_back(std::move(set));
    p.series.push_back(std::move(vert));
    p.series.push_back(make_series("origin", {0.0}, {0.0}, SeriesStyle::kPoints, kBlack));
    f.panels.push_back(std::move(p));
  }
  return {std::move(f)};
}

}  // namespace hevctl::study
