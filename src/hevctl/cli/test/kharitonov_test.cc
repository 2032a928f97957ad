// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl kharitonov` end to end: the JSON contract, the paper's cases (reference values: the
// numbers printed after eqs 66 and 67, to half a unit in their last printed digit), the robust
// gain, the 16-plant test of eq (56) on eq (61), exit codes and one-line errors.
#include <cstdio>
#include <ostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/golden.h"
#include "hevctl/test_support/test_name.h"

#include "bad_input_table.h"
#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

TEST(KharitonovCli, PaperCase2Json) {
  const CommandResult r = run("kharitonov --case paper:2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  // Eq (66).
  EXPECT_EQ(j.at("polynomials").at("p2"),
            json::parse("[1.0, 764.0, 22000.0, 39000.0, 15600.0, 18900.0]"));
  for (const char* k : {"p1", "p2", "p3", "p4"}) EXPECT_TRUE(j.at("hurwitz").at(k).get<bool>());
  EXPECT_TRUE(j.at("robustly_stable").get<bool>());
  const json& pr = j.at("lambda").at("printed");
  for (const char* k : {"r1", "r2", "r3", "r4", "q1", "q2", "q3", "q4", "lambda1", "lambda2",
                        "lambda3", "margin"}) {
    EXPECT_TRUE(pr.contains(k)) << k;
    EXPECT_TRUE(j.at("lambda").at("corrected").contains(k)) << k;
  }
  // After eq (66): λr1,2 = 138.9, 0.0187; λr3,4 = 58.97, 0.571; λq3,4 = 11879, 21.
  EXPECT_NEAR(pr.at("r1").get<double>(), 138.9, 0.05);
  EXPECT_NEAR(pr.at("r2").get<double>(), 0.0187, 0.00005);
  EXPECT_NEAR(pr.at("r3").get<double>(), 58.97, 0.005);
  EXPECT_NEAR(pr.at("r4").get<double>(), 0.571, 0.0005);
  EXPECT_NEAR(pr.at("q3").get<double>(), 11879.0, 0.5);
  EXPECT_NEAR(pr.at("q4").get<double>(), 21.0, 0.5);
  // Margin 0.139 = 0.71 − 0.571 from the paper's rounded operands (tolerance: their rounding).
  EXPECT_NEAR(pr.at("margin").get<double>(), 0.139, 0.0055);
  // Corrected: λr3 = 58.97 * 655/764 (analytic ratio α4/β4).
  EXPECT_NEAR(j.at("lambda").at("corrected").at("r3").get<double>(), 58.9713 * 655.0 / 764.0, 1e-3);
  EXPECT_EQ(j.at("paper").at("lambda").at("margin").get<double>(), 0.139);
}

TEST(KharitonovCli, PaperCase3Json) {
  const CommandResult r = run("kharitonov --case paper:3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const json& pr = j.at("lambda").at("printed");
  // After eq (67): λr1,2 = 138.9, 0.0128; λr3,4 = 59.152, 0.39; margin 0.32.
  EXPECT_NEAR(pr.at("r2").get<double>(), 0.0128, 0.00005);
  EXPECT_NEAR(pr.at("r3").get<double>(), 59.152, 0.0005);
  EXPECT_NEAR(pr.at("r4").get<double>(), 0.39, 0.005);
  EXPECT_NEAR(pr.at("margin").get<double>(), 0.32, 0.005);
  EXPECT_TRUE(j.at("robustly_stable").get<bool>());
  EXPECT_FALSE(j.contains("max_robust_gain"));
}

TEST(KharitonovCli, PaperCase1IsUnstableExitOneAndNoted) {
  const CommandResult r = run("kharitonov --case paper:1 --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j.at("robustly_stable").get<bool>());
  EXPECT_NE(j.at("note").get<std::string>().find("omits"), std::string::npos);
  EXPECT_TRUE(j.at("lambda").at("printed").at("margin").is_null());  // complex roots
  EXPECT_EQ(r.out.find("NaN"), std::string::npos);
  EXPECT_EQ(r.out.find(": nan"), std::string::npos);
}

TEST(KharitonovCli, MaxGain) {
  const CommandResult r =
      run("kharitonov --plant paper:G_interval --max-gain --json "
          "--controller gain:1e-4");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const double k = j.at("max_robust_gain").get<double>();
  const json& d = j.at("max_robust_gain_detail");
  EXPECT_TRUE(d.at("methods_agree").get<bool>());
  EXPECT_GE(k, d.at("bisection_bracket")[0].get<double>() * (1 - 1e-9));
  EXPECT_LE(k, d.at("bisection_bracket")[1].get<double>() * (1 + 1e-9));
  // Between the paper's gains (1e-4 robust, by eq 66) and its root-locus 0.002.
  EXPECT_GT(k, 1e-4);
  EXPECT_LT(k, 0.002);
  // Certificate through the CLI: just below K* robust (exit 0), just above not (exit 1).
  char below[64];
  char above[64];
  std::snprintf(below, sizeof below, "%.12g", k * (1 - 1e-8));
  std::snprintf(above, sizeof above, "%.12g", k * (1 + 1e-8));
  EXPECT_EQ(
      run(std::string("kharitonov --plant paper:G_interval --controller gain:") + below).status, 0);
  EXPECT_EQ(
      run(std::string("kharitonov --plant paper:G_interval --controller gain:") + above).status, 1);
  // --case uses the eq (61) plant for --max-gain: same K*.
  const CommandResult c = run("kharitonov --case paper:2 --max-gain --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_DOUBLE_EQ(json::parse(c.out).at("max_robust_gain").get<double>(), k);
}

TEST(KharitonovCli, HinfControllerSixteenPlants) {
  const CommandResult r =
      run("kharitonov --plant paper:G_interval --controller paper:C_hinf --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("polynomials").size(), 16u);
  EXPECT_EQ(j.at("segments").size(), 32u);
  EXPECT_TRUE(j.at("vertices_stable").get<bool>());
  EXPECT_TRUE(j.at("segments_stable").get<bool>());
  EXPECT_TRUE(j.at("sweep_agrees").get<bool>());
  EXPECT_TRUE(j.at("robustly_stable").get<bool>());
}

TEST(KharitonovCli, IntervalsAndHumanSummary) {
  const CommandResult r = run("kharitonov --lower 1,2,3,0.5 --upper 1.5,2.5,4,1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Kharitonov polynomials"), std::string::npos);
  EXPECT_NE(r.out.find("robustly stable"), std::string::npos);
}

// The human-readable tables of `hevctl kharitonov` (stdout without --json, and the one stderr
// line of a failed family) against src/hevctl/cli/test/data/kharitonov.golden.txt: every line's
// text exactly and its numbers to 6 significant digits (the tables print 6). The command has no
// default case (it asks for exactly one of --case, --lower/--upper, --plant), so the file holds
// the paper's three cases of Sec. 5.3 (eqs 63, 65, 67: not robust, robust, robust with the
// reduced controller), the interval plant of eq (61) with --max-gain, eq (56) on that plant
// (the 16-plant test) and a plain interval polynomial. No line carries wall time. After a
// deliberate change of the output, regenerate with
//   HEVCTL_UPDATE_GOLDEN=1 build/bin/cli_kharitonov_test --gtest_filter='*Golden*'
// and review the diff.
TEST(KharitonovCli, HumanTablesMatchGolden) {
  std::string text;
  for (const char* args :
       {"kharitonov --case paper:1", "kharitonov --case paper:2", "kharitonov --case paper:3",
        "kharitonov --plant paper:G_interval --max-gain",
        "kharitonov --plant paper:G_interval --controller paper:C_hinf",
        "kharitonov --lower 1,2,3,0.5 --upper 1.5,2.5,4,1"}) {
    text += hevctl::cli::testing::transcript(args, run(args));
  }
  EXPECT_TRUE(hevctl::test_support::matches_golden_text(
      text, "src/hevctl/cli/test/data/kharitonov.golden.txt", {.digits = 6}));
}

INSTANTIATE_TEST_SUITE_P(
    Kharitonov, CommandBadInput,
    ::testing::Values(BadInput{"kharitonov --case paper:4", "paper:4"},
                      BadInput{"kharitonov --lower 1,x --upper 1,2", "'x'"},
                      BadInput{"kharitonov --lower 1,3 --upper 1,2", "3 > upper bound 2"},
                      BadInput{"kharitonov --lower -1,2 --upper 1,2", "[-1, 1]"},
                      BadInput{"kharitonov --lower 1,2 --upper 1", "same degree"},
                      BadInput{"kharitonov --lower 1,2", "--upper"},
                      BadInput{"kharitonov", "exactly one"},
                      BadInput{"kharitonov --case paper:2 --lower 1 --upper 1", "exactly one"},
                      BadInput{"kharitonov --lower 1,2 --upper 1,3 --max-gain", "--max-gain"},
                      BadInput{"kharitonov --plant paper:G_interval --controller paper:C_hinf "
                               "--max-gain",
                               "C_hinf"},
                      BadInput{"kharitonov --plant paper:G_X", "G_X"},
                      BadInput{"kharitonov --controller gain:1", "--plant"},
                      BadInput{"kharitonov --plant paper:G_interval --controller gain:abc",
                               "gain:abc"}),
    hevctl::test_support::ParamName<&BadInput::args>());

}  // namespace
