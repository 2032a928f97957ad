// SPDX-License-Identifier: GPL-3.0-or-later
// report::figure_csv, gnuplot_script and render_figures: the CSV layout, the script's data and
// styles, rendering through the real gnuplot (a build dependency, Debian gnuplot-nox) into
// SVG + PNG, and the all-or-nothing behaviour when gnuplot is missing.
#include "hevctl/report/figures.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

namespace hevctl::report {
namespace {

using test_support::read_file;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

namespace fs = std::filesystem;

study::Figure two_panel_figure() {
  study::Figure f;
  f.id = "test-figure";
  f.paper_number = "99";
  f.title = "A \"quoted\" title";
  f.caption = "caption";
  study::FigurePanel a;
  a.xlabel = "time t (s)";
  a.ylabel = "speed V (m/s)";
  a.series.push_back({"v_ref", {0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, study::SeriesStyle::kDashed, 7});
  a.series.push_back({"",
                      {0.0, 1.0, 2.0},
                      {0.5, std::numeric_limits<double>::quiet_NaN(), 0.25},
                      study::SeriesStyle::kLine,
                      -1});
  study::FigurePanel b;
  b.log_x = true;
  b.y_range = std::pair{-1.0, 1.0};
  b.series.push_back({"bars", {1.0, 10.0}, {0.1, 0.2}, study::SeriesStyle::kBoxes, 2});
  f.panels = {a, b};
  return f;
}

fs::path fresh_dir(const std::string& name) { return test_support::fresh_path("figures_" + name); }

TEST(FigureCsv, LongFormWithPanelSeriesAndRoundTripNumbers) {
  const std::string csv = figure_csv(two_panel_figure());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "panel,series,x,y");
  EXPECT_NE(csv.find("1,\"v_ref\",2,3\n"), std::string::npos) << csv;
  // The unlabelled series is named by its place, and NaN stays in the data.
  EXPECT_NE(csv.find("1,\"series 2\",1,nan\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("2,\"bars\",10,0.2\n"), std::string::npos) << csv;
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 1 + 3 + 3 + 2);
}

TEST(GnuplotScript, DataBlocksStylesAndEscapes) {
  const std::string s = gnuplot_script(two_panel_figure(), "/tmp/x.svg", "/tmp/x.png");
  EXPECT_NE(s.find("$p0s0 << EOD\n0 1\n1 2\n2 3\nEOD\n"), std::string::npos) << s;
  // The NaN point is left out of the plot data.
  EXPECT_NE(s.find("$p0s1 << EOD\n0 0.5\n2 0.25\nEOD\n"), std::string::npos) << s;
  EXPECT_NE(s.find("Fig. 99 - A \\\"quoted\\\" title"), std::string::npos);
  EXPECT_NE(s.find("dt 2"), std::string::npos);        // dashed reference
  EXPECT_NE(s.find("with boxes"), std::string::npos);  // histogram bars
  EXPECT_NE(s.find("set logscale x"), std::string::npos);
  EXPECT_NE(s.find("set yrange [-1:1]"), std::string::npos);
  EXPECT_NE(s.find("notitle"), std::string::npos);  // the unlabelled series
  EXPECT_NE(s.find("set terminal svg"), std::string::npos);
  EXPECT_NE(s.find("set terminal pngcairo"), std::string::npos);
  RenderOptions no_png;
  no_png.png = false;
  EXPECT_EQ(gnuplot_script(two_panel_figure(), "a.svg", "a.png", no_png).find("pngcairo"),
            std::string::npos);
}

TEST(GnuplotScript, RejectsMalformedFigures) {
  study::Figure empty;
  empty.id = "empty";
  EXPECT_THROW(gnuplot_script(empty, "a.svg", "a.png"), std::invalid_argument);
  study::Figure ragged = two_panel_figure();
  ragged.panels[0].series[0].y.pop_back();
  EXPECT_THROW(figure_csv(ragged), std::invalid_argument);
}

TEST(RenderFigures, WritesSvgPngAndCsvThroughGnuplot) {
  const fs::path dir = fresh_dir("ok");
  study::Figure f = two_panel_figure();
  study::Figure g = f;
  g.id = "second";
  g.panels[0].series.clear();  // an empty panel renders as a frame saying "no data"
  const auto written = render_figures({f, g}, dir);
  EXPECT_EQ(written.size(), 6U);
  for (const char* name : {"test-figure.svg", "test-figure.png", "test-figure.csv", "second.svg",
                           "second.png", "second.csv"}) {
    ASSERT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_GT(fs::file_size(dir / name), 20U) << name;
  }
  const std::string svg = read_file(dir / "test-figure.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("speed V (m/s)"), std::string::npos);
  EXPECT_EQ(read_file(dir / "test-figure.png").substr(1, 3), "PNG");
  // Nothing else is left behind (the private render directory is gone).
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 6);
  // The same figures render to the same bytes.
  const std::string png = read_file(dir / "test-figure.png");
  render_figures({f}, dir);
  EXPECT_EQ(read_file(dir / "test-figure.svg"), svg);
  EXPECT_EQ(read_file(dir / "test-figure.png"), png);
  fs::remove_all(dir);
}

TEST(RenderFigures, MissingGnuplotIsARenderErrorAndWritesNothing) {
  const fs::path dir = fresh_dir("missing");
  RenderOptions o;
  o.gnuplot = "hevctl-no-such-gnuplot";
  EXPECT_THAT([&] { render_figures({two_panel_figure()}, dir, o); },
              ThrowsMessage<RenderError>(
                  AllOf(HasSubstr("hevctl-no-such-gnuplot"), HasSubstr("--no-figures"))));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(RenderFigures, AFailingGnuplotReportsItsMessageAndWritesNothing) {
  const fs::path dir = fresh_dir("fails");
  RenderOptions o;
  o.gnuplot = "false";  // exits 1 without output
  EXPECT_THROW(render_figures({two_panel_figure()}, dir, o), RenderError);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hevctl::report
