// SPDX-License-Identifier: GPL-3.0-or-later
// report::reproduce_html / reproduce_markdown / reproduce_section_csv on a small hand-made
// result: escaping, sections in order, the paper's issues where they bite, figures with their
// data links, no external reference. (The real report is loaded in headless Chromium by
// cli_reproduce_test.)
#include "hevctl/report/reproduce_report.h"

#include <string>

#include <gtest/gtest.h>

namespace hevctl::report {
namespace {

study::ReproduceResult small_result() {
  study::ReproduceResult r;
  r.entries = {{.id = "table7.P.nominal.GM",
                .paper = "29.9",
                .ours = 29.885,
                .unit = "dB",
                .status = study::ComparisonStatus::kReproduced,
                .note = "margin <of> L & co"},
               {.id = "kharitonov.case2.margin",
                .paper = "0.139",
                .ours = 0.13838,
                .unit = "rad^2/s^2",
                .status = study::ComparisonStatus::kDiffers,
                .note = "a | pipe"}};
  study::Figure f;
  f.id = "fig13-uncertain-step-p";
  f.paper_number = "13";
  f.title = "Step";
  f.caption = "20 samples";
  f.panels.resize(1);
  r.figures = {f};
  r.assumptions = {{"scenario", "10 deg grade"}};
  return r;
}

TEST(ReproduceHtml, SectionsEntriesFiguresAndIssues) {
  const std::string h = reproduce_html(small_result(), "1.2.3", true);
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0U);
  EXPECT_NE(h.find("margin &lt;of&gt; L &amp; co"), std::string::npos);
  EXPECT_NE(h.find("<img src=\"figures/fig13-uncertain-step-p.svg\""), std::string::npos);
  EXPECT_NE(h.find("href=\"figures/fig13-uncertain-step-p.csv\""), std::string::npos);
  // Fig. 13 sits in Table 7's section, before the Kharitonov section.
  const auto t7 = h.find("<section id=\"table7\">");
  const auto fig = h.find("<figure id=\"fig13-uncertain-step-p\">");
  const auto kh = h.find("<section id=\"kharitonov\">");
  ASSERT_NE(t7, std::string::npos);
  ASSERT_NE(kh, std::string::npos);
  EXPECT_LT(t7, fig);
  EXPECT_LT(fig, kh);
  // The paper's issues are stated in the sections they bite in.
  EXPECT_NE(h.find("The paper: The printed lambda_r3,4 formula divides by 2 alpha_4"),
            std::string::npos);
  EXPECT_NE(h.find("id=\"render-check\""), std::string::npos);
  EXPECT_NE(h.find("1 reproduced"), std::string::npos);
  EXPECT_NE(h.find("hevctl 1.2.3"), std::string::npos);
  // Self-contained: nothing from the network.
  EXPECT_EQ(h.find("http://"), std::string::npos);
  EXPECT_EQ(h.find("https://"), std::string::npos);
  EXPECT_EQ(h.find("<link"), std::string::npos);
}

TEST(ReproduceHtml, WithoutFiguresHasNoImages) {
  const std::string h = reproduce_html(small_result(), "x", false);
  EXPECT_EQ(h.find("<img"), std::string::npos);
  EXPECT_NE(h.find("not rendered"), std::string::npos);
}

TEST(ReproduceMarkdown, TablesEscapeAndLinkFigures) {
  const std::string md = reproduce_markdown(small_result(), "x", true);
  EXPECT_NE(md.find("| kharitonov.case2.margin | 0.139 rad^2/s^2 | 0.13838 rad^2/s^2 | differs | "
                    "a \\| pipe |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("![Fig. 13: Step](figures/fig13-uncertain-step-p.svg)"), std::string::npos);
  EXPECT_NE(md.find("2 entries: 1 reproduced, 1 differs, 0 not_comparable"), std::string::npos);
}

TEST(ReproduceSectionCsv, QuotesCells) {
  const study::ReproduceResult r = small_result();
  const auto sections = reproduce_sections(r);
  ASSERT_EQ(sections.size(), 2U);
  EXPECT_EQ(sections[0].first, "table7");
  EXPECT_EQ(reproduce_section_csv(sections[1].second),
            "id,paper,ours,unit,status,note\n"
            "kharitonov.case2.margin,\"0.139\",\"0.13838\",\"rad^2/s^2\",differs,\"a | pipe\"\n");
}

TEST(FigureSection, PaperFiguresSitWithTheirTables) {
  EXPECT_EQ(figure_section("fig08-pid-speed"), "table4");
  EXPECT_EQ(figure_section("fig11-sm-mras-speed"), "table6");
  EXPECT_EQ(figure_section("fig17-reduced-controllers"), "routh");
  EXPECT_EQ(figure_section("mc-histograms-p"), "montecarlo");
  EXPECT_EQ(figure_section("unknown"), "figures");
}

}  // namespace
}  // namespace hevctl::report
