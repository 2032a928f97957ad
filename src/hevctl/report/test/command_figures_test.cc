// SPDX-License-Identifier: GPL-3.0-or-later
// report/command_figures.h in process, without gnuplot (the asan stage runs these; the CLI's
// figures_test renders them): every command's figures built from small runs, their marks at
// the values the analyses report, the value sets against Kharitonov's rectangle, the convex
// hull, the gnuplot check and the figures page.
#include "hevctl/report/command_figures.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/plant/paper_models.h"
#include "hevctl/report/figures.h"
#include "hevctl/robust/interval_polynomial.h"

namespace hevctl::report {
namespace {

using ::testing::HasSubstr;
// The builders are study's (study/command_figures.h); report renders them (figures_html).
using study::convex_hull;
using study::hinf_figures;
using study::kharitonov_figures;
using study::kMaxFigureRows;
using study::loop_analysis_figures;
using study::lti_monte_carlo_figures;
using study::monte_carlo_speed_times;
using study::nonlinear_monte_carlo_figures;
using study::reduce_figures;
using study::simulation_figures;
using study::value_set_frequencies;
using study::value_set_vertices;

const study::FigureSeries* find_series(const study::Figure& f, std::size_t panel,
                                       const std::string& prefix) {
  for (const study::FigureSeries& s : f.panels.at(panel).series)
    if (s.label.rfind(prefix, 0) == 0) return &s;
  return nullptr;
}

std::vector<std::string> ids(const std::vector<study::Figure>& figures) {
  std::vector<std::string> out;
  for (const study::Figure& f : figures) out.push_back(f.id);
  return out;
}

TEST(CommandFigures, AnalyzeMarksTheMarginsWhereTheAnalysisPutsThem) {
  const lti::LoopAnalysis a = lti::analyze_loop(plant::paper_transfer_function("G_N"),
                                                plant::paper_transfer_function("C_hinf"));
  const std::vector<study::Figure> f = loop_analysis_figures(a);
  ASSERT_THAT(ids(f), ::testing::ElementsAre("fig-step", "fig-bode", "fig-nyquist"));
  const study::FigureSeries* settle = find_series(f[0], 0, "settling (2 %)");
  ASSERT_NE(settle, nullptr);
  EXPECT_EQ(settle->x[0], a.step.settling_time);
  const study::FigureSeries* gm = find_series(f[1], 0, "GM = ");
  ASSERT_NE(gm, nullptr);
  EXPECT_EQ(gm->x[0], a.margins.phase_crossover);
  // From |L| at the phase crossover up to 0 dB: the gain margin (eq 28 with eq 56: 24.8 dB).
  EXPECT_NEAR(gm->y[1] - gm->y[0], a.margins.gain_margin_db, 1e-6);
  const study::FigureSeries* pm = find_series(f[1], 1, "PM = ");
  ASSERT_NE(pm, nullptr);
  EXPECT_NEAR(pm->y[1] - pm->y[0], a.margins.phase_margin_deg, 1e-6);
  // The disk boundary is |S + (sigma-1)/2| = 1/alpha: at each of its points, by construction.
  const study::FigureSeries* disk = find_series(f[2], 0, "disk margin boundary");
  ASSERT_NE(disk, nullptr);
  for (std::size_t k = 0; k < disk->x.size(); k += 30) {
    const std::complex<double> l(disk->x[k], disk->y[k]);
    EXPECT_NEAR(std::abs(1.0 / (1.0 + l) - 0.5), 1.0 / a.disk_margin.alpha, 1e-9) << k;
  }
  EXPECT_TRUE(f[2].panels[0].x_range.has_value());
}

TEST(CommandFigures, ReduceDrawsBothControllers) {
  const lti::TransferFunction g = plant::paper_transfer_function("G_N");
  const lti::LoopAnalysis full = lti::analyze_loop(g, plant::paper_transfer_function("C_hinf"));
  const lti::LoopAnalysis reduced =
      lti::analyze_loop(g, plant::paper_transfer_function("C_hinf_r2"));
  const std::vector<study::Figure> f = reduce_figures(full, reduced, "routh", 2);
  ASSERT_THAT(ids(f), ::testing::ElementsAre("fig-reduce-bode", "fig-reduce-step"));
  EXPECT_EQ(f[0].panels.size(), 2U);
  EXPECT_EQ(f[1].panels[0].series.size(), 2U);
}

TEST(CommandFigures, ValueSetsAreKharitonovRectangles) {
  study::KharitonovQuery q;
  q.paper_case = 2;  // --case paper:2
  const study::KharitonovStudy st = study::kharitonov_study(q);
  const std::vector<double> w = value_set_frequencies(st);
  ASSERT_GE(w.size(), 2U);
  ASSERT_LE(w.size(), 4U);
  const std::vector<study::Figure> f = kharitonov_figures(st);
  ASSERT_EQ(f.size(), 1U);
  ASSERT_EQ(f[0].panels.size(), w.size());
  const auto p = robust::kharitonov_polynomials(*st.problem.characteristic);
  for (std::size_t k = 0; k < w.size(); ++k) {
    // The hull of the four Kharitonov values is the axis-aligned rectangle they span.
    double re_lo = 1e300, re_hi = -1e300, im_lo = 1e300, im_hi = -1e300;
    for (const lti::Polynomial& pk : p) {
      const std::complex<double> v = pk.at_jw(w[k]);
      re_lo = std::min(re_lo, v.real());
      re_hi = std::max(re_hi, v.real());
      im_lo = std::min(im_lo, v.imag());
      im_hi = std::max(im_hi, v.imag());
    }
    const study::FigureSeries& set = f[0].panels[k].series[0];
    ASSERT_EQ(set.x.size(), 5U);
    for (std::size_t i = 0; i < set.x.size(); ++i) {
      EXPECT_TRUE(set.x[i] == re_lo || set.x[i] == re_hi) << k;
      EXPECT_TRUE(set.y[i] == im_lo || set.y[i] == im_hi) << k;
    }
    // Case 2 is robustly stable (paper Sec. 5.3): the origin is outside at every frequency.
    EXPECT_THAT(f[0].panels[k].title, HasSubstr("origin excluded"));
  }
}

TEST(CommandFigures, ConvexHullIsClosedAndCounterClockwise) {
  const auto hull = convex_hull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}});
  ASSERT_EQ(hull.size(), 5U);  // four corners, closed; interior and edge points dropped
  EXPECT_EQ(hull.front(), hull.back());
  double area2 = 0.0;
  for (std::size_t i = 0; i + 1 < hull.size(); ++i)
    area2 += hull[i].first * hull[i + 1].second - hull[i + 1].first * hull[i].second;
  EXPECT_DOUBLE_EQ(area2, 8.0);  // twice the area, positive: counter-clockwise
}

