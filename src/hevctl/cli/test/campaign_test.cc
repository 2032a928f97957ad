// SPDX-License-Identifier: GPL-3.0-or-later
// Sharded Monte Carlo end to end (issue 18): `montecarlo --shard I/N --out DIR` and `merge`
// give the unsharded run's output byte for byte for N = 1, 3, 7 (LTI and nonlinear); a shard
// re-run writes the same bytes and a killed one leaves no shard file; missing, duplicate and
// foreign shards are bad input in one line, and --allow-missing reports the coverage.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/cli/test/cli_runner.h"
#include "hevctl/test_support/source_tree.h"

namespace {

namespace fs = std::filesystem;
using hevctl::cli::testing::CommandResult;
using hevctl::cli::testing::lines;
using hevctl::cli::testing::run;
using ::testing::HasSubstr;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Campaign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hevctl_campaign_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the N shards of `args` into DIR/name/ and returns the shard file paths, space-separated.
  std::string shards(const std::string& args, int n, const std::string& name) {
    std::string files;
    for (int i = 0; i < n; ++i) {
      const CommandResult r = run("montecarlo " + args + " --shard " + std::to_string(i) + "/" +
                                  std::to_string(n) + " --out " + (dir_ / name).string());
      EXPECT_EQ(r.status, 0) << r.err;
      EXPECT_THAT(r.out, HasSubstr("shard " + std::to_string(i) + "/" + std::to_string(n)));
      files += " " +
               (dir_ / name / ("shard-" + std::to_string(i) + "-of-" + std::to_string(n) + ".json"))
                   .string();
    }
    return files;
  }

  // The unsharded run's stdout (--json and human) and samples.csv against the merge's.
  void expect_merge_equals_unsharded(const std::string& args, int n) {
    const std::string full = (dir_ / "full").string();
    const CommandResult json = run("montecarlo " + args + " --json --no-figures --out " + full);
    ASSERT_EQ(json.status, 0) << json.err;
    const CommandResult human = run("montecarlo " + args);
    ASSERT_EQ(human.status, 0) << human.err;
    const std::string files = shards(args, n, "s" + std::to_string(n));
    const std::string merged = (dir_ / ("m" + std::to_string(n))).string();
    const CommandResult mj = run("merge" + files + " --json --out " + merged);
    ASSERT_EQ(mj.status, 0) << mj.err;
    EXPECT_TRUE(mj.out == json.out) << "N = " << n << ": merge --json differs";
    EXPECT_TRUE(read(fs::path(merged) / "samples.csv") == read(fs::path(full) / "samples.csv"))
        << "N = " << n;
    const CommandResult mh = run("merge" + files);
    EXPECT_EQ(mh.out, human.out) << "N = " << n;
  }

  fs::path dir_;
};

constexpr const char* kLti = "--controller gain:1e-4 -n 40 --seed 5";
// Seven short nonlinear runs, Latin hypercube, a random grade per sample.
constexpr const char* kNonlinear =
    "--controller pid --mode nonlinear -n 7 --t-final 2 --grade random:per-sample --sampling lhs";

TEST_F(Campaign, LtiMergeOfOneThreeAndSevenShardsIsTheUnshardedRun) {
  for (const int n : {1, 3, 7}) expect_merge_equals_unsharded(kLti, n);
}

TEST_F(Campaign, NonlinearMergeIsTheUnshardedRun) { expect_merge_equals_unsharded(kNonlinear, 3); }

TEST_F(Campaign, ARerunShardWritesTheSameBytesAndAKilledOneNoFile) {
  const std::string files = shards(kLti, 3, "a");
  const std::string first = read(dir_ / "a" / "shard-1-of-3.json");
  shards(kLti, 3, "a");
  EXPECT_EQ(read(dir_ / "a" / "shard-1-of-3.json"), first);
  // Killed (SIGKILL, no cleanup possible) half way through a shard of 10,000 nonlinear samples:
  // no shard file, and nothing a merge would take for one.
  const fs::path killed = dir_ / "killed";
  const std::string cmd = std::string("timeout -s KILL 1 ") + HEVCTL_BINARY +
                          " montecarlo --controller pid --mode nonlinear -n 20000 --threads 1 "
                          "--shard 0/2 --out " +
                          killed.string() + " > /dev/null 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(fs::exists(killed / "shard-0-of-2.json"));
}

TEST_F(Campaign, MissingDuplicateAndForeignShardsAreBadInput) {
  const std::string s = (dir_ / "s").string();
  shards(kLti, 3, "s");
  shards("--controller gain:1e-4 -n 40 --seed 6", 3, "other");
  const std::string s0 = s + "/shard-0-of-3.json";
  const std::string s1 = s + "/shard-1-of-3.json";
  const std::string s2 = s + "/shard-2-of-3.json";
  const std::string o1 = (dir_ / "other" / "shard-1-of-3.json").string();
  struct Case {
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"merge " + s0 + " " + s2, "shard 1 of 3 missing"},
      {"merge " + s0 + " " + s0 + " " + s1 + " " + s2, "shard 0 given twice"},
      {"merge " + s0 + " " + o1 + " " + s2, o1 + " belongs to another command"},
      {"merge " + (dir_ / "nope.json").string(), "cannot read shard file"},
      {"montecarlo " + std::string(kLti) + " --shard 3/3 --out " + s, "--shard '3/3'"},
      {"montecarlo " + std::string(kLti) + " --shard 1/2", "needs --out"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
  }
  const CommandResult partial = run("merge " + s0 + " " + s2 + " --allow-missing --json");
  ASSERT_EQ(partial.status, 0) << partial.err;
  EXPECT_THAT(partial.out, HasSubstr("\"coverage\": \"27/40 samples, 2/3 shards (missing: 1)\""));
}

