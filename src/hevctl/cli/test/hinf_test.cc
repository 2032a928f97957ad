// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl hinf`: the paper's synthesis (Section 5.1, "iteration 7 out of 9 ... vartheta =
// 0.76563", data/paper.toml [hinf]) end to end, the certificate of the controller it prints,
// the gamma bisection against Octave's mixsyn (tools/reference/hinf_reference.json), the
// assumption failure of W1 = 1/s (exit 1), bad input (exit 2, one line) and --out.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"
#include "hevctl/test_support/golden.h"
#include "hevctl/test_support/json_systems.h"
#include "hevctl/test_support/source_tree.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;
using hevctl::test_support::polynomial_response;
using hevctl::test_support::realization_response;

const json& octave_reference() {
  return hevctl::test_support::reference_json("tools/reference/hinf_reference.json");
}

TEST(HinfCli, DefaultRunReproducesThePapersTrace) {
  const CommandResult r = run("hinf --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("method"), "hinfopt");
  EXPECT_EQ(j.at("status"), "ok");
  // Section 5.1: 9 iterations, the best at 7, vartheta = 0.76563 (printed to 5 decimals; the
  // bisection from 1 on [0, 1] lands on 49/64 = 0.765625 exactly).
  const json& its = j.at("iterations");
  ASSERT_EQ(its.size(), 9U);
  const double expected[] = {1.0,     0.5,      0.75,      0.875,     0.8125,
                             0.78125, 0.765625, 0.7734375, 0.76953125};
  const bool feasible[] = {false, true, true, false, false, false, true, false, false};
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(its[i].at("vartheta").get<double>(), expected[i]) << i;
    EXPECT_EQ(its[i].at("feasible").get<bool>(), feasible[i]) << i;
    EXPECT_FALSE(its[i].at("verdict").get<std::string>().empty());
  }
  EXPECT_EQ(j.at("best_iteration"), 7);
  EXPECT_DOUBLE_EQ(j.at("scaling").get<double>(), 0.765625);
  EXPECT_NEAR(j.at("scaling").get<double>(), 0.76563, 0.000005 + 1e-12);
  EXPECT_DOUBLE_EQ(j.at("gamma").get<double>(), 1.0 / 0.765625);
  // The certificate (closed-loop poles and AB13DD, independent of SB10FD): ||M||inf <= 1/vartheta.
  EXPECT_TRUE(j.at("stable").get<bool>());
  EXPECT_LT(j.at("spectral_abscissa").get<double>(), 0.0);
  const double norm = j.at("closed_loop_norm").get<double>();
  EXPECT_LE(norm, (1.0 / 0.765625) * (1.0 + 1e-6));
  EXPECT_TRUE(j.at("bound_holds").get<bool>());
  for (const char* channel : {"W1S", "W2KS", "W3T"})
    EXPECT_LE(j.at("channel_norms").at(channel).get<double>(), norm * (1.0 + 1e-9)) << channel;
  // The controller has the augmented plant's order, 8 (5 + 2 + 0 + 1; the paper prints 7).
  const json& k = j.at("controller");
  EXPECT_EQ(k.at("order"), 8);
  EXPECT_EQ(k.at("den").size(), 9U);
  EXPECT_EQ(k.at("num").size(), 8U);
  EXPECT_GE(j.at("elapsed_s").get<double>(), 0.0);
  EXPECT_GE(j.at("certify_elapsed_s").get<double>(), 0.0);
  // The paper block: data/paper.toml [hinf], and eq (56) certified in the same loop: 1.48985
  // (Octave, tools/reference/hinf_reference.json), above the 1/0.76563 = 1.306 it claims.
  const json& paper = j.at("paper");
  EXPECT_DOUBLE_EQ(paper.at("vartheta").get<double>(), 0.76563);
  EXPECT_EQ(paper.at("iteration"), 7);
  EXPECT_EQ(paper.at("iterations"), 9);
  const json& ref = octave_reference();
  EXPECT_NEAR(paper.at("eq56_closed_loop_norm").get<double>(),
              ref.at("eq56_closed_loop_norm").get<double>(), 1e-4);
  EXPECT_GT(paper.at("eq56_closed_loop_norm").get<double>(), 1.0 / 0.76563);
}

TEST(HinfCli, HumanReadableSummary) {
  const CommandResult r = run("hinf");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("iteration 7 of 9"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vartheta = 0.765625"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<- best"), std::string::npos);
  EXPECT_NE(r.out.find("certificate closed loop stable"), std::string::npos);
  EXPECT_NE(r.out.find("controller  K(s) = "), std::string::npos);
  EXPECT_NE(r.out.find("(order 8)"), std::string::npos);
}

