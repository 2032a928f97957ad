// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's Kharitonov cases (Sec. 5.3, eqs 61-67) assembled from data/paper.toml. Reference
// values: the numbers printed after eqs (66) and (67), compared to their printed digits
// (compare_to_printed); the verdicts stated in the text.
#include "hevctl/study/kharitonov_cases.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/study/comparison.h"

namespace hevctl::study {
namespace {

TEST(KharitonovCases, Case1IsUnstableAndFlagsEq63) {
  const KharitonovCase c = kharitonov_case(1);
  EXPECT_EQ(c.equation, "63");
  EXPECT_EQ(c.gain, 1.0);
  EXPECT_FALSE(c.paper_robustly_stable);
  EXPECT_FALSE(c.kharitonov.robustly_stable);
  EXPECT_FALSE(c.from_plant_robustly_stable);
  EXPECT_TRUE(c.constant_term_omits_open_loop);
  EXPECT_NE(c.note.find("omits"), std::string::npos) << c.note;
  EXPECT_EQ(c.printed.status, robust::LambdaStatus::kComplexRoots);
  EXPECT_FALSE(c.paper_lambda.has_value());
  // From eq (61) the constant is [1.7e7 + 5.5, 1.87e8 + 200].
  EXPECT_DOUBLE_EQ(c.from_plant.upper_coefficient(0), 1.87e8 + 200.0);
}

TEST(KharitonovCases, Cases2And3ReproduceThePrintedLambdas) {
  struct Row {
    int number;
    const char *r1, *r2, *r3, *r4, *q3, *q4, *margin;
  };
  // After eqs (66) and (67). q4 = 21 and the margins are compared to their printed digits; the
  // margin 0.139 of case 2 is 0.71 − 0.571 from the paper's rounded operands, ours 0.1384.
  for (const Row& row : {Row{2, "138.9", "0.0187", "58.97", "0.571", "11879", "21", "0.139"},
                         Row{3, "138.9", "0.0128", "59.152", "0.39", "11879", "21", "0.32"}}) {
    const KharitonovCase c = kharitonov_case(row.number);
    ASSERT_TRUE(c.paper_lambda.has_value());
    EXPECT_TRUE(c.paper_robustly_stable);
    EXPECT_TRUE(c.kharitonov.robustly_stable);
    EXPECT_TRUE(c.from_plant_robustly_stable);
    EXPECT_FALSE(c.constant_term_omits_open_loop);
    EXPECT_EQ(compare_to_printed(row.r1, c.printed.r1), ComparisonStatus::kReproduced);
    EXPECT_EQ(compare_to_printed(row.r2, c.printed.r2), ComparisonStatus::kReproduced);
    EXPECT_EQ(compare_to_printed(row.r3, c.printed.r3), ComparisonStatus::kReproduced);
    EXPECT_EQ(compare_to_printed(row.r4, c.printed.r4), ComparisonStatus::kReproduced);
    EXPECT_EQ(compare_to_printed(row.q3, c.printed.q3), ComparisonStatus::kReproduced);
    EXPECT_EQ(compare_to_printed(row.q4, c.printed.q4), ComparisonStatus::kReproduced);
    // The corrected r3 does not reproduce the printed one (it divides by 2 β4).
    EXPECT_EQ(compare_to_printed(row.r3, c.corrected.r3), ComparisonStatus::kDiffers);
    EXPECT_NEAR(c.printed.margin, c.paper_lambda->margin, 0.0055);
    EXPECT_GT(c.corrected.margin, c.printed.margin);
  }
  EXPECT_EQ(compare_to_printed("0.32", kharitonov_case(3).printed.margin),
            ComparisonStatus::kReproduced);
  EXPECT_EQ(compare_to_printed("0.139", kharitonov_case(2).printed.margin),
            ComparisonStatus::kDiffers);
}

TEST(KharitonovCases, PlantAndErrors) {
  const robust::IntervalPlant g = paper_interval_plant();
  EXPECT_EQ(g.den.degree(), 5);
  EXPECT_EQ(g.num.degree(), 0);
  EXPECT_EQ(g.den.lower_coefficient(4), 655.0);
  EXPECT_EQ(g.den.upper_coefficient(0), 200.0);
  EXPECT_EQ(kharitonov_cases().size(), 3u);
  EXPECT_THROW(kharitonov_case(4), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::study
