// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl cycles` and `--profile cycle:NAME` end to end: the JSON contract, the table, the
// resolved run length and start, bad names.
#include "hevctl/sim/cycles.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/core/format.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;
using ::testing::HasSubstr;

TEST(CyclesCli, JsonListsEveryCycleWithTheLibrarysFigures) {
  const CommandResult r = run("cycles --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json j = json::parse(r.out);
  const json& cycles = j.at("cycles");
  ASSERT_EQ(cycles.size(), hevctl::sim::kDriveCycleNames.size());
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const auto& [cycle, name] = hevctl::sim::kDriveCycleNames[i];
    const hevctl::sim::CycleInfo info = hevctl::sim::cycle_info(cycle);
    const json& c = cycles[i];
    SCOPED_TRACE(std::string(name));
    EXPECT_EQ(c.size(), 6u);  // name, duration_s, distance_m, max_speed_mps, mean_speed_mps, source
    EXPECT_EQ(c.at("name"), name);
    // JSON numbers round-trip doubles exactly (nlohmann writes the shortest exact form).
    EXPECT_EQ(c.at("duration_s").get<double>(), info.duration_s);
    EXPECT_EQ(c.at("distance_m").get<double>(), info.distance_m);
    EXPECT_EQ(c.at("max_speed_mps").get<double>(), info.max_speed_mps);
    EXPECT_EQ(c.at("mean_speed_mps").get<double>(), info.mean_speed_mps);
    EXPECT_EQ(c.at("source"), info.source);
  }
  // Spot values (data/cycles/README.md): WLTC class 3b, 1800 s and 23,266 m (GTR 15).
  EXPECT_EQ(cycles[5].at("duration_s").get<double>(), 1800.0);
  EXPECT_NEAR(cycles[5].at("distance_m").get<double>(), 23266.0, 0.5);
}

TEST(CyclesCli, TableHasOneRowPerCycle) {
  const CommandResult r = run("cycles");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("duration s"));
  for (const auto& [cycle, name] : hevctl::sim::kDriveCycleNames) {
    EXPECT_THAT(r.out, HasSubstr("\n" + std::string(name) + " ")) << name;
  }
  // WLTC class 3b's row: 1800 s, 23.266 km, 131.3 km/h, 46.53 km/h.
  EXPECT_THAT(r.out, HasSubstr("1800       23.266     131.3      46.53"));
}

// A cycle with --t-final and --start left at their defaults runs whole, from rest; an explicit
// --t-final wins.
TEST(CyclesCli, SimulateACycleResolvesLengthAndStart) {
  {
    const CommandResult r = run("simulate --profile cycle:us06 --grade none --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("status"), "ok");
    EXPECT_EQ(j.at("assumptions").at("t_final_s").get<double>(), 600.0);
    EXPECT_EQ(j.at("assumptions").at("start"), "standing");
    EXPECT_THAT(j.at("assumptions").at("profile").get<std::string>(), HasSubstr("us06"));
    // The friction brake is on for a cycle (--brake auto): it holds each idle and the car
    // stays inside the trace's tolerance (measured 0.13 m/s RMSSE, no excursion).
    EXPECT_THAT(j.at("assumptions").at("brake").get<std::string>(), HasSubstr("friction"));
    EXPECT_EQ(j.at("metrics").at("brake").at("holds").get<long>(), 6);
    EXPECT_GT(j.at("metrics").at("closed_throttle_limit").at("min_speed_mps").get<double>(), -1e-3);
    EXPECT_EQ(j.at("metrics").at("trace_tolerance").at("violations").get<int>(), 0);
    EXPECT_LT(j.at("metrics").at("drive_quality").at("rmsse_mps").get<double>(), 0.2);
  }
  {
    // --brake none: the paper's plant, which rolls back at the start of the default 10° climb.
    const CommandResult r =
        run("simulate --profile cycle:us06 --t-final 30.001 --brake none "
            "--json");
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("assumptions").at("brake"), "none (the paper's plant)");
    EXPECT_FALSE(j.at("metrics").contains("brake"));
    EXPECT_LT(j.at("metrics").at("closed_throttle_limit").at("min_speed_mps").get<double>(), -0.1);
  }
  {
    const CommandResult r =
        run("simulate --profile cycle:wltc3b --t-final 30 --start steady --grade none --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("assumptions").at("t_final_s").get<double>(), 30.0);
    EXPECT_EQ(j.at("assumptions").at("start"), "steady");
  }
  {
    // The paper's profile keeps the paper's defaults: 20 s from trim.
    const CommandResult r = run("simulate --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("assumptions").at("t_final_s").get<double>(), 20.0);
    EXPECT_EQ(j.at("assumptions").at("start"), "steady");
    EXPECT_EQ(j.at("assumptions").at("brake"), "none (the paper's plant)");
  }
}

TEST(CyclesCli, UnknownCycleIsBadInputListingTheNames) {
  const CommandResult r = run("simulate --profile cycle:nedc2");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--profile 'cycle:nedc2': unknown drive cycle 'nedc2'; valid "
                               "names: nedc, ftp75, udds, hwfet, us06, wltc3b"));
}

// --out DIR/cycles.csv: the table of --json, one row a cycle, each number the shortest text
// that reads back as the library's double (core::format_value), the source quoted.
TEST(CyclesCli, OutWritesTheTableAsCsv) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hevctl_cycles_out_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CommandResult r = run("cycles --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir / "cycles.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "name,duration_s,distance_m,max_speed_mps,mean_speed_mps,source");
  for (const auto& [cycle, name] : hevctl::sim::kDriveCycleNames) {
    const hevctl::sim::CycleInfo info = hevctl::sim::cycle_info(cycle);
    ASSERT_TRUE(std::getline(in, line)) << name;
    EXPECT_EQ(line, std::string(name) + "," + hevctl::core::format_value(info.duration_s) + "," +
                        hevctl::core::format_value(info.distance_m) + "," +
                        hevctl::core::format_value(info.max_speed_mps) + "," +
                        hevctl::core::format_value(info.mean_speed_mps) + ",\"" + info.source +
                        "\"");
  }
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_TRUE(std::filesystem::exists(dir / "cycles.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
