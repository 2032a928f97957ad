// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl montecarlo` end to end: the JSON contract, determinism across thread counts (byte-
// identical output), the one-line bad-input errors (exit 2) and --out.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

TEST(MonteCarloCli, LtiJsonShape) {
  const CommandResult r = run("montecarlo --controller gain:1e-4 -n 20 --seed 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("samples").get<int>(), 20);
  EXPECT_GE(j.at("stable_fraction").get<double>(), 0.0);
  EXPECT_LE(j.at("stable_fraction").get<double>(), 1.0);
  for (const char* k :
       {"overshoot_pct", "rise_time_s", "settling_time_s", "gain_margin_db", "phase_margin_deg"}) {
    for (const char* s : {"min", "max", "median", "p05", "p95"}) {
      EXPECT_TRUE(j.at("stats").at(k).contains(s)) << k << "." << s;
    }
    EXPECT_LE(j["stats"][k]["min"].get<double>(), j["stats"][k]["median"].get<double>()) << k;
    EXPECT_LE(j["stats"][k]["median"].get<double>(), j["stats"][k]["max"].get<double>()) << k;
  }
  EXPECT_TRUE(j.at("worst").contains("parameters"));
  EXPECT_TRUE(j.at("assumptions").is_array());
  // Table 7 "P" is attached for gain:1e-4 (data/paper.toml [table7.P]).
  EXPECT_EQ(j.at("paper").at("nominal").at("GM").get<double>(), 29.9);
}

TEST(MonteCarloCli, ByteIdenticalForOneAndTwoThreads) {
  const CommandResult one =
      run("montecarlo --controller paper:C_hinf -n 16 --seed 5 --threads 1 --json");
  const CommandResult two =
      run("montecarlo --controller paper:C_hinf -n 16 --seed 5 --threads 2 --json");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  const CommandResult other =
      run("montecarlo --controller paper:C_hinf -n 16 --seed 6 --threads 2 --json");
  EXPECT_NE(one.out, other.out);
}

TEST(MonteCarloCli, BadInputIsOneLineExitTwo) {
  const struct {
    const char* args;
    const char* needle;
  } cases[] = {
      {"montecarlo --controller gain:1e-4 -n 0", "'0'"},
      {"montecarlo --controller gain:1e-4 -n -3", "'-3'"},
      {"montecarlo --controller paper:C_nope -n 5", "C_nope"},
      {"montecarlo --controller gain:1e-4 -n 5 --seed abc", "'abc'"},
      {"montecarlo --controller gain:1e-4 -n 5 --mode fuzzy", "'fuzzy'"},
      {"montecarlo --controller gain:1e-4 -n 5 --sampling halton", "'halton'"},
  };
  for (const auto& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
  }
}

TEST(MonteCarloCli, OutWritesPerSampleCsv) {
  const fs::path dir = hevctl::test_support::fresh_path("mc_out");
  const CommandResult r =
      run("montecarlo --controller gain:1e-4 -n 7 --seed 2 --no-figures --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir / "samples.csv");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(lines(ss.str()), 8);  // header + 7 samples
  EXPECT_EQ(ss.str().rfind("index,R_a,", 0), 0U);
  fs::remove_all(dir);
}

TEST(MonteCarloCli, WorstCaseJson) {
  const CommandResult r =
      run("montecarlo --controller gain:1e-4 --worst-case --box-samples 64 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("dimension").get<int>(), 15);
  EXPECT_TRUE(j.at("worst").at("spectral_abscissa").is_number());
  EXPECT_TRUE(j.at("worst").at("parameters").contains("K_sp"));
  EXPECT_GE(j["worst"]["spectral_abscissa"].get<double>(),
            j["nominal_spectral_abscissa"].get<double>());
}

// --config FILE gives the nonlinear mode what the flags give (issue 29 item 6): the same JSON
// and the same shard file, byte for byte; a flag beside the file wins; params, which the Monte
// Carlo varies, is refused (exit 2). The reference is the same run spelled with flags.
TEST(MonteCarloCli, ConfigFileGivesWhatTheFlagsGive) {
  const hevctl::test_support::ScratchDir dir("mc_config");
  {
    std::ofstream(dir / "run.toml") << "t-final = 2.0\nsolver = \"rk4\"\ngrade = \"const:5\"\n";
    std::ofstream(dir / "params.toml") << "params = \"upper\"\n";
  }
  const std::string base = "montecarlo --controller pid --mode nonlinear -n 2 --seed 3 ";
  const CommandResult flags = run(base + "--t-final 2 --solver rk4 --grade const:5 --json");
  ASSERT_EQ(flags.status, 0) << flags.err;
  const CommandResult config = run(base + "--config " + (dir / "run.toml").string() + " --json");
  ASSERT_EQ(config.status, 0) << config.err;
  EXPECT_EQ(config.out, flags.out);
  const CommandResult beside =
      run(base + "--config " + (dir / "run.toml").string() + " --grade const:5 --t-final 2 --json");
  EXPECT_EQ(beside.out, flags.out);
  for (const std::string& spelled : {std::string("--t-final 2 --solver rk4 --grade const:5"),
                                     "--config " + (dir / "run.toml").string()}) {
    const fs::path out = dir / (spelled[2] == 't' ? "flags" : "config");
    ASSERT_EQ(run(base + spelled + " --shard 0/2 --out " + out.string()).status, 0);
  }
  EXPECT_EQ(hevctl::test_support::read_file(dir / "config" / "shard-0-of-2.json"),
            hevctl::test_support::read_file(dir / "flags" / "shard-0-of-2.json"));
  const CommandResult params = run(base + "--config " + (dir / "params.toml").string());
  EXPECT_EQ(params.status, 2);
  EXPECT_NE(params.err.find("'params' is not montecarlo's"), std::string::npos) << params.err;
}

}  // namespace
