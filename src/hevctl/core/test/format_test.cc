// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/core/format.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hevctl::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(FormatNumberTest, NonFiniteSpelling) {
  EXPECT_EQ(format_number(kNaN), "undefined");
  EXPECT_EQ(format_number(-kNaN), "undefined");
  EXPECT_EQ(format_number(kInf), "inf");
  EXPECT_EQ(format_number(-kInf), "-inf");
  EXPECT_EQ(format_number(kNaN, 6, " dB"), "undefined");
  EXPECT_EQ(format_number(-kInf, 6, " dB"), "-inf");
}

TEST(FormatNumberTest, SignificantDigits) {
  EXPECT_EQ(format_number(1234.5678), "1234.57");
  EXPECT_EQ(format_number(1234.5678, 3), "1.23e+03");
  EXPECT_EQ(format_number(1234.5678, 10), "1234.5678");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.3");
  EXPECT_EQ(format_number(-2.5e-7, 4), "-2.5e-07");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(3.0, 6, " deg"), "3 deg");
}

TEST(FormatValueTest, ShortestRoundTrip) {
  EXPECT_EQ(format_value(30.8), "30.8");
  EXPECT_EQ(format_value(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_value(1e-6), "1e-06");
  EXPECT_EQ(format_value(-4.0), "-4");
  for (const double x : {30.8, 1.0 / 3.0, 2.5e-300, -1e300, 6.02214076e23, 0.1 + 0.2}) {
    EXPECT_EQ(std::stod(format_value(x)), x) << format_value(x);
  }
}

TEST(FormatValueTest, NonFiniteSpellingReadsBack) {
  EXPECT_EQ(format_value(kNaN), "nan");
  EXPECT_TRUE(std::isnan(std::stod(format_value(kNaN))));
  EXPECT_EQ(std::stod(format_value(-kInf)), -kInf);
  EXPECT_EQ(format_value(kInf), "inf");
  EXPECT_EQ(format_value(-kInf), "-inf");
}

TEST(FormatTenDigitsTest, PrintfG10) {
  EXPECT_EQ(format_ten_digits(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(format_ten_digits(0.1 + 0.2), "0.3");
  EXPECT_EQ(format_ten_digits(-4.0), "-4");
  EXPECT_EQ(format_ten_digits(1e-6), "1e-06");
  EXPECT_EQ(format_ten_digits(12345678901.0), "1.23456789e+10");
  EXPECT_EQ(format_ten_digits(-1e300), "-1e+300");
  EXPECT_EQ(format_ten_digits(kNaN), "nan");
  EXPECT_EQ(format_ten_digits(kInf), "inf");
  EXPECT_EQ(format_ten_digits(-kInf), "-inf");
}

}  // namespace
}  // namespace hevctl::core
