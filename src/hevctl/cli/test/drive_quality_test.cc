// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl drive-quality` end to end: issue 17's "Done when" checks through the CLI (a trace
// equal to its target gives all ratings 0 and no violation; a trace 2 % faster everywhere gives
// DR = 2 %, ASCR = 2 % and RMSSE = 0.02 × the target's RMS speed), on the built-in WLTC class 3b
// and on a cycle file, the 3 s excursion, the human summary and one-line bad input (exit 2).
// The figures themselves are derived in src/hevctl/sim/test/drive_quality_test.cc.
#include "hevctl/sim/drive_quality.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/core/format.h"
#include "hevctl/sim/cycles.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;
namespace sim = hevctl::sim;

class DriveQualityCli : public ::testing::Test {
 protected:
  // Writes `trace` as CSV with `header`, speeds scaled by `factor`; returns the path.
  std::string write(const std::string& name, const std::string& header,
                    const sim::SpeedTrace& trace, double factor = 1.0) const {
    const fs::path path = dir_ / name;
    std::ofstream out(path);
    out << header << "\n";
    for (std::size_t i = 0; i < trace.t.size(); ++i) {
      out << hevctl::core::format_value(trace.t[i]) << ","
          << hevctl::core::format_value(factor * trace.v[i]) << "\n";
    }
    return path.string();
  }

  hevctl::test_support::ScratchDir scratch_{"cli_dq"};
  const fs::path dir_ = scratch_.path();
};

sim::SpeedTrace wltc3b() {
  const sim::ReferenceProfile p = sim::drive_cycle(sim::DriveCycle::kWltc3b);
  const auto& shape = std::get<sim::PiecewiseLinear>(p.shape());
  return {shape.x(), shape.y()};
}

TEST_F(DriveQualityCli, TraceEqualToWltcGivesZeroRatingsAndNoViolation) {
  const std::string trace = write("same.csv", "t,v", wltc3b());
  const CommandResult r = run("drive-quality --cycle wltc3b --trace " + trace + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"er_pct", "dr_pct", "eer_pct", "ascr_pct", "iwr_pct", "rmsse_mps"}) {
    EXPECT_EQ(j.at("drive_quality").at(key).get<double>(), 0.0) << key;
  }
  EXPECT_EQ(j.at("trace_tolerance").at("violations").get<int>(), 0);
  EXPECT_EQ(j.at("trace_tolerance").at("violation_time_s").get<double>(), 0.0);
  EXPECT_EQ(j.at("trace_tolerance").at("short_excursions").get<int>(), 0);
  EXPECT_GT(j.at("energy").at("tractive_j_per_km").get<double>(), 0.0);
  EXPECT_GT(j.at("energy").at("closed_throttle_j_per_km").get<double>(), 0.0);
  // The road load of the vehicle model at Table 1 nominal (sim::road_load_from_parameters).
  EXPECT_NEAR(j.at("road_load").at("f0_n").get<double>(), 107.8, 1e-12);
  EXPECT_EQ(j.at("road_load").at("test_mass_kg").get<double>(), 1000.0);
}

