// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl discretize` end to end: the JSON for paper:C_hinf (eq 56) at T = 1 ms, Tustin,
// against the library it prints (lti::c2d of lti::balanced_realization, the same build), the
// prewarp key, the human summary and one-line bad input (exit 2). The library's numbers are
// checked against GNU Octave in src/hevctl/lti/test/discretize_test.cc.
#include "hevctl/lti/discretize.h"

#include <cmath>
#include <complex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/plant/paper_models.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;
namespace lti = hevctl::lti;

Eigen::MatrixXd matrix(const json& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      m(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].get<double>();
    }
  }
  return m;
}

TEST(DiscretizeCli, PaperControllerTustinAtOneMillisecondMatchesTheLibrary) {
  const CommandResult r = run(
      "discretize --controller paper:C_hinf --sample-period 1e-3 --discretization tustin --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const lti::DiscreteStateSpace want =
      lti::c2d(lti::balanced_realization(hevctl::plant::paper_transfer_function("C_hinf")), 1e-3,
               {lti::C2dMethod::kTustin});
  const json& ss = j.at("ss");
  const Eigen::MatrixXd a = matrix(ss.at("a"));
  ASSERT_EQ(a.rows(), 7);
  ASSERT_EQ(a.cols(), 7);
  // The same computation in the same build: equal to the digits JSON carries (17).
  EXPECT_LE((a - want.a()).cwiseAbs().maxCoeff(), 1e-15 * want.a().cwiseAbs().maxCoeff());
  EXPECT_LE((matrix(ss.at("b")) - want.b()).cwiseAbs().maxCoeff(),
            1e-15 * want.b().cwiseAbs().maxCoeff());
  EXPECT_LE((matrix(ss.at("c")) - want.c()).cwiseAbs().maxCoeff(),
            1e-15 * want.c().cwiseAbs().maxCoeff());
  EXPECT_NEAR(matrix(ss.at("d"))(0, 0), want.d()(0, 0), 1e-15);
  EXPECT_EQ(j.at("sample_period").get<double>(), 1e-3);
  EXPECT_EQ(j.at("method").get<std::string>(), "tustin");
  EXPECT_TRUE(j.at("prewarp_rad_s").is_null());
  EXPECT_TRUE(j.at("stable").get<bool>());
  // DC gain: eq (56)'s 770.2/1.13e7 (Tustin maps s = 0 to z = 1 exactly). In state space it
  // is D - C A^-1 B = 0.23 - 0.22993..., a cancellation of 3.4e3: 1e-7 relative.
  const double dc = 770.2 / 1.13e7;
  EXPECT_NEAR(j.at("dcgain").get<double>(), dc, 1e-7 * dc);
  EXPECT_NEAR(j.at("continuous_dcgain").get<double>(), dc, 1e-7 * dc);
  EXPECT_NEAR(j.at("dcgain").get<double>(), want.dcgain()(0, 0), 1e-15 * dc);
  // Poles: 7 [re, im] pairs, inside the unit circle, those of the library.
  ASSERT_EQ(j.at("poles").size(), 7u);
  const auto lib = want.poles();
  for (std::size_t i = 0; i < 7; ++i) {
    const std::complex<double> z(j.at("poles")[i][0].get<double>(),
                                 j.at("poles")[i][1].get<double>());
    EXPECT_LT(std::abs(z), 1.0);
    EXPECT_LT(std::abs(z - lib[i]), 1e-15);
  }
}

TEST(DiscretizeCli, PrewarpIsReported) {
  const CommandResult r =
      run("discretize --controller paper:C_hinf --sample-period 0.01 --discretization tustin "
          "--prewarp 50 "
          "--json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("prewarp_rad_s").get<double>(), 50.0);
  // The prewarp identity H(e^{j 50 T}) = C(j 50), from the printed matrices.
  const lti::DiscreteStateSpace d(matrix(j.at("ss").at("a")), matrix(j.at("ss").at("b")),
                                  matrix(j.at("ss").at("c")), matrix(j.at("ss").at("d")), 0.01);
  const auto c = hevctl::plant::paper_transfer_function("C_hinf");
  const std::complex<double> h = d(std::polar(1.0, 50.0 * 0.01))(0, 0);
  EXPECT_LT(std::abs(h - c.freqresp(50.0)) / std::abs(c.freqresp(50.0)), 1e-9);
}

TEST(DiscretizeCli, EveryMethodRunsOnTheControllerGrammar) {
  for (const char* m : {"zoh", "foh", "tustin", "matched", "backward-euler"}) {
    const CommandResult r = run(std::string("discretize --controller '(s+2)/(s+10)' ") +
                                "--sample-period 0.1 --json --discretization " + m);
    ASSERT_EQ(r.status, 0) << m << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("method").get<std::string>(), m);
    EXPECT_NEAR(j.at("dcgain").get<double>(), 0.2, 1e-12) << m;
  }
  const CommandResult g = run("discretize --controller gain:3 --sample-period 0.1 --json");
  ASSERT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(json::parse(g.out).at("ss").at("a").size(), 0u);
  EXPECT_EQ(json::parse(g.out).at("dcgain").get<double>(), 3.0);
}

TEST(DiscretizeCli, HumanSummary) {
  const CommandResult r =
      run("discretize --controller paper:C_hinf --sample-period 0.01 --discretization zoh");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("method      zoh, T = 0.01 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("7 states, stable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dcgain      6.81593e-05 (continuous 6.81593e-05)"), std::string::npos)
      << r.out;
}

TEST(DiscretizeCli, BadInputIsOneLineExitTwo) {
  struct Case {
    const char* args;
    const char* quoted;
  };
  for (const Case& c :
       {Case{"--discretization bilinear", "bilinear"},
        Case{"--sample-period 0", "--sample-period '0'"}, Case{"--sample-period -1e-3", "'-1e-3'"},
        Case{"--sample-period inf", "'inf'"},
        Case{"--discretization zoh --prewarp 10", "--prewarp 10"}, Case{"--prewarp 3142", "'3142'"},
        Case{"--prewarp 0", "'0'"}}) {
    const std::string args =
        std::string("discretize --controller paper:C_hinf ") +
        (std::string(c.args).find("--sample-period") == std::string::npos ? "--sample-period 1e-3 "
                                                                          : "") +
        c.args;
    const CommandResult r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(c.quoted), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
}

// Issue 28: high orders and tiny periods gave wrong results with exit 0 (1/(s+1)^150: "NOT
// stable", DC gain -9163; T = 1e-300: 660x off; 1e-12: 4 % off); 1/(s+1)^200 was refused as
// "102 states", the size of its realization. Each is now refused (exit 2, one line) with the
// real order or the limit named, or computed and verified (every method keeps the DC gain and,
// for a stable controller, stability).
TEST(DiscretizeCli, HighOrderAndTinyPeriodAreRefusedOrRight) {
  for (const int order : {60, 150, 200, 300}) {
    const std::string spec = "1/(s+1)^" + std::to_string(order);
    const CommandResult r = run("discretize --controller '" + spec + "' --sample-period 0.1");
    EXPECT_EQ(r.status, 2) << spec << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("order " + std::to_string(order) + ","), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("limit 1e+08"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
  // simulate names the order too (it said "the law has 102 states").
  const CommandResult sim = run("simulate --controller '1/(s+1)^200'");
  EXPECT_EQ(sim.status, 2) << sim.err;
  EXPECT_NE(sim.err.find("order 200,"), std::string::npos) << sim.err;
  for (const char* t : {"1e-300", "1e-12"}) {
    const CommandResult r =
        run(std::string("discretize --controller '1/(s+1)' --sample-period ") + t);
    EXPECT_EQ(r.status, 2) << t << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("use T >= 2.22e-10 s"), std::string::npos) << r.err;
  }
  // Within the limits the result is right: 1/(s+1)^40 (condition 2^20 = 1e6 at 1 rad/s) keeps
  // its DC gain 1 and stays stable; 1/(s+1) at T = 1e-9 keeps its DC gain to 1e-6.
  for (const char* args : {"--controller '1/(s+1)^40' --sample-period 0.1",
                           "--controller '1/(s+1)' --sample-period 1e-9 --discretization zoh"}) {
    const CommandResult r = run(std::string("discretize ") + args + " --json");
    ASSERT_EQ(r.status, 0) << args << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_TRUE(j["stable"].get<bool>()) << args;
    EXPECT_NEAR(j["dcgain"].get<double>(), 1.0, 1e-6) << args;
  }
}

}  // namespace