TEST(CommandFigures, LtiMonteCarloHistogramsCountTheStableSamples) {
  study::MonteCarloOptions o;
  o.samples = 9;
  o.threads = 1;
  const study::LtiMonteCarloResult r =
      study::lti_monte_carlo(plant::paper_transfer_function("C_hinf"), o);
  const std::vector<study::Figure> f = lti_monte_carlo_figures(r, "paper:C_hinf");
  ASSERT_EQ(f.size(), 1U);
  ASSERT_EQ(f[0].panels.size(), 5U);
  double total = 0.0;
  for (double c : f[0].panels[0].series[0].y) total += c;
  EXPECT_EQ(total, static_cast<double>(r.stable_count));
  const study::FigureSeries* nominal = find_series(f[0], 0, "nominal ");
  ASSERT_NE(nominal, nullptr);
  EXPECT_EQ(nominal->x[0], r.nominal.overshoot_pct);
}

TEST(CommandFigures, SimulationAndNonlinearMonteCarloFigures) {
  study::Scenario s;
  s.t_final = 2.0;
  const study::PreparedScenario p(s);
  const study::ScenarioRun run = p.run();
  const std::vector<study::Figure> f = simulation_figures(p, run.result);
  ASSERT_THAT(ids(f), ::testing::ElementsAre("fig-speed", "fig-throttle", "fig-armature-voltage",
                                             "fig-grade"));
  EXPECT_EQ(f[0].paper_number, "8");  // the PID on the paper's profile
  EXPECT_EQ(f[0].panels[0].series[1].y, run.result.trajectory.v);

  study::MonteCarloOptions o;
  o.samples = 2;
  o.threads = 1;
  study::NonlinearOptions nl;
  nl.speed_times = monte_carlo_speed_times(s);
  ASSERT_EQ(nl.speed_times.size(), 401U);
  const study::NonlinearMonteCarloResult r = study::nonlinear_monte_carlo(p, o, nl);
  const std::vector<study::Figure> mc = nonlinear_monte_carlo_figures(r, p, nl.speed_times);
  ASSERT_THAT(ids(mc), ::testing::ElementsAre("fig-mc-histograms", "fig-mc-speed-envelope"));
  // At t = 0 every run starts in trim at the profile's 20 m/s.
  EXPECT_NEAR(mc[1].panels[0].series[3].y[0], 20.0, 1e-6);
  EXPECT_TRUE(nonlinear_monte_carlo_figures(r, p, {}).size() == 1U);  // no traces: histograms
}

