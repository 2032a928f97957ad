// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reduce` and the paper's own reduction case: the Routh arrays of eq (56) and the
// reduced controllers against the Appendix (data/paper.toml, [routh_tables] and
// tf.C_hinf_r2/r1/r0) to the digits printed there, and the command's JSON contract, closed-loop
// re-verification and one-line errors. Where the Appendix differs from the exact arithmetic the
// tests pin the difference and show where it comes from (docs/reduction.md).
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/lti/reduction.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/test_support/files.h"
#include "hevctl/test_support/json_systems.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;
using hevctl::test_support::polynomial_response;
using hevctl::test_support::realization_response;
namespace lti = hevctl::lti;
namespace plant = hevctl::plant;

// Significant digits of a printed value (stored exactly as printed in data/paper.toml): the
// digits of its shortest representation without leading and trailing zeros (2.04e4 -> 3,
// 5e5 -> 1, 770.2 -> 4).
int printed_digits(double printed) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", std::fabs(printed));
  std::string mantissa(buf);
  const auto e = mantissa.find('e');
  if (e != std::string::npos) mantissa.resize(e);
  std::string digits;
  for (char ch : mantissa) {
    if (ch >= '0' && ch <= '9') digits += ch;
  }
  const auto first = digits.find_first_not_of('0');
  const auto last = digits.find_last_not_of('0');
  return first == std::string::npos ? 1 : static_cast<int>(last - first + 1);
}

// Half a unit in the last printed digit.
double printed_tolerance(double printed) {
  if (printed == 0.0) return 0.0;
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(printed))));
  return 0.5 * std::pow(10.0, exponent - printed_digits(printed) + 1) * (1.0 + 1e-12);
}

bool agrees_to_printed_digits(double ours, double printed) {
  return std::abs(ours - printed) <= printed_tolerance(printed);
}

TEST(PrintedDigits, Examples) {
  EXPECT_EQ(printed_digits(2.04e4), 3);
  EXPECT_EQ(printed_digits(5e5), 1);
  EXPECT_EQ(printed_digits(770.2), 4);
  EXPECT_EQ(printed_digits(0.23), 2);
  EXPECT_EQ(printed_digits(1.13e7), 3);
  EXPECT_TRUE(agrees_to_printed_digits(20374.0, 2.04e4));
  EXPECT_FALSE(agrees_to_printed_digits(20340.0, 2.04e4));
}

struct Cell {
  std::size_t row;
  std::size_t col;
};

// Compares an array with the Appendix's printed one entry by entry; `differs` lists the
// entries where the exact computation does not round to the printed digits.
void expect_table_matches(const std::vector<std::vector<double>>& ours,
                          const std::vector<std::vector<double>>& printed,
                          const std::vector<Cell>& differs, const char* which) {
  ASSERT_EQ(ours.size(), printed.size()) << which;
  for (std::size_t i = 0; i < printed.size(); ++i) {
    ASSERT_EQ(ours[i].size(), printed[i].size()) << which << " row s^" << 7 - i;
    for (std::size_t j = 0; j < printed[i].size(); ++j) {
      bool expected_to_differ = false;
      for (const Cell& c : differs) expected_to_differ |= c.row == i && c.col == j;
      EXPECT_EQ(agrees_to_printed_digits(ours[i][j], printed[i][j]), !expected_to_differ)
          << which << " row s^" << 7 - i << " entry " << j << ": ours " << ours[i][j]
          << ", Appendix " << printed[i][j];
    }
  }
}

