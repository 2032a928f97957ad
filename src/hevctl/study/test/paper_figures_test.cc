// SPDX-License-Identifier: GPL-3.0-or-later
// study::paper_figures: the histogram (counts checked by hand), the figure builders' panels,
// series, labels and data (from the studies' own results), and the figures of a reproduce run.
#include "hevctl/study/paper_figures.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/study/reproduce.h"

namespace hevctl::study {
namespace {

TEST(HistogramSeries, CountsPerEqualWidthBinWithTheMaximumInTheLastBin) {
  // Values 0..9 in 5 bins of width 1.8: [0,1.8) holds 0,1; [1.8,3.6) 2,3; ... 9 in the last.
  std::vector<double> v(10);
  std::iota(v.begin(), v.end(), 0.0);
  v.push_back(std::numeric_limits<double>::quiet_NaN());  // left out
  const FigureSeries h = histogram_series(v, 5, "x");
  ASSERT_EQ(h.x.size(), 5U);
  EXPECT_EQ(h.y, (std::vector<double>{2, 2, 2, 2, 2}));
  EXPECT_DOUBLE_EQ(h.x[0], 0.9);
  EXPECT_DOUBLE_EQ(h.x[4], 8.1);
  EXPECT_EQ(h.style, SeriesStyle::kBoxes);
  // A constant sample: one bin of width 1 around it.
  const FigureSeries c = histogram_series({3.0, 3.0}, 30, "");
  ASSERT_EQ(c.x.size(), 1U);
  EXPECT_DOUBLE_EQ(c.x[0], 3.0);
  EXPECT_DOUBLE_EQ(c.y[0], 2.0);
  EXPECT_TRUE(histogram_series({}, 4, "").x.empty());
  EXPECT_THROW(histogram_series(v, 0, ""), std::invalid_argument);
}

TEST(HinfoptTraceFigure, FeasibleAndInfeasibleTrialsSeparated) {
  robust::HinfoptResult r;
  r.iterations = {{1, 1.0, false, {}}, {2, 0.5, true, {}}, {3, 0.75, true, {}}};
  const Figure f = hinfopt_trace_figure(r);
  ASSERT_EQ(f.panels.size(), 1U);
  const auto& s = f.panels[0].series;
  ASSERT_EQ(s.size(), 3U);
  EXPECT_EQ(s[0].x.size(), 3U);                         // every trial, joined
  EXPECT_EQ(s[1].y, (std::vector<double>{0.5, 0.75}));  // feasible
  EXPECT_EQ(s[2].y, (std::vector<double>{1.0}));        // infeasible
}

TEST(PaperFigures, Fig6cHasThePlantsAndDashedInverseWeights) {
  const Figure f = fig6c_figure(fig6c_singular_values());
  EXPECT_EQ(f.paper_number, "6(c)");
  ASSERT_EQ(f.panels.size(), 1U);
  EXPECT_TRUE(f.panels[0].log_x);
  int dashed = 0;
  for (const FigureSeries& s : f.panels[0].series) {
    EXPECT_EQ(s.x.size(), s.y.size());
    dashed += s.style == SeriesStyle::kDashed;
  }
  EXPECT_EQ(f.panels[0].series.size(), 5U);
  EXPECT_EQ(dashed, 2);  // 1/W1, 1/W3
}

TEST(PaperFigures, UncertainFiguresDrawEverySampleWithOneLegendEntry) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(11, 0.0, 100.0);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(5, 0.01, 10.0);
  const lti::TransferFunction c(lti::Polynomial::constant(1e-4), lti::Polynomial::constant(1.0));
  const UncertainLoopCurves curves = uncertain_loop_curves(c, 4, 1, t, w);
  const Figure step = uncertain_step_figure(curves, "13", "fig13-x", "P");
  ASSERT_EQ(step.panels[0].series.size(), 4U);
  EXPECT_EQ(step.panels[0].series[0].label, "samples");
  EXPECT_EQ(step.panels[0].series[1].label, "");
  EXPECT_DOUBLE_EQ(step.panels[0].series[2].y.back(), curves.step[2](10));
  const Figure bode = uncertain_bode_figure(curves, "14", "fig14-x", "P");
  ASSERT_EQ(bode.panels.size(), 2U);
  EXPECT_DOUBLE_EQ(bode.panels[1].series[3].y[2], curves.phase_deg[3](2));
}

// The inner loop's crossover is 9 rad/s (control::tune_throttle_pi, PM 70 deg), the sine's
// frequency pi rad/s: |S(j pi)| is about pi/9 = 0.35, so the tracking error after the
// transient is about 0.7 rad x 0.35 = 0.24 rad, and far below the 0.7-rad amplitude.
TEST(PaperFigures, Fig7TracksTheSineWithTheErrorItsBandwidthAllows) {
  const sim::ClosedLoopResult r = fig7_throttle_tracking_run();
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.message;
  const Figure f = fig7_figure(r);
  ASSERT_EQ(f.panels.size(), 2U);
  const sim::Trajectory& tr = r.trajectory;
  double worst = 0.0;
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (tr.t[i] > 1.0) worst = std::max(worst, std::abs(tr.theta_ref[i] - tr.theta[i]));
  EXPECT_LT(worst, 0.3);
  EXPECT_GT(worst, 0.15);
}

TEST(PaperFigures, ReproduceBuildsEveryFigureOnceWithConsistentData) {
  ReproduceOptions o;
  o.only = "fig";  // the figure ids only: no entries
  const ReproduceResult r = reproduce(o);
  EXPECT_TRUE(r.entries.empty());
  std::set<std::string> ids;
  for (const Figure& f : r.figures) {
    EXPECT_TRUE(ids.insert(f.id).second) << f.id;
    EXPECT_FALSE(f.panels.empty()) << f.id;
    for (const FigurePanel& p : f.panels) {
      EXPECT_FALSE(p.xlabel.empty()) << f.id;
      EXPECT_FALSE(p.ylabel.empty()) << f.id;
      for (const FigureSeries& s : p.series) EXPECT_EQ(s.x.size(), s.y.size()) << f.id;
    }
  }
  for (const char* id :
       {"fig06c-singular-values", "fig07-throttle-tracking", "fig08-pid-speed",
        "fig09-stf-pid-speed", "fig10-pid-vs-stf-pid", "fig11-sm-mras-speed",
        "fig12-adaptation-error", "fig13-uncertain-step-p", "fig14-uncertain-bode-p",
        "fig15-uncertain-step-hinf", "fig16-uncertain-bode-hinf", "fig17-reduced-controllers"}) {
    EXPECT_TRUE(ids.count(id)) << id;
  }
}

}  // namespace
}  // namespace hevctl::study
