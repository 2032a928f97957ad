// SPDX-License-Identifier: GPL-3.0-or-later
//
// The embedded data/paper.toml: accessors, and consistency checks of the transcription (numbers
// of the paper that the paper itself relates, e.g. eq 61 is the range of eqs 29 and 30).
#include "hevctl/plant/paper_data.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/source_tree.h"

namespace hevctl::plant {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(PaperData, EmbeddedTextIsTheSourceFile) {
  const std::string_view text = paper_toml_text();
  ASSERT_FALSE(text.empty());
  EXPECT_TRUE(text.starts_with("# SPDX-License-Identifier: GPL-3.0-or-later\n"));
  EXPECT_EQ(text, test_support::read_source_file("data/paper.toml"))
      << "the embedded copy is stale: rebuild hevctl_plant";
}

TEST(PaperData, Accessors) {
  EXPECT_TRUE(paper_has("tf.G_N.den"));
  EXPECT_TRUE(paper_has("tf.G_N.den[5]"));
  EXPECT_FALSE(paper_has("tf.G_N.nothing"));
  // Eq (28) as printed.
  EXPECT_EQ(paper_array("tf.G_N.den"),
            (std::vector<double>{1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4}));
  EXPECT_EQ(paper_value("tf.G_N.den[1]"), 691.7);
  EXPECT_EQ(paper_value("hinf.iteration"), 7.0);  // a TOML integer, converted
  EXPECT_EQ(paper_value("hinf.vartheta"), 0.76563);
  EXPECT_EQ(paper_string("tf.G_N.equation"), "28");
  EXPECT_EQ(paper_rows("interval_plant.den").size(), 6u);
  const auto root = paper_keys("");
  ASSERT_GE(root.size(), 3u);
  EXPECT_EQ(root[0], "paper");
  EXPECT_EQ(root[1], "table1");
  EXPECT_EQ(root[2], "tf");
  const auto models = paper_keys("tf");
  ASSERT_GE(models.size(), 2u);
  EXPECT_EQ(models[0], "G_ETCS");  // file order, not alphabetical
  EXPECT_EQ(models[1], "G_vehicle");
}

TEST(PaperData, MissingKeysAndWrongTypesThrowNamingTheKey) {
  EXPECT_THAT([] { paper_value("tf.G_X.num"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("key 'tf.G_X.num' is not in data/paper.toml")));
  EXPECT_THAT([] { paper_value("tf.G_N.den"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("key 'tf.G_N.den' is not a number")));
  EXPECT_THAT(
      [] { paper_array("hinf.vartheta"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("key 'hinf.vartheta' is not an array")));
  EXPECT_THAT([] { paper_array("table2.rows"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not an array of numbers")));
  EXPECT_THAT([] { paper_rows("tf.G_N.den"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not an array of arrays")));
  EXPECT_THAT([] { paper_string("tf.G_N.den"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a string")));
  EXPECT_THAT([] { paper_keys("tf.G_N.den"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a table")));
}

// Eq (61)'s coefficient intervals are the elementwise range of eqs (29) and (30); same printed
// literals on both sides, so exact.
TEST(PaperDataConsistency, Eq61IsTheRangeOfEqs29And30) {
  const auto lower = paper_array("tf.G_L.den");
  const auto upper = paper_array("tf.G_U.den");
  const auto box = paper_rows("interval_plant.den");
  ASSERT_EQ(box.size(), lower.size());
  for (std::size_t k = 0; k < box.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(box[k][0], std::min(lower[k], upper[k]));
    EXPECT_EQ(box[k][1], std::max(lower[k], upper[k]));
  }
  const auto num = paper_rows("interval_plant.num");
  EXPECT_EQ(num[0][0], paper_value("tf.G_U.num[0]"));
  EXPECT_EQ(num[0][1], paper_value("tf.G_L.num[0]"));
}

// Eqs (63), (65), (67): the constant term of 1 + K G(s) over the box is K num + den(0).
TEST(PaperDataConsistency, CharacteristicConstantTerms) {
  const double num_lo = 1.7e7, num_hi = 1.87e8;  // eq (61)
  const double den0_lo = 5.5, den0_hi = 200.0;   // eq (61)
  // Eq (65), K = 1e-4: printed [1705.5, 18900] (tolerance: half a unit of the last digit).
  EXPECT_NEAR(paper_value("kharitonov.case2.char_lo[5]"), 1e-4 * num_lo + den0_lo, 0.05);
  EXPECT_NEAR(paper_value("kharitonov.case2.char_hi[5]"), 1e-4 * num_hi + den0_hi, 50.0);
  // Eq (67), K = 6.82e-5: printed [1164.9, 12953].
  EXPECT_NEAR(paper_value("kharitonov.case3.char_lo[5]"), 6.82e-5 * num_lo + den0_lo, 0.05);
  EXPECT_NEAR(paper_value("kharitonov.case3.char_hi[5]"), 6.82e-5 * num_hi + den0_hi, 0.5);
  // Eq (63), K = 1: printed [1.7e7, 1.87e8] is K num alone; the den(0) terms are omitted
  // (documented paper inconsistency; with them it would be [1.70000055e7, 1.870002e8], which
  // rounds to the same printed digits, so the omission is invisible at this precision).
  EXPECT_EQ(paper_value("kharitonov.case1.char_lo[5]"), num_lo);
  EXPECT_EQ(paper_value("kharitonov.case1.char_hi[5]"), num_hi);
}

// Eqs (64) and (66) are the Kharitonov polynomials (58) of eqs (63) and (65).
TEST(PaperDataConsistency, KharitonovPolynomialsFollowEq58) {
  // Eq (58), ascending powers: pattern[j][i % 4] says whether a_i takes its upper bound.
  const bool upper_bound[4][4] = {{false, false, true, true},
                                  {true, false, false, true},
                                  {false, true, true, false},
                                  {true, true, false, false}};
  for (const char* kase : {"kharitonov.case1", "kharitonov.case2"}) {
    const auto lo = paper_array(std::string(kase) + ".char_lo");
    const auto hi = paper_array(std::string(kase) + ".char_hi");
    const std::size_t n = lo.size() - 1;  // degree; arrays are highest power first
    for (int j = 0; j < 4; ++j) {
      const auto p = paper_array(std::string(kase) + ".polynomials.p" + std::to_string(j + 1));
      ASSERT_EQ(p.size(), lo.size());
      for (std::size_t i = 0; i <= n; ++i) {  // i = power
        SCOPED_TRACE(std::string(kase) + " p" + std::to_string(j + 1) + " s^" + std::to_string(i));
        EXPECT_EQ(p[n - i], upper_bound[j][i % 4] ? hi[n - i] : lo[n - i]);
      }
    }
  }
}

// The λ arithmetic printed after eqs (66) and (67): λ1 = λq3 − λr1, λ2 = λr3 − max(λq2, λq4),
// λ3 = min(λq2, λq4) − max(λr2, λr4), margin = min(λ1, λ2, λ3) (eq 60).
TEST(PaperDataConsistency, LambdaArithmetic) {
  for (const std::string kase : {"kharitonov.case2.lambda.", "kharitonov.case3.lambda."}) {
    SCOPED_TRACE(kase);
    auto v = [&](const char* key) { return paper_value(kase + key); };
    EXPECT_NEAR(v("lambda1"), v("q3") - v("r1"), 0.05);
    EXPECT_NEAR(v("lambda2"), v("r3") - std::max(v("q2"), v("q4")), 5e-4);
    // λ3 is printed to 3 decimals (0.139) or 2 (0.32); the λ inputs to 2-3 s.f.
    EXPECT_NEAR(v("lambda3"), std::min(v("q2"), v("q4")) - std::max(v("r2"), v("r4")), 5e-3);
    EXPECT_EQ(v("stability_margin"), std::min({v("lambda1"), v("lambda2"), v("lambda3")}));
  }
}

// The Appendix's Routh tables start with the alternate coefficients of eq (56), and the
// zeroth-order reduction is the printed robust gain.
TEST(PaperDataConsistency, RouthTablesStartWithEq56) {
  for (const char* part : {"num", "den"}) {
    const auto c = paper_array(std::string("tf.C_hinf.") + part);
    const auto rows = paper_rows(std::string("routh_tables.") +
                                 (std::string(part) == "num" ? "numerator" : "denominator"));
    ASSERT_EQ(rows.size(), 8u);
    for (std::size_t k = 0; k < c.size(); ++k) EXPECT_EQ(rows[k % 2][k / 2], c[k]) << part << k;
  }
  // 770.2 / 1.13e7 = 6.816e-5, printed 6.82e-5 (3 s.f.).
  EXPECT_NEAR(paper_value("tf.C_hinf_r0.num[0]") / paper_value("tf.C_hinf_r0.den[0]"),
              paper_value("routh_tables.reduced_gain"), 5e-8);
  EXPECT_EQ(paper_value("routh_tables.reduced_gain"),
            paper_value("kharitonov.case3.controller_gain"));
}

// Table 3: the reference models are 4/(p² + 2ζωn p + ωn²) and the printed properties follow
// from standard second-order formulas (Ogata, Modern Control Engineering, §5-3).
TEST(PaperDataConsistency, Table3ReferenceModels) {
  for (const char* rm : {"RM1", "RM2"}) {
    SCOPED_TRACE(rm);
    const std::string t = std::string("table3.") + rm + ".";
    const double zeta = paper_value(t + "zeta"), wn = paper_value(t + "omega_n");
    EXPECT_EQ(paper_array(std::string("tf.") + rm + ".den"),
              (std::vector<double>{1.0, 2 * zeta * wn, wn * wn}));
    EXPECT_NEAR(paper_value(t + "dominant_poles_re[0]"), -zeta * wn, 1e-12);
    EXPECT_NEAR(paper_value(t + "dominant_poles_im[0]"), wn * std::sqrt(1 - zeta * zeta), 5e-4);
    EXPECT_EQ(paper_value(t + "E_ss_ramp"), 2 * zeta / wn);  // ramp error of the unity loop
  }
  // RM-1 OS = 100 exp(-π ζ/√(1-ζ²)) = 4.599 %, printed 4.6 (2 s.f.; the text says 4.8).
  const double zeta = 0.7;
  EXPECT_NEAR(paper_value("table3.RM1.OS"),
              100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), 0.05);
  // RM-1 ST printed 2.86 = 4/(ζ ωn) = 2.857 (the 2 % estimate; exact settling is 2.99 s).
  EXPECT_NEAR(paper_value("table3.RM1.ST"), 4.0 / (0.7 * 2.0), 5e-3);
}

// Table 5 restates Table 4's nominal column; the drive profile's breakpoints follow from its
// rates (Sec. 6).
TEST(PaperDataConsistency, Tables4And5AndTheDriveProfile) {
  for (const char* c : {"PID", "STF_PID"}) {
    for (const char* index : {"IAE", "ISE"}) {
      EXPECT_EQ(paper_value(std::string("table4.") + c + "." + index + ".nominal"),
                paper_value(std::string("table5.") + c + "." + index))
          << c << " " << index;
    }
  }
  const auto t = paper_array("drive_profile.times");
  const auto v = paper_array("drive_profile.speeds");
  ASSERT_EQ(t.size(), v.size());
  EXPECT_EQ(v[2] - v[1], paper_value("drive_profile.acceleration") * (t[2] - t[1]));
  EXPECT_EQ(v[3] - v[4], paper_value("drive_profile.deceleration") * (t[4] - t[3]));
  EXPECT_EQ(t.back(), paper_value("drive_profile.duration"));
}

}  // namespace
}  // namespace hevctl::plant