TEST(PaperAppendix, RouthTablesOfEq56) {
  // Appendix, "Routh's table for the numerator/denominator", from eq (56) as printed.
  const lti::TransferFunction c = plant::paper_transfer_function("C_hinf");
  const auto num = lti::routh_table(c.num());
  const auto den = lti::routh_table(c.den());
  ASSERT_TRUE(num.complete);
  ASSERT_TRUE(den.complete);
  // Every denominator entry rounds to the printed digits. In the numerator two entries do
  // not: s^3 first entry, printed 1968250 (ours 1965420.6, equal only to 3 digits, 1.97e6) and
  // s^2 first entry, printed 2.73e6 (ours 2.7117e6).
  expect_table_matches(den.rows, plant::paper_rows("routh_tables.denominator"), {}, "denominator");
  expect_table_matches(num.rows, plant::paper_rows("routh_tables.numerator"), {{4, 0}, {5, 0}},
                       "numerator");
  EXPECT_NEAR(num.rows[4][0], 1.97e6, 0.005e6);
  EXPECT_NEAR(num.rows[5][0], 2.7117e6, 0.00005e6);
}

TEST(PaperAppendix, DifferingEntriesComeFromRoundedIntermediateRows) {
  // Replaying the recursion on the Appendix's own rounded rows s^5 = [2.04e4, 2.1e6, 1.53e6]
  // and s^4 = [4.8e5, 3.1e6, 770.2] gives 2.1e6 - (2.04e4/4.8e5) 3.1e6 = 1968250 exactly, the
  // printed s^3 entry; then s^2 = 3.1e6 - (4.8e5/1968250) 1.53e6 = 2.7269e6, printed 2.73e6.
  const auto printed = plant::paper_rows("routh_tables.numerator");
  const auto s3 = lti::routh_next_row(printed[2], printed[3]);
  EXPECT_NEAR(s3[0], 1968250.0, 1e-6);
  EXPECT_NEAR(s3[0], printed[4][0], 1e-6);
  const auto s2 = lti::routh_next_row(printed[3], printed[4]);
  EXPECT_TRUE(agrees_to_printed_digits(s2[0], printed[5][0])) << s2[0];
}

TEST(PaperAppendix, ReducedControllers) {
  // Appendix: (2.73e6 s^2 + 1.53e6 s + 770.2)/(1.16e9 s^2 + 1.13e9 s + 1.13e7),
  // (1.53e6 s + 770.2)/(1.13e9 s + 1.13e7) and 770.2/1.13e7 (= 6.82e-5, Section 5.3 Case 3).
  // The order-2 numerator's leading 2.73e6 is the rounded-row value above (exact: 2.7117e6).
  const lti::TransferFunction c = plant::paper_transfer_function("C_hinf");
  for (int k = 0; k <= 2; ++k) {
    const lti::TransferFunction ours = lti::routh_table_reduction(c, k).reduced;
    const lti::TransferFunction paper =
        plant::paper_transfer_function("C_hinf_r" + std::to_string(k));
    const auto& on = ours.num().coefficients();
    const auto& od = ours.den().coefficients();
    const auto& pn = paper.num().coefficients();
    const auto& pd = paper.den().coefficients();
    ASSERT_EQ(on.size(), pn.size()) << "order " << k;
    ASSERT_EQ(od.size(), pd.size()) << "order " << k;
    for (std::size_t i = 0; i < pn.size(); ++i) {
      const bool expected_to_differ = k == 2 && i == 0;
      EXPECT_EQ(agrees_to_printed_digits(on[i], pn[i]), !expected_to_differ)
          << "order " << k << " numerator " << i << ": ours " << on[i] << ", Appendix " << pn[i];
    }
    for (std::size_t i = 0; i < pd.size(); ++i) {
      EXPECT_TRUE(agrees_to_printed_digits(od[i], pd[i]))
          << "order " << k << " denominator " << i << ": ours " << od[i] << ", Appendix " << pd[i];
    }
    // The DC gain of every order is exactly that of eq (56): 770.2/1.13e7.
    EXPECT_DOUBLE_EQ(ours.dcgain(), 770.2 / 1.13e7);
  }
  // Section 5.3 Case 3 and the Appendix: 6.82e-5 to the 3 digits printed.
  EXPECT_TRUE(agrees_to_printed_digits(lti::routh_table_reduction(c, 0).reduced.dcgain(),
                                       plant::paper_value("routh_tables.reduced_gain")));
}

// --- the command ----------------------------------------------------------------------------

