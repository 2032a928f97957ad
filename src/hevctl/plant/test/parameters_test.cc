// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/parameters.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/plant/paper_data.h"

namespace hevctl::plant {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

struct Row {
  const char* name;
  double nominal, lo, hi;  // Table 1, SI units; lo = hi = nominal where no interval is printed
};

// Reference: Table 1 of the paper, transcribed by hand here independently of data/paper.toml
// (r_tire converted from mm to m, θ0 = π/2).
constexpr double kHalfPi = 1.5707963267948966;
constexpr Row kTable1[] = {
    {"R_a", 2, 1.5, 2.5},          {"L_a", 0.003, 0.002, 0.004},
    {"K_b", 0.11, 0.07, 0.15},     {"N", 4, 2, 6},
    {"K_t", 0.1, 0.08, 0.12},      {"K_sp", 0.4, 0.3, 0.5},
    {"R_af", 0.002, 0.001, 0.003}, {"theta_0", kHalfPi, kHalfPi, kHalfPi},
    {"R_p", 0.0015, 0.001, 0.002}, {"B_m", 0.03, 0.02, 0.04},
    {"B_t", 0.002, 0.001, 0.003},  {"J_m", 0.001, 0.0008, 0.0012},
    {"J_g", 0.005, 0.003, 0.007},  {"m", 1000, 750, 1250},
    {"alpha", 0.48, 0.4, 0.56},    {"gamma", 12500, 10000, 15000},
    {"F_i", 6400, 5500, 7300},     {"tau_e", 0.5, 0.2, 0.8},
    {"b_w", 0.035, 0.03, 0.04},    {"r_tire", 0.07, 0.05, 0.09},
    {"mu", 0.011, 0.01, 0.012},    {"g", 9.8, 9.8, 9.8},
};

TEST(Parameters, NominalLowerUpperColumnsAreTable1) {
  const Parameters nominal = nominal_parameters();
  const Parameters lower = lower_parameters();
  const Parameters upper = upper_parameters();
  ASSERT_EQ(parameter_names().size(), std::size(kTable1));
  for (const Row& row : kTable1) {
    SCOPED_TRACE(row.name);
    // Same decimal literals on both sides: exact.
    EXPECT_EQ(get(nominal, row.name), row.nominal);
    EXPECT_EQ(get(lower, row.name), row.lo);
    EXPECT_EQ(get(upper, row.name), row.hi);
  }
  EXPECT_EQ(get(table1_parameters(TableColumn::kLower), "m"), 750.0);
  EXPECT_EQ(get(table1_parameters(TableColumn::kUpper), "m"), 1250.0);
  EXPECT_EQ(get(table1_parameters(TableColumn::kNominal), "m"), 1000.0);
}

TEST(Parameters, NamesFollowTable1Order) {
  const auto& names = parameter_names();
  for (std::size_t i = 0; i < std::size(kTable1); ++i) EXPECT_EQ(names[i], kTable1[i].name);
}

TEST(Parameters, DerivedJAndBMatchTable1Nominal) {
  // Reference: Table 1 prints J = 0.021 kg m² and B = 0.482 N m s/rad; both are printed to the
  // third decimal, so the tolerance is half a unit there. Hand calculation (eq 6):
  // J = 4²·0.001 + 0.005 = 0.021, B = 4²·0.03 + 0.002 = 0.482.
  const Parameters p = nominal_parameters();
  EXPECT_NEAR(p.J(), 0.021, 5e-4);
  EXPECT_NEAR(p.B(), 0.482, 5e-4);
  EXPECT_NEAR(p.J(), 0.021, 1e-15);  // exact to rounding, in fact
  EXPECT_NEAR(p.B(), 0.482, 1e-15);
  const LumpedMechanics printed = printed_lumped_mechanics(TableColumn::kNominal);
  EXPECT_EQ(printed.J, 0.021);
  EXPECT_EQ(printed.B, 0.482);
}

// Finding (documented, not a paper value being reproduced): Table 1's printed J and B
// intervals are not the interval arithmetic of eq (6) over the component rows. All components
// are positive, so the exact range of N²Jm + Jg over the box is its value at the lower and upper
// columns.
TEST(Parameters, PrintedJAndBIntervalsVersusIntervalArithmetic) {
  const Parameters lower = lower_parameters();
  const Parameters upper = upper_parameters();
  // Hand calculation: J ∈ [2²·0.0008 + 0.003, 6²·0.0012 + 0.007] = [0.0062, 0.0502];
  // B ∈ [2²·0.02 + 0.001, 6²·0.04 + 0.003] = [0.081, 1.443].
  EXPECT_NEAR(lower.J(), 0.0062, 1e-15);
  EXPECT_NEAR(upper.J(), 0.0502, 1e-15);
  EXPECT_NEAR(lower.B(), 0.081, 1e-15);
  EXPECT_NEAR(upper.B(), 1.443, 1e-15);

  const LumpedMechanics printed_lo = printed_lumped_mechanics(TableColumn::kLower);
  const LumpedMechanics printed_hi = printed_lumped_mechanics(TableColumn::kUpper);
  // Table 1 prints J ∈ [0.009, 0.0502], B ∈ [0.082, 1.443].
  EXPECT_EQ(printed_lo.J, 0.009);
  EXPECT_EQ(printed_hi.J, 0.0502);
  EXPECT_EQ(printed_lo.B, 0.082);
  EXPECT_EQ(printed_hi.B, 1.443);
  // Upper ends agree to the printed digits (0.0502: 4th decimal; 1.443: 3rd decimal).
  EXPECT_NEAR(upper.J(), printed_hi.J, 5e-5);
  EXPECT_NEAR(upper.B(), printed_hi.B, 5e-4);
  // Lower ends do not: 0.0062 vs 0.009 (printed is 45 % high) and 0.081 vs 0.082.
  EXPECT_GT(std::abs(lower.J() - printed_lo.J), 5e-4);
  EXPECT_NEAR(printed_lo.J - lower.J(), 0.0028, 1e-12);
  EXPECT_GT(std::abs(lower.B() - printed_lo.B), 5e-4);
  EXPECT_NEAR(printed_lo.B - lower.B(), 0.001, 1e-12);
  // What the printed lower ends coincide with: N at its lower end and the other component(s)
  // nominal, 2²·0.001 + 0.005 = 0.009 and 2²·0.02 + 0.002 = 0.082.
  const Parameters nominal = nominal_parameters();
  EXPECT_NEAR(lower.N * lower.N * nominal.J_m + nominal.J_g, printed_lo.J, 1e-15);
  EXPECT_NEAR(lower.N * lower.N * lower.B_m + nominal.B_t, printed_lo.B, 1e-15);
  // The interval arithmetic is recorded next to the printed row in the data file.
  EXPECT_EQ(paper_array("table1.J.interval_arithmetic"), (std::vector<double>{0.0062, 0.0502}));
  EXPECT_EQ(paper_array("table1.B.interval_arithmetic"), (std::vector<double>{0.081, 1.443}));
}

TEST(Parameters, TableListsEveryNumericRowWithIntervals) {
  const std::vector<Parameter> table = parameter_table();
  // Table 1 has 25 rows; β ("Variable") has no number: 22 parameters + the printed J and B.
  ASSERT_EQ(table.size(), 24u);
  EXPECT_EQ(table.front().symbol, "R_a");
  EXPECT_EQ(table.front().description, "Armature resistance");
  EXPECT_EQ(table.front().unit, "ohm");
  EXPECT_EQ(table.back().symbol, "g");
  int derived = 0;
  for (const Parameter& row : table) {
    SCOPED_TRACE(row.symbol);
    EXPECT_FALSE(row.description.empty());
    EXPECT_FALSE(row.unit.empty());
    if (row.symbol == "theta_0" || row.symbol == "g") {
      EXPECT_FALSE(row.interval.has_value());
    } else {
      ASSERT_TRUE(row.interval.has_value());
      EXPECT_TRUE(row.interval->contains(row.nominal));
    }
    if (row.derived) {
      ++derived;
      EXPECT_TRUE(row.symbol == "J" || row.symbol == "B");
    }
  }
  EXPECT_EQ(derived, 2);
  // Rows J and B sit between J_g and m, as in Table 1.
  EXPECT_EQ(table[13].symbol, "J");
  EXPECT_EQ(table[14].symbol, "B");
  EXPECT_EQ(table[13].interval->lo, 0.009);
  // r_tire is stored in SI (Table 1 prints 70 mm, [50, 90]).
  EXPECT_EQ(table[21].symbol, "r_tire");
  EXPECT_EQ(table[21].unit, "m");
  EXPECT_EQ(table[21].interval->hi, 0.09);
}

TEST(Parameters, ValidateAcceptsTheTable1Columns) {
  EXPECT_NO_THROW(validate(nominal_parameters()));
  EXPECT_NO_THROW(validate(lower_parameters()));
  EXPECT_NO_THROW(validate(upper_parameters()));
}

TEST(Parameters, ValidateNamesTheOffendingParameterAndValue) {
  struct Case {
    const char* name;
    double Parameters::*member;
    double value;
    const char* requirement;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      {"R_a", &Parameters::R_a, -1.0, "> 0"},    {"L_a", &Parameters::L_a, 0.0, "> 0"},
      {"N", &Parameters::N, -4.0, "> 0"},        {"J_m", &Parameters::J_m, 0.0, "> 0"},
      {"J_g", &Parameters::J_g, -0.005, "> 0"},  {"m", &Parameters::m, 0.0, "> 0"},
      {"tau_e", &Parameters::tau_e, 0.0, "> 0"}, {"r_tire", &Parameters::r_tire, -0.07, "> 0"},
      {"g", &Parameters::g, 0.0, "> 0"},         {"B_m", &Parameters::B_m, -0.03, ">= 0"},
      {"mu", &Parameters::mu, -0.011, ">= 0"},   {"alpha", &Parameters::alpha, nan, "finite"},
      {"F_i", &Parameters::F_i, inf, "finite"},  {"theta_0", &Parameters::theta_0, -inf, "finite"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Parameters p = nominal_parameters();
    p.*c.member = c.value;  // bypasses set()'s own check to exercise validate()
    EXPECT_THAT([&] { validate(p); }, ThrowsMessage<std::invalid_argument>(AllOf(
                                          HasSubstr(std::string("parameter ") + c.name + " = "),
                                          HasSubstr(c.requirement))));
  }
  Parameters p = nominal_parameters();
  p.m = -1000.0;
  EXPECT_THAT([&] { validate(p); }, ThrowsMessage<std::invalid_argument>(HasSubstr("m = -1000")));
  // Boundary values that are allowed.
  p = nominal_parameters();
  p.B_m = 0.0;
  p.R_af = 0.0;
  p.F_i = -500.0;
  EXPECT_NO_THROW(validate(p));
}

TEST(Parameters, DefaultConstructedIsRejected) {
  EXPECT_THAT([] { validate(Parameters{}); }, ThrowsMessage<std::invalid_argument>(
                                                  HasSubstr("parameter R_a = nan must be finite")));
}

TEST(Parameters, SetAndGetByName) {
  Parameters p = nominal_parameters();
  set(p, "R_a", 2.1);
  EXPECT_EQ(p.R_a, 2.1);
  EXPECT_EQ(get(p, "R_a"), 2.1);
  set(p, "tau_e", 0.3);
  EXPECT_EQ(p.tau_e, 0.3);
  set(p, "N", 5.0);
  EXPECT_NEAR(p.J(), 25 * 0.001 + 0.005, 1e-15);
  for (const std::string& name : parameter_names()) {
    Parameters q = nominal_parameters();
    set(q, name, get(q, name));
    EXPECT_EQ(get(q, name), get(nominal_parameters(), name)) << name;
  }
}

TEST(Parameters, SetRejectsUnknownNamesListingTheValidOnes) {
  Parameters p = nominal_parameters();
  EXPECT_THAT([&] { set(p, "Ra", 2.1); }, ThrowsMessage<std::invalid_argument>(AllOf(
                                              HasSubstr("unknown parameter 'Ra'"),
                                              HasSubstr("R_a, L_a, K_b, N,"), HasSubstr("mu, g"))));
  EXPECT_THAT([&] { (void)get(p, "J"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown parameter 'J'")));
}

TEST(Parameters, SetRejectsOutOfRangeValues) {
  Parameters p = nominal_parameters();
  EXPECT_THAT([&] { set(p, "m", -1.0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("parameter m = -1 must be > 0")));
  EXPECT_EQ(p.m, 1000.0);  // unchanged
  EXPECT_THAT([&] { set(p, "b_w", std::numeric_limits<double>::quiet_NaN()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("b_w")));
}

TEST(Interval, ValidatesAndMeasures) {
  const Interval i(1.5, 2.5);
  EXPECT_TRUE(i.contains(2.0));
  EXPECT_TRUE(i.contains(1.5));
  EXPECT_FALSE(i.contains(2.6));
  EXPECT_EQ(i.width(), 1.0);
  EXPECT_EQ(i.midpoint(), 2.0);
  EXPECT_NO_THROW(Interval(3.0, 3.0));
  EXPECT_THAT([] { Interval(2.5, 1.5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("lo = 2.5, hi = 1.5")));
  EXPECT_THROW(Interval(std::numeric_limits<double>::quiet_NaN(), 1.0), std::invalid_argument);
  EXPECT_THROW(Interval(0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::plant