// The human-readable tables of `hevctl hinf` (stdout without --json) for the paper's problem,
// as hinfopt (the default) and as gamma bisection, against src/hevctl/cli/test/data/
// hinf.golden.txt: every line's text exactly and its numbers to 6 significant digits (the
// table prints 6 to 8; the 6th may move by one between compilers). The `timing` line carries
// wall time, which differs from run to run: it is masked ("timing <masked>") before the
// comparison and in the file. After a deliberate change of the output, regenerate with
//   HEVCTL_UPDATE_GOLDEN=1 build/bin/cli_hinf_test --gtest_filter='*Golden*'
// and review the diff.
TEST(HinfCli, HumanTablesMatchGolden) {
  std::string text;
  for (const char* args : {"hinf", "hinf --method bisection"}) {
    const CommandResult r = run(args);
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    text += hevctl::cli::testing::transcript(args, r);
  }
  // Numbers to 6 digits, except two that the synthesis determines to fewer (issue 28 item 10;
  // the reference BLAS/LAPACK, Debian 3.11.0, against OpenBLAS 0.3.21):
  //  - the spectral abscissa, to 4: it is the closed loop's pole near -5.0e-4, G_N's slow pole
  //    (s + 25.4/50800) nearly cancelled by a controller zero, and where a pole and a zero nearly
  //    cancel the pole moves with the last digits of both: -0.000500308 against -0.000500299
  //    (hinfopt), -0.000500416 against -0.00050043 (bisection), 1.8e-5 and 2.8e-5 apart;
  //  - the numerator's constant term (the number before ")/("), to 2: it places that zero, which
  //    the H-inf norm hardly sees, and the Riccati equations near the optimal gamma are
  //    ill-conditioned: 148309 against 148320 (7.4e-5 apart), 1.57728e+06 against 1.5813e+06
  //    with bisection's gamma closer to the optimum (2.5e-3 apart: 2.6 digits agree).
  // Every gamma, norm and other coefficient agrees to the 6 digits printed under both.
  const hevctl::test_support::GoldenOptions options{
      .digits = 6,
      .fewer_digits = {{.after = "spectral abscissa ", .digits = 4},
                       {.after = "s + ", .digits = 2, .before = ")/("}}};
  EXPECT_TRUE(hevctl::test_support::matches_golden_text(
      hevctl::test_support::mask_lines(text, "timing"), "src/hevctl/cli/test/data/hinf.golden.txt",
      options));
}