TEST(ReduceCli, RouthZerothOrderJson) {
  const CommandResult r = run("reduce --controller paper:C_hinf --method routh --order 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.at("num").size(), 1u);
  ASSERT_EQ(j.at("den").size(), 1u);
  // Appendix: 770.2/1.13e7 = 6.82e-5 (eq 56's constant terms exactly).
  EXPECT_DOUBLE_EQ(j.at("num")[0].get<double>(), 770.2);
  EXPECT_DOUBLE_EQ(j.at("den")[0].get<double>(), 1.13e7);
  EXPECT_NEAR(j.at("dcgain").get<double>(), 6.82e-5, 0.005e-5);
  ASSERT_EQ(j.at("routh_table").at("numerator").size(), 8u);
  ASSERT_EQ(j.at("routh_table").at("denominator").size(), 8u);
  EXPECT_EQ(j.at("routh_table").at("numerator")[0].size(), 4u);
  EXPECT_EQ(j.at("routh_table").at("numerator")[7].size(), 1u);
  const json& cl = j.at("closed_loop");
  for (const char* k : {"stable", "gain_margin_db", "phase_margin_deg", "overshoot_pct",
                        "rise_time_s", "settling_time_s"}) {
    EXPECT_TRUE(cl.contains(k)) << k;
  }
  EXPECT_TRUE(cl.at("stable").get<bool>());
  // The paper prints the Appendix beside ours for eq (56).
  EXPECT_EQ(j.at("paper").at("routh_table").at("numerator").size(), 8u);
  EXPECT_DOUBLE_EQ(j.at("paper").at("reduced_gain").get<double>(), 6.82e-5);
}

TEST(ReduceCli, ZerothOrderLoopIsTheGainLoop) {
  // C_r = 770.2/1.13e7 is a proportional gain: its loop with G_N must be the gain:K loop of
  // `hevctl analyze` with the same K (same library calls, so compared to 1e-9 relative).
  const CommandResult r = run("reduce --controller paper:C_hinf --method routh --order 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json cl = json::parse(r.out).at("closed_loop");
  char spec[64];
  std::snprintf(spec, sizeof spec, "gain:%.17g", 770.2 / 1.13e7);
  const CommandResult a =
      run(std::string("analyze --plant paper:G_N --controller ") + spec + " --json");
  ASSERT_EQ(a.status, 0) << a.err;
  const json loop = json::parse(a.out).at("loop");
  EXPECT_NEAR(cl.at("gain_margin_db").get<double>(),
              loop.at("margins").at("gain_margin_db").get<double>(), 1e-9 * 40);
  EXPECT_NEAR(cl.at("phase_margin_deg").get<double>(),
              loop.at("margins").at("phase_margin_deg").get<double>(), 1e-9 * 90);
  EXPECT_NEAR(cl.at("rise_time_s").get<double>(), loop.at("step").at("rise_time_s").get<double>(),
              1e-9 * 30);
}

TEST(ReduceCli, HuttonFriedlandKeepsDcGainAndReportsAlphaBeta) {
  const CommandResult r =
      run("reduce --controller paper:C_hinf --method hutton-friedland --order 2 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("den").size(), 3u);
  EXPECT_EQ(j.at("alpha").size(), 7u);
  EXPECT_EQ(j.at("beta").size(), 7u);
  // Hutton & Friedland (1975): the DC gain (first power-series coefficient) is kept.
  EXPECT_NEAR(j.at("dcgain").get<double>(), 770.2 / 1.13e7, 1e-9 * 770.2 / 1.13e7);
  EXPECT_FALSE(j.contains("paper"));
}

TEST(ReduceCli, BalancedReportsHankelSingularValues) {
  const CommandResult r =
      run("reduce --controller paper:C_hinf --method balanced --order 2 --json");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const json j = json::parse(r.out);
  const json& hsv = j.at("hankel_singular_values");
  ASSERT_EQ(hsv.size(), 7u);
  for (std::size_t i = 1; i < hsv.size(); ++i) {
    EXPECT_GE(hsv[i - 1].get<double>(), hsv[i].get<double>());
  }
  double tail = 0.0;
  for (std::size_t i = 2; i < hsv.size(); ++i) tail += hsv[i].get<double>();
  EXPECT_NEAR(j.at("error_bound").get<double>(), 2.0 * tail, 1e-12 * hsv[0].get<double>());
  EXPECT_EQ(j.at("den").size(), 3u);
  EXPECT_EQ(j.at("unstable_states").get<int>(), 0);
}

TEST(ReduceCli, UnstableReducedLoopStillReportsAndExitsOne) {
  // Balanced truncation to order 0 leaves D = 0.23 (eq 56's leading coefficients 0.23/1), far
  // above G_N's largest stabilising gain 0.00312 (hevctl analyze): the loop is unstable.
  const CommandResult r =
      run("reduce --controller paper:C_hinf --method balanced --order 0 --json");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_DOUBLE_EQ(j.at("num")[0].get<double>(), 0.23);
  EXPECT_FALSE(j.at("closed_loop").at("stable").get<bool>());
  EXPECT_TRUE(j.at("closed_loop_full_controller").at("stable").get<bool>());
}

TEST(ReduceCli, HumanSummaryByDefault) {
  const CommandResult r = run("reduce --controller paper:C_hinf --method routh --order 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Routh table of the numerator"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paper"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed loop"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('{'), std::string::npos);
}

TEST(ReduceCli, BadInputIsOneLineExitTwo) {
  struct Case {
    const char* args;
    const char* named;
  };
  for (const Case& c : {Case{"--controller paper:C_hinf --order 7", "7"},
                        Case{"--controller paper:C_hinf --order 9", "9"},
                        Case{"--controller paper:C_hinf --order -1", "-1"},
                        Case{"--controller paper:C_hinf --order 1.5", "1.5"},
                        Case{"--controller paper:C_hinf --order 1 --method pade", "pade"},
                        Case{"--controller '1/(s+' --order 1", "--controller"},
                        Case{"--controller gain:3 --order 0", "gain:3"}}) {
    const CommandResult r = run(std::string("reduce ") + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

}  // namespace

namespace {

// --out DIR/controller.json: the --json document plus the reduced controller's realization,
// whose transfer function is the printed num/den (checked at frequencies across the
// controller's pole range, eq 56: 0.01 ... 700 rad/s); balanced for the Routh methods
// (lti::balanced_realization), the truncation's own state space for balanced truncation.
// (Orders whose reduced loop with G_N is stable: an unstable one exits 1 and writes nothing.)
TEST(ReduceCli, OutWritesControllerWithRealization) {
  struct Case {
    const char* method;
    int order;
    const char* form;
  };
  for (const Case& c : {Case{"routh", 2, "balanced"}, Case{"hutton-friedland", 4, "balanced"},
                        Case{"balanced", 3, "as-synthesized"}, Case{"routh", 0, "balanced"}}) {
    SCOPED_TRACE(c.method + std::string(" order ") + std::to_string(c.order));
    const std::filesystem::path dir = hevctl::test_support::fresh_path("reduce_out");
    const CommandResult r = run(std::string("reduce --json --method ") + c.method + " --order " +
                                std::to_string(c.order) + " --no-figures --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const json printed = json::parse(r.out);
    const json file = json::parse(read_file(dir / "controller.json"));
    json without = file;
    without.erase("realization");
    EXPECT_EQ(without, printed);
    const json& real = file.at("realization");
    EXPECT_EQ(real.at("form").get<std::string>(), c.form);
    EXPECT_EQ(real.at("order").get<int>(), c.order);
    for (double w : {1e-3, 0.05, 1.0, 30.0, 700.0}) {
      const std::complex<double> want =
          polynomial_response(printed.at("num"), printed.at("den"), w);
      EXPECT_LT(std::abs(realization_response(real, w) - want), 1e-9 * std::abs(want)) << w;
    }
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1U);  // no temporaries left behind
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