// Issue 28 item 6: a drive cycle's figure (simulate's fig-cycle-NAME and reproduce's
// cycles-NAME, both study::cycle_tolerance_figure) keeps its legends off the traces: right of
// the axes ("outside": the key inside at the top right hid WLTC's extra-high phase), each
// padded to the wider one's longest label (gnuplot sizes a key by its characters), so that both
// panels' plot areas end at the same x and their time axes line up.
TEST(CommandFigures, CycleFigureLegendsAreOutsideTheAxes) {
  study::Scenario s;
  hevctl::study::set_option(s, "profile", "cycle:wltc3b");
  s.t_final = 20.0;
  const study::PreparedScenario p(s);
  const study::ScenarioRun run = p.run();
  const std::vector<study::Figure> f = simulation_figures(p, run.result);
  const auto cycle = std::find_if(
      f.begin(), f.end(), [](const study::Figure& x) { return x.id == "fig-cycle-wltc3b"; });
  ASSERT_NE(cycle, f.end());
  ASSERT_EQ(cycle->panels.size(), 2U);
  std::vector<std::size_t> widths;
  for (const study::FigurePanel& panel : cycle->panels) {
    EXPECT_EQ(panel.key_position.rfind("outside right", 0), 0U) << panel.key_position;
    std::size_t longest = 0;
    for (const study::FigureSeries& x : panel.series) longest = std::max(longest, x.label.size());
    const std::size_t at = panel.key_position.find(" width ");
    ASSERT_NE(at, std::string::npos) << panel.key_position;
    widths.push_back(longest + std::stoul(panel.key_position.substr(at + 7)));
  }
  EXPECT_EQ(widths[0], widths[1]);
}

TEST(CommandFigures, MissingGnuplotIsNamed) {
  RenderOptions o;
  o.gnuplot = "hevctl-no-such-gnuplot";
  EXPECT_THAT([&] { check_gnuplot(o); },
              ::testing::ThrowsMessage<RenderError>(::testing::AllOf(
                  HasSubstr("'hevctl-no-such-gnuplot'"), HasSubstr("--no-figures"))));
  o.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(check_gnuplot(o), RenderError);
  o.gnuplot = "sh";  // on PATH everywhere
  EXPECT_NO_THROW(check_gnuplot(o));
}

TEST(CommandFigures, FiguresPageHasTheRenderCheckAndEveryImage) {
  study::Figure f;
  f.id = "fig-x";
  f.title = "A <title>";
  f.paper_number = "8";
  f.panels.emplace_back();
  const std::string html = figures_html("hevctl simulate: figures", {f}, "hevctl simulate");
  EXPECT_THAT(html, HasSubstr("id=\"render-check\""));
  EXPECT_THAT(html, HasSubstr("<img src=\"fig-x.svg\""));
  EXPECT_THAT(html, HasSubstr("Fig. 8: A &lt;title&gt;"));
  EXPECT_THAT(html, HasSubstr("rerun hevctl simulate"));
}

}  // namespace
}  // namespace hevctl::report
