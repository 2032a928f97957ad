// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl analyze` end to end: the JSON contract of the foundation issue, exit codes, the
// one-line errors and --out. Reference numbers: tools/reference/analyze_reference.json
// (GNU Octave 7.3 + control 3.4); tolerances at the 4 significant digits the issue asks for.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"
#include "hevctl/test_support/test_name.h"

#include "bad_input_table.h"
#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

TEST(AnalyzeCli, PaperLoopJsonShapeAndValues) {
  const CommandResult r = run("analyze --plant paper:G_N --controller gain:1e-4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  // Shape required by the issue.
  ASSERT_TRUE(j.at("plant").at("poles").is_array());
  EXPECT_EQ(j.at("plant").at("poles").size(), 5u);
  EXPECT_EQ(j.at("plant").at("poles")[0].size(), 2u);
  const json& loop = j.at("loop");
  EXPECT_TRUE(loop.at("stable").get<bool>());
  EXPECT_EQ(loop.at("closed_loop_poles").size(), 5u);
  for (const char* k :
       {"gain_margin_db", "phase_crossover_rad_s", "phase_margin_deg", "gain_crossover_rad_s"})
    EXPECT_TRUE(loop.at("margins").contains(k)) << k;
  for (const char* k :
       {"rise_time_s", "settling_time_s", "overshoot_pct", "peak", "peak_time_s", "final_value"})
    EXPECT_TRUE(loop.at("step").contains(k)) << k;
  EXPECT_TRUE(loop.at("hinf_norm").contains("S"));
  EXPECT_TRUE(loop.at("hinf_norm").contains("T"));
  // Octave (analyze_reference.json, loop "G_N*1e-4") and paper Table 7 "P Nominal"
  // (GM 29.9 dB, PM 83.5 deg, RT 19.4 s, ST 35.7 s).
  EXPECT_NEAR(j.at("plant").at("dcgain").get<double>(), 1968503.937007874, 1e-4 * 1968503.9);
  // Every crossover search converged (Boost.Math TOMS 748 in lti/frequency.cc).
  EXPECT_EQ(loop.at("margins").at("status"), "ok");
  EXPECT_EQ(loop.at("margins").at("message"), "");
  EXPECT_NEAR(loop.at("margins").at("gain_margin_db").get<double>(), 29.885145, 1e-4 * 29.885);
  EXPECT_NEAR(loop.at("margins").at("phase_margin_deg").get<double>(), 83.466678, 1e-4 * 83.47);
  EXPECT_NEAR(loop.at("margins").at("phase_crossover_rad_s").get<double>(), 1.6141488,
              1e-4 * 1.614);
  EXPECT_NEAR(loop.at("margins").at("gain_crossover_rad_s").get<double>(), 0.098148943,
              1e-4 * 0.0981);
  EXPECT_NEAR(loop.at("step").at("rise_time_s").get<double>(), 19.426347, 1e-4 * 19.43);
  EXPECT_NEAR(loop.at("step").at("settling_time_s").get<double>(), 35.666573, 1e-4 * 35.67);
  EXPECT_EQ(loop.at("step").at("overshoot_pct").get<double>(), 0.0);
  EXPECT_TRUE(loop.at("step").at("peak_time_s").is_null());  // monotone: supremum at t -> inf
  EXPECT_NEAR(loop.at("step").at("final_value").get<double>(), 0.99494568, 1e-4);
  EXPECT_NEAR(loop.at("hinf_norm").at("S").get<double>(), 1.0967815, 1e-4 * 1.097);
  EXPECT_NEAR(loop.at("hinf_norm").at("T").get<double>(), 0.99494568, 1e-4);
  EXPECT_NEAR(loop.at("max_stable_gain").get<double>(), 0.0031207376, 1e-4 * 0.00312);
}

TEST(AnalyzeCli, HinfControllerLoop) {
  const CommandResult r = run("analyze --plant paper:G_N --controller paper:C_hinf --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json loop = json::parse(r.out).at("loop");
  // Octave loop "G_N*C_hinf"; paper Table 7 "H-inf Nominal" prints GM 24.7, PM 77.5, RT 1.41,
  // ST 2.15, OS 1.62 for the unrounded controller (eq 56 is printed to 2-4 digits).
  EXPECT_NEAR(loop.at("margins").at("gain_margin_db").get<double>(), 24.807676, 1e-4 * 24.81);
  EXPECT_NEAR(loop.at("margins").at("phase_margin_deg").get<double>(), 77.870754, 1e-4 * 77.87);
  EXPECT_NEAR(loop.at("step").at("rise_time_s").get<double>(), 1.3947473, 1e-4 * 1.395);
  EXPECT_NEAR(loop.at("step").at("settling_time_s").get<double>(), 2.1633075, 1e-4 * 2.163);
  EXPECT_NEAR(loop.at("step").at("overshoot_pct").get<double>(), 1.2805545, 1e-4 * 1.281);
  EXPECT_NEAR(loop.at("hinf_norm").at("S").get<double>(), 1.0923300, 1e-4 * 1.092);
}

// Disk margins of the paper's H-inf loop (eqs 28, 56): the skew identities of Seiler, Packard
// & Gahinet (2020), sigma = 1 <-> 1/||S||inf and sigma = -1 <-> 1/||T||inf, against the
// hinf_norm fields of the same document, and the balanced disk's formulas (sigma = 0):
// phase margin 2 atan(alpha/2), gains (2 -+ alpha)/(2 +- alpha).
TEST(AnalyzeCli, DiskMarginOfTheHinfLoop) {
  const std::string base = "analyze --plant paper:G_N --controller paper:C_hinf --json";
  const CommandResult r0 = run(base);
  ASSERT_EQ(r0.status, 0) << r0.err;
  const json loop0 = json::parse(r0.out).at("loop");
  const json& dm = loop0.at("disk_margin");
  for (const char* k :
       {"alpha", "frequency_rad_s", "gain_min", "gain_max", "phase_margin_deg", "skew"})
    EXPECT_TRUE(dm.contains(k)) << k;
  const double a = dm.at("alpha").get<double>();
  EXPECT_EQ(dm.at("skew").get<double>(), 0.0);
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(dm.at("phase_margin_deg").get<double>(),
              2.0 * std::atan(a / 2.0) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(dm.at("gain_min").get<double>(), (2.0 - a) / (2.0 + a), 1e-12);
  EXPECT_NEAR(dm.at("gain_max").get<double>(), (2.0 + a) / (2.0 - a), 1e-9);
  EXPECT_GT(dm.at("frequency_rad_s").get<double>(), 0.0);

  const CommandResult r1 = run(base + " --skew 1");
  ASSERT_EQ(r1.status, 0) << r1.err;
  const json loop1 = json::parse(r1.out).at("loop");
  const double s_peak = loop1.at("hinf_norm").at("S").get<double>();
  EXPECT_NEAR(loop1.at("disk_margin").at("alpha").get<double>(), 1.0 / s_peak, 1e-9 / s_peak);
  EXPECT_EQ(loop1.at("disk_margin").at("skew").get<double>(), 1.0);

  const CommandResult rm1 = run(base + " --skew -1");
  ASSERT_EQ(rm1.status, 0) << rm1.err;
  const json loopm1 = json::parse(rm1.out).at("loop");
  const double t_peak = loopm1.at("hinf_norm").at("T").get<double>();
  EXPECT_NEAR(loopm1.at("disk_margin").at("alpha").get<double>(), 1.0 / t_peak, 1e-9 / t_peak);
  // sigma = -1: the disk {1 + delta}, gains [1 - alpha, 1 + alpha].
  EXPECT_NEAR(loopm1.at("disk_margin").at("gain_max").get<double>(), 1.0 + 1.0 / t_peak, 1e-9);
}

TEST(AnalyzeCli, DiskMarginLineInTheSummary) {
  const CommandResult r = run("analyze --plant paper:G_N --controller paper:C_hinf");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("disk margin       alpha "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(skew 0) at "), std::string::npos) << r.out;
}

TEST(AnalyzeCli, HumanSummaryByDefault) {
  const CommandResult r = run("analyze --plant \"2/(s^2+s+0.01)\" --controller gain:0.1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("gain margin"), std::string::npos);
  EXPECT_NE(r.out.find("phase margin"), std::string::npos);
}

TEST(AnalyzeCli, UnstableLoopExitsOneWithOneLine) {
  // Kharitonov case 1 of the paper: C = 1 on G_N is unstable.
  const CommandResult r = run("analyze --plant paper:G_N --controller gain:1 --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("unstable"), std::string::npos);
  const json j = json::parse(r.out);  // the analysis is still printed, NaN-free
  EXPECT_FALSE(j.at("loop").at("stable").get<bool>());
  EXPECT_TRUE(j.at("loop").at("step").at("rise_time_s").is_null());
  EXPECT_EQ(r.out.find("NaN"), std::string::npos);
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  // No disk margin for an unstable loop: alpha 0, the gain interval {1}, frequency null.
  const json& dm = j.at("loop").at("disk_margin");
  EXPECT_EQ(dm.at("alpha").get<double>(), 0.0);
  EXPECT_EQ(dm.at("gain_min").get<double>(), 1.0);
  EXPECT_EQ(dm.at("gain_max").get<double>(), 1.0);
  EXPECT_EQ(dm.at("phase_margin_deg").get<double>(), 0.0);
  EXPECT_TRUE(dm.at("frequency_rad_s").is_null());
}

INSTANTIATE_TEST_SUITE_P(
    Analyze, CommandBadInput,
    ::testing::Values(BadInput{"analyze --plant \"2/(s^2+s\"", "column 9"},
                      BadInput{"analyze --plant \"2/(s^2+s+0.01\" --controller gain:1",
                               "expected ')'"},
                      BadInput{"analyze --plant paper:G_X", "G_X"},
                      BadInput{"analyze --plant paper:G_N --controller gain:abc", "gain:abc"},
                      BadInput{"analyze --plant paper:G_N --controller gain:", "gain:"},
                      BadInput{"analyze --plant paper:G_N --controller gain:inf", "gain:inf"},
                      BadInput{"analyze --plant paper:G_N --controller \"s^2\"", "improper"},
                      BadInput{"analyze --plant \"1/(s-s)\"", "1/(s-s)"},
                      BadInput{"analyze --plant \"3x\"", "x"}, BadInput{"analyze", "--plant"},
                      BadInput{"frobnicate", "frobnicate"},
                      BadInput{"analyze --plant paper:G_N --bogus", "--bogus"},
                      BadInput{"analyze --plant paper:G_N --skew nan", "--skew 'nan'"},
                      BadInput{"analyze --plant paper:G_N --skew 1x", "'1x'"},
                      BadInput{"analyze --plant paper:G_N --out /proc/hevctl-cannot-write",
                               "/proc/hevctl-cannot-write"}),
    hevctl::test_support::ParamName<&BadInput::args>());

TEST(AnalyzeCli, OutWritesCsvFiles) {
  const fs::path dir = hevctl::test_support::fresh_path("analyze_out");
  const CommandResult r =
      run("analyze --plant paper:G_N --controller gain:1e-4 --no-figures --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "step.csv"));
  ASSERT_TRUE(fs::exists(dir / "bode.csv"));
  std::ifstream step(dir / "step.csv");
  std::string header;
  std::getline(step, header);
  EXPECT_EQ(header, "t_s,y");
  int rows = 0;
  for (std::string line; std::getline(step, line);) ++rows;
  EXPECT_GE(rows, 1000);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

}  // namespace

// --config FILE (issue 29: --config on every command that takes a design): plant, controller
// and skew from a TOML file (study::loop_query_fields) give what the flags give; a flag beside
// it wins; a skew that is not finite is refused as on the command line.
namespace {

TEST(AnalyzeCli, ConfigFileGivesWhatTheFlagsGive) {
  const fs::path config =
      fs::temp_directory_path() / ("hevctl_analyze_config_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(config) << "plant = \"paper:G_N\"\ncontroller = \"paper:C_hinf\"\nskew = 1\n";
  const CommandResult from_file = run("analyze --json --config " + config.string());
  const CommandResult from_flags =
      run("analyze --json --plant paper:G_N --controller paper:C_hinf --skew 1");
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_EQ(from_file.out, from_flags.out);
  const CommandResult flag_wins =
      run("analyze --json --config " + config.string() + " --controller gain:1e-4");
  ASSERT_EQ(flag_wins.status, 0) << flag_wins.err;
  EXPECT_EQ(flag_wins.out,
            run("analyze --json --plant paper:G_N --controller gain:1e-4 --skew 1").out);
  std::ofstream(config) << "plant = \"paper:G_N\"\nskew = nan\n";
  const CommandResult nan = run("analyze --config " + config.string());
  EXPECT_EQ(nan.status, 2);
  EXPECT_EQ(lines(nan.err), 1) << nan.err;
  EXPECT_NE(nan.err.find("--skew 'nan'"), std::string::npos) << nan.err;
  std::ofstream(config) << "controller = \"gain:2\"\n";
  const CommandResult no_plant = run("analyze --config " + config.string());
  EXPECT_EQ(no_plant.status, 2);
  EXPECT_NE(no_plant.err.find("--plant is required"), std::string::npos) << no_plant.err;
  fs::remove(config);
}

}  // namespace
