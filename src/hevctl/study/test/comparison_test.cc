// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/comparison.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hevctl::study {
namespace {

TEST(PrintedHalfUlp, FromTheLastPrintedDigit) {
  EXPECT_DOUBLE_EQ(printed_half_ulp("12.51"), 0.005);
  EXPECT_DOUBLE_EQ(printed_half_ulp("7906"), 0.5);
  EXPECT_DOUBLE_EQ(printed_half_ulp("1.13e7"), 5e4);
  EXPECT_DOUBLE_EQ(printed_half_ulp("0.002"), 0.0005);
  EXPECT_DOUBLE_EQ(printed_half_ulp("6.82e-5"), 5e-8);
  EXPECT_THROW(printed_half_ulp("12,5"), std::invalid_argument);
  EXPECT_THROW(printed_half_ulp(""), std::invalid_argument);
}

TEST(CompareToPrinted, RoundingDecides) {
  // Table 7, P nominal: the paper prints GM 29.9 dB; ours is 29.885 (rounds to 29.9).
  EXPECT_EQ(compare_to_printed("29.9", 29.885), ComparisonStatus::kReproduced);
  // The root-locus "0.002" against the exact 0.0031207 (DESIGN.md: known gap).
  EXPECT_EQ(compare_to_printed("0.002", 0.0031207), ComparisonStatus::kDiffers);
  EXPECT_EQ(compare_to_printed("1.0", std::numeric_limits<double>::quiet_NaN()),
            ComparisonStatus::kNotComparable);
  EXPECT_EQ(to_string(ComparisonStatus::kNotComparable), "not_comparable");
}

}  // namespace
}  // namespace hevctl::study