TEST(HinfCli, BisectionAgainstOctave) {
  // Octave's mixsyn stops at a suboptimal gamma (tools/reference/hinf_reference.m): ours with
  // tol 1e-3 must not be above it and must agree to 0.5 %.
  const CommandResult r = run("hinf --method bisection --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const double gamma = j.at("gamma").get<double>();
  const double octave = octave_reference().at("mixsyn_gamma").get<double>();
  EXPECT_LE(gamma, octave);
  EXPECT_NEAR(gamma, octave, 0.005 * octave);
  EXPECT_DOUBLE_EQ(j.at("scaling").get<double>(), 1.0 / gamma);
  EXPECT_TRUE(j.at("stable").get<bool>());
  EXPECT_LE(j.at("closed_loop_norm").get<double>(), gamma * (1.0 + 1e-6));
  for (const json& it : j.at("iterations")) {
    EXPECT_TRUE(it.contains("gamma"));
    if (it.at("feasible").get<bool>()) {
      EXPECT_GE(it.at("gamma").get<double>(), gamma);
    }
  }
}

TEST(HinfCli, DroppedChannels) {
  // W3 = none: two weighted outputs, controller order 5 + 2 + 0 = 7. At vartheta = 1 the
  // problem is already feasible (||M||inf ~ 0.52), so hinfopt stops at its first iterate, as
  // the legacy hinfopt does with its default range vartheta <= 1.
  const CommandResult r = run("hinf --w3 none --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j.at("channel_norms").contains("W3T"));
  EXPECT_TRUE(j.at("channel_norms").contains("W1S"));
  EXPECT_TRUE(j.at("channel_norms").contains("W2KS"));
  EXPECT_EQ(j.at("controller").at("order"), 7);
  EXPECT_EQ(j.at("iterations").size(), 1U);
  EXPECT_LE(j.at("closed_loop_norm").get<double>(), 1.0);
  // W2 = none: with G strictly proper, W3 G has no feedthrough, so D12 = 0 (assumption A2).
  const CommandResult d12 = run("hinf --w2 none");
  EXPECT_EQ(d12.status, 1);
  EXPECT_NE(d12.err.find("D12"), std::string::npos) << d12.err;
}

TEST(HinfCli, IntegratorWeightNamesTheAssumptionAndTheRemedy) {
  const CommandResult r = run("hinf --w1 \"1/s\"");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("epsilon"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("assumption"), std::string::npos) << r.err;
  const CommandResult j = run("hinf --w1 \"1/s\" --method bisection --json");
  EXPECT_EQ(j.status, 1);
  EXPECT_EQ(json::parse(j.out).at("status"), "assumption_failed");
}

TEST(HinfCli, BadInputIsOneLineAndExitTwo) {
  for (const char* args :
       {"hinf --w1 \"2/(s^2+\"", "hinf --tol 0", "hinf --tol -1", "hinf --tol abc",
        "hinf --method newton", "hinf --gamma-min 2 --gamma-max 1",
        "hinf --method bisection --gamma-min 1 --gamma-max 1", "hinf --gamma-min -1",
        "hinf --w1 none --w2 none --w3 none", "hinf --plant paper:nope"}) {
    const CommandResult r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  EXPECT_NE(run("hinf --tol -1").err.find("-1"), std::string::npos);
  EXPECT_NE(run("hinf --method newton").err.find("newton"), std::string::npos);
}

TEST(HinfCli, OutWritesControllerAndIterations) {
  const std::filesystem::path dir = hevctl::test_support::fresh_path("hinf_out");
  const CommandResult r = run("hinf --json --no-figures --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const json file = json::parse(read_file(dir / "controller.json"));
  const json printed = json::parse(r.out);
  EXPECT_EQ(file.at("controller"), printed.at("controller"));
  EXPECT_EQ(file.at("iterations"), printed.at("iterations"));
  // Wall times on stdout only (DESIGN.md: the same command gives the same bytes in every file).
  EXPECT_TRUE(printed.contains("elapsed_s"));
  EXPECT_FALSE(file.contains("elapsed_s"));
  EXPECT_FALSE(file.contains("certify_elapsed_s"));
  // The synthesized controller's own state space, whose transfer function is the printed one.
  const json& real = file.at("realization");
  EXPECT_EQ(real.at("form").get<std::string>(), "as-synthesized");
  EXPECT_EQ(real.at("order").get<int>(), printed.at("controller").at("order").get<int>());
  EXPECT_EQ(real.at("a").size(), real.at("order").get<std::size_t>());
  // The printed num/den are lti::tf of this state space (from eigenvalues), accurate at and
  // above crossover. Below it they are not: the printed dcgain is 4e-4 relative from the
  // realization's D - C A^-1 B, and at 1e-3 rad/s they differ by ~20 % (the coefficient
  // sensitivity docs/discretize.md describes). The realization is the synthesized controller
  // (the certificate uses it), so the check is where the polynomial form is sound.
  for (double w : {1.0, 3.0, 30.0, 1e3}) {
    const std::complex<double> want = polynomial_response(printed.at("controller").at("num"),
                                                          printed.at("controller").at("den"), w);
    EXPECT_LT(std::abs(realization_response(real, w) - want), 1e-6 * std::abs(want)) << w;
  }
  const std::string csv = read_file(dir / "iterations.csv");
  EXPECT_EQ(csv.rfind("iteration,vartheta,gamma,feasible,verdict\n", 0), 0U) << csv;
  EXPECT_EQ(lines(csv), 10);  // header + 9 iterations
  EXPECT_NE(csv.find("\n7,0.765625,"), std::string::npos) << csv;
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 3U);  // controller.json, iterations.csv, timings.json; no temporaries
  // The wall times are in timings.json only (checked above for controller.json).
  const json timings = json::parse(read_file(dir / "timings.json"));
  ASSERT_EQ(timings.at("stages").size(), 2U);
  EXPECT_EQ(timings.at("stages")[0].at("stage"), "synthesis");
  EXPECT_GT(timings.at("stages")[0].at("elapsed_s").get<double>(), 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace

// --config FILE (issue 29: --config on every command that takes a design): the keys of the
// hinf field table (study::hinf_query_fields) give the same document as the flags; a flag
// beside the file wins; an unknown key, a wrong type or a key in two spellings is bad input.
namespace {

std::string write_config(const std::string& name, const std::string& text) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

json without_wall_times(json j) {
  j.erase("elapsed_s");
  j.erase("certify_elapsed_s");
  return j;
}

TEST(HinfCli, ConfigFileGivesWhatTheFlagsGive) {
  const std::string config =
      write_config("hevctl_hinf_config", "method = \"bisection\"\ntol = 1e-4\nw3 = \"none\"\n");
  const CommandResult from_file = run("hinf --json --config " + config);
  const CommandResult from_flags = run("hinf --json --method bisection --tol 1e-4 --w3 none");
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  ASSERT_EQ(from_flags.status, 0) << from_flags.err;
  EXPECT_EQ(without_wall_times(json::parse(from_file.out)),
            without_wall_times(json::parse(from_flags.out)));
  // The command line wins over the file.
  const CommandResult flag_wins = run("hinf --config " + config + " --method hinfopt");
  ASSERT_EQ(flag_wins.status, 0) << flag_wins.err;
  EXPECT_NE(flag_wins.out.find("method      hinfopt"), std::string::npos) << flag_wins.out;
  EXPECT_NE(flag_wins.out.find("tol 0.0001"), std::string::npos) << flag_wins.out;
  std::filesystem::remove(config);
  struct Case {
    const char* text;
    const char* needle;
  };
  for (const Case& c :
       {Case{"methd = \"bisection\"\n", "unknown key 'methd'"},
        Case{"tol = \"small\"\n", "'tol' must be a number"},
        Case{"gamma_min = 1\ngamma-min = 2\n", "the same key"},
        Case{"method = \"lmi\"\n", "--method 'lmi'"}, Case{"tol = -1.0\n", "--tol -1"}}) {
    const std::string bad = write_config("hevctl_hinf_bad_config", c.text);
    const CommandResult r = run("hinf --config " + bad);
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    std::filesystem::remove(bad);
  }
}

}  // namespace