TEST_F(DriveQualityCli, TraceTwoPercentFasterOnWltc) {
  const sim::SpeedTrace target = wltc3b();
  const std::string trace = write("fast.csv", "t,v", target, 1.02);
  const CommandResult r = run("drive-quality --cycle wltc3b --trace " + trace + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const json& q = j.at("drive_quality");
  // Exact up to rounding but for the standstill cut-off (0.03 m/s after smoothing): at a
  // smoothed target sample in [0.03/1.02, 0.03) m/s the target is cut and the driven trace is
  // not, which adds at most 0.03 m/s × 0.1 s = 3 mm to D_D (WLTC has one such sample: DR =
  // 2.0000132 %, D_T = 23.27 km). 1e-4 % of D_T allows 7 of them; ASC and IW gain at most
  // 0.03 m/s and m·0.3 m/s²·0.03 m/s·0.1 s per sample, far below 1e-6 %.
  EXPECT_NEAR(q.at("dr_pct").get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(q.at("ascr_pct").get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(q.at("iwr_pct").get<double>(), 4.04, 1e-4);
  // RMSSE = 0.02 × RMS of the pre-processed 10 Hz target, and of the raw table to 0.1 %.
  const std::vector<double> vt = sim::j2951_preprocess(target, 0.0, 18001);
  double sq = 0.0;
  for (double v : vt) sq += v * v;
  const double target_rms = std::sqrt(sq / static_cast<double>(vt.size()));
  // The same cut-off sample adds 0.03² / 18001 to the mean square: 1e-6 m/s is ample.
  EXPECT_NEAR(q.at("rmsse_mps").get<double>(), 0.02 * target_rms, 1e-6);
  double raw_sq = 0.0;
  const sim::PiecewiseLinear f(target.t, target.v);
  for (int k = 0; k <= 18000; ++k) raw_sq += f(0.1 * k) * f(0.1 * k);
  EXPECT_NEAR(q.at("rmsse_mps").get<double>() / (0.02 * std::sqrt(raw_sq / 18001.0)), 1.0, 1e-3);
  // 2 % of WLTC's 131.3 km/h (36.5 m/s) is 0.73 m/s, inside the 2 mph band.
  EXPECT_EQ(j.at("trace_tolerance").at("violations").get<int>(), 0);
}

TEST_F(DriveQualityCli, CycleFileAndAThreeSecondExcursion) {
  const std::string cycle = write("cycle.csv", "t,v_ref", {{0.0, 30.0}, {20.0, 20.0}});
  const std::string trace = write("trace.csv", "t,v",
                                  {{0.0, 9.99, 10.0, 12.99, 13.0, 20.0, 20.01, 21.0, 21.01, 30.0},
                                   {20.0, 20.0, 21.5, 21.5, 20.0, 20.0, 18.5, 18.5, 20.0, 20.0}});
  const CommandResult r = run("drive-quality --cycle " + cycle + " --trace " + trace + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json t = json::parse(r.out).at("trace_tolerance");
  EXPECT_EQ(t.at("violations").get<int>(), 1);
  EXPECT_NEAR(t.at("violation_time_s").get<double>(), 3.0, 1e-9);
  EXPECT_EQ(t.at("short_excursions").get<int>(), 1);  // the 1 s dip at 20.01-21.00 s

  const CommandResult human = run("drive-quality --cycle " + cycle + " --trace " + trace +
                                  " --f0 100 --f1 0 --f2 0.5 --test-mass 1200");
  ASSERT_EQ(human.status, 0) << human.err;
  EXPECT_NE(human.out.find("ER "), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("RMSSE"), std::string::npos);
  EXPECT_NE(human.out.find("1 violation(s) of >= 2 s, 3 s in all; 1 short excursion(s)"),
            std::string::npos)
      << human.out;
  EXPECT_NE(human.out.find("F0 = 100 N"), std::string::npos);
  EXPECT_NE(human.out.find("test mass 1200 kg"), std::string::npos);
}

// --out DIR/drive-quality.json is the --json document (issue 29: --out on every command that
// makes data).
TEST_F(DriveQualityCli, OutWritesTheJsonDocument) {
  const std::string trace = write("same.csv", "t,v", wltc3b());
  const fs::path out = dir_ / "out";
  const CommandResult r =
      run("drive-quality --cycle wltc3b --trace " + trace + " --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "drive-quality.json");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(file.str(), r.out);
}

TEST_F(DriveQualityCli, HugeSpansAndHugeLinesAreRefusedCheaply) {
  // Issue 28: two rows 0 and 1e9 s apart were exit 3 (out of memory; 1e7 s needed ~24 GB); a
  // 100 MB header line printed 100 MB to stderr. Here: exit 2 naming the limit
  // (core::kMaxDriveQualitySamples = 1e7 points at 0.01 s), and one short line for a 1 MB
  // header (the line limit is 1024 bytes, and an error quotes at most 100 characters).
  for (const double end : {1e7, 1e9}) {
    const std::string cycle = write("far_cycle.csv", "t,v_ref", {{0.0, end}, {0.0, 0.0}});
    const std::string trace = write("far.csv", "t,v", {{0.0, end}, {0.0, 0.0}});
    const CommandResult r = run("drive-quality --cycle " + cycle + " --trace " + trace);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("beyond the limit of 1e+07 (core::kMaxDriveQualitySamples"),
              std::string::npos)
        << r.err;
  }
  const fs::path header = dir_ / "header.csv";
  std::ofstream(header) << "t," << std::string(1 << 20, 'x') << "\n0,1\n";
  const CommandResult r = run("drive-quality --cycle wltc3b --trace " + header.string());
  EXPECT_EQ(r.status, 2) << r.err.substr(0, 300);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_LT(r.err.size(), 300u) << r.err.substr(0, 300);
}

TEST_F(DriveQualityCli, BadInputIsOneLineAndExitTwo) {
  const std::string cycle = write("cycle.csv", "t,v_ref", {{0.0, 30.0}, {20.0, 20.0}});
  const std::string good = write("good.csv", "t,v", {{0.0, 30.0}, {20.0, 20.0}});
  const std::string wrong_header = write("header.csv", "t,v_ref", {{0.0, 30.0}, {20.0, 20.0}});
  const std::string short_span = write("short.csv", "t,v", {{0.0, 20.0}, {20.0, 20.0}});
  const std::string base = "drive-quality --cycle " + cycle + " --trace ";
  struct Case {
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {base + wrong_header, "expected 't,v'"},
      {base + (dir_ / "missing.csv").string(), "cannot open file"},
      {base + short_span, "do not cover the same time span"},
      {base + good + " --f0 -1", "F0 (N) = -1"},
      {base + good + " --f2 nan", "--f2 'nan': not a finite number"},
      {base + good + " --test-mass 0", "test mass (kg) = 0"},
      {"drive-quality --cycle nosuch --trace " + good, "unknown drive cycle 'nosuch'"},
      {"drive-quality --trace " + good, "--cycle is required"},
      // Issue 28: files are streamed with bounded lines, directories named, spans bounded.
      {base + "/dev/zero", "/dev/zero:1: line longer than 1024 bytes"},
      {base + dir_.string(), "is a directory"},
      {"drive-quality --cycle " + dir_.string() + " --trace " + good, "is a directory"},
      {base + good + " --max-samples 100", "3001 grid points at 0.01 s, beyond the limit of 100"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
}

}  // namespace