// merge --streaming: counts and extremes equal the unsharded run's, and each quantile is
// within its relative accuracy of the exact order statistic of rank floor(q (n - 1)), read from
// the unsharded run's samples.csv.
TEST_F(Campaign, StreamingMergeKeepsItsErrorBound) {
  const std::string files = shards(kLti, 3, "s");
  const CommandResult r = run("merge" + files + " --streaming --alpha 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const CommandResult full = run("montecarlo " + std::string(kLti) + " --json --no-figures --out " +
                                 (dir_ / "full").string());
  ASSERT_EQ(full.status, 0) << full.err;
  const nlohmann::json f = nlohmann::json::parse(full.out);
  EXPECT_EQ(j.at("samples"), 40);
  EXPECT_EQ(j.at("stable_count"), f.at("stable_count"));
  // The settling times of the stable samples, sorted (column 28 of samples.csv: index, 20
  // parameters, stable, spectral_abscissa, overshoot, rise, settling, ...).
  std::istringstream csv(read(dir_ / "full" / "samples.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<double> settling;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (cells.at(21) == "1") settling.push_back(std::stod(cells.at(25)));
  }
  std::sort(settling.begin(), settling.end());
  const nlohmann::json& st = j.at("stats").at("settling_time_s");
  EXPECT_EQ(st.at("count").get<std::size_t>(), settling.size());
  EXPECT_EQ(st.at("min").get<double>(),
            f.at("stats").at("settling_time_s").at("min").get<double>());
  EXPECT_EQ(st.at("max").get<double>(),
            f.at("stats").at("settling_time_s").at("max").get<double>());
  for (const auto& [key, q] :
       {std::pair{"median", 0.5}, std::pair{"p05", 0.05}, std::pair{"p95", 0.95}}) {
    const double exact = settling[static_cast<std::size_t>(
        std::floor(q * static_cast<double>(settling.size() - 1)))];
    EXPECT_LE(std::abs(st.at(key).get<double>() - exact), 0.01 * exact) << key;
  }
}

// `hevctl campaign ENGINE` prints a script; run with bash it leaves the unsharded run's files
// in DIR/merged/ (here samples.csv, the only file montecarlo --out writes).
class CampaignEngine : public Campaign {
 protected:
  void run_script(const std::string& engine, const std::string& script_args,
                  const std::string& env) {
    const fs::path out = dir_ / engine;
    const CommandResult script =
        run("campaign " + engine + " --shards 3 --out " + out.string() + " " + kLti);
    ASSERT_EQ(script.status, 0) << script.err;
    EXPECT_THAT(script.out, HasSubstr("--shard"));
    const fs::path file = dir_ / (engine + ".sh");
    std::ofstream(file) << script.out;
    const std::string cmd = env + " timeout 300 bash " + file.string() + " " + script_args + " > " +
                            (dir_ / (engine + ".log")).string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / (engine + ".log"));
    const CommandResult full =
        run("montecarlo " + std::string(kLti) + " --no-figures --out " + (dir_ / "full").string());
    ASSERT_EQ(full.status, 0) << full.err;
    EXPECT_TRUE(read(out / "merged" / "samples.csv") == read(dir_ / "full" / "samples.csv"));
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(fs::exists(out / "shards" / ("shard-" + std::to_string(i) + "-of-3.json")));
    }
    // Run again: every shard file exists, so it only merges, to the same bytes.
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / (engine + ".log"));
    EXPECT_TRUE(read(out / "merged" / "samples.csv") == read(dir_ / "full" / "samples.csv"));
  }
};

TEST_F(CampaignEngine, GnuParallelOnThisMachine) {
  ASSERT_EQ(std::system("command -v parallel > /dev/null"), 0)
      << "GNU parallel is not installed (tools/setup-deps.sh installs it)";
  run_script("parallel", "", "");
}

// A single-node Slurm started for the test (tools/slurm-single-node.sh: munged --force,
// slurmctld and slurmd on localhost with a private slurm.conf; as root), the job array and the
// dependent merge submitted by the script with sbatch, `--wait` for both; then the daemons are
// stopped by their process ids.
TEST_F(CampaignEngine, SlurmJobArrayAndDependentMerge) {
  ASSERT_EQ(std::system("command -v sbatch > /dev/null && command -v munged > /dev/null"), 0)
      << "slurm-wlm and munge are not installed (tools/setup-deps.sh installs them)";
  const fs::path cluster = dir_ / "slurm";
  const std::string tool = hevctl::test_support::source_path("tools/slurm-single-node.sh").string();
  const std::string start =
      tool + " start " + cluster.string() + " > " + (dir_ / "slurm-start.log").string() + " 2>&1";
  ASSERT_EQ(std::system(start.c_str()), 0) << read(dir_ / "slurm-start.log");
  run_script("slurm", "--wait", "SLURM_CONF=" + (cluster / "slurm.conf").string());
  const std::string stop = tool + " stop " + cluster.string();
  EXPECT_EQ(std::system(stop.c_str()), 0);
}

TEST_F(Campaign, CampaignBadInputIsOneLine) {
  const std::string out = (dir_ / "c").string();
  struct Case {
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"campaign pbs --shards 3 --out " + out + " " + kLti, "expected slurm or parallel"},
      {"campaign parallel --shards 0 --out " + out + " " + kLti, "--shards '0'"},
      {"campaign parallel --shards 3 --out " + out + " " + kLti + " --json", "--json is the"},
      {"campaign slurm --shards 3 --out " + out + " " + kLti + " --sshlogin h", "--sshlogin"},
      {"campaign slurm --shards 3 --out " + out + " --controller gain:1e-4 --bogus 1",
       "montecarlo options"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
  }
}

}  // namespace
