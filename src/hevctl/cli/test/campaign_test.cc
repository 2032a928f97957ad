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
#include "hevctl/test_support/files.h"
#include "hevctl/test_support/source_tree.h"

namespace {

using namespace hevctl::cli::testing;
using ::testing::HasSubstr;

class Campaign : public ::testing::Test {
 protected:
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
    EXPECT_TRUE(read_file(fs::path(merged) / "samples.csv") ==
                read_file(fs::path(full) / "samples.csv"))
        << "N = " << n;
    const CommandResult mh = run("merge" + files);
    EXPECT_EQ(mh.out, human.out) << "N = " << n;
  }

  hevctl::test_support::ScratchDir scratch_{"campaign"};
  const fs::path dir_ = scratch_.path();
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
  const std::string first = read_file(dir_ / "a" / "shard-1-of-3.json");
  shards(kLti, 3, "a");
  EXPECT_EQ(read_file(dir_ / "a" / "shard-1-of-3.json"), first);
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
  std::istringstream csv(read_file(dir_ / "full" / "samples.csv"));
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
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir_ / (engine + ".log"));
    const CommandResult full =
        run("montecarlo " + std::string(kLti) + " --no-figures --out " + (dir_ / "full").string());
    ASSERT_EQ(full.status, 0) << full.err;
    EXPECT_TRUE(read_file(out / "merged" / "samples.csv") ==
                read_file(dir_ / "full" / "samples.csv"));
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(fs::exists(out / "shards" / ("shard-" + std::to_string(i) + "-of-3.json")));
    }
    // Run again: every shard file exists, so it only merges, to the same bytes.
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir_ / (engine + ".log"));
    EXPECT_TRUE(read_file(out / "merged" / "samples.csv") ==
                read_file(dir_ / "full" / "samples.csv"));
  }
};

TEST_F(CampaignEngine, GnuParallelOnThisMachine) {
  ASSERT_EQ(std::system("command -v parallel > /dev/null"), 0)
      << "GNU parallel is not installed (tools/setup-deps.sh installs it)";
  run_script("parallel", "", "");
}

// A single-node Slurm started for the test (tools/slurm-single-node.sh: munged --force,
// slurmctld and slurmd on localhost with a private slurm.conf; as root), the job arrays and the
// dependent merge submitted by the script with sbatch, `--wait` for both; then the daemons are
// stopped by their process ids. The cluster's MaxArraySize is 2, so that the 3 shards go in two
// arrays (shards 0-1 and 2) and the merge waits for both (issue 28 item 8).
TEST_F(CampaignEngine, SlurmJobArrayAndDependentMerge) {
  ASSERT_EQ(std::system("command -v sbatch > /dev/null && command -v munged > /dev/null"), 0)
      << "slurm-wlm and munge are not installed (tools/setup-deps.sh installs them)";
  const fs::path cluster = dir_ / "slurm";
  const std::string tool = hevctl::test_support::source_path("tools/slurm-single-node.sh").string();
  const std::string start = "HEVCTL_SLURM_MAX_ARRAY_SIZE=2 " + tool + " start " + cluster.string() +
                            " > " + (dir_ / "slurm-start.log").string() + " 2>&1";
  ASSERT_EQ(std::system(start.c_str()), 0) << read_file(dir_ / "slurm-start.log");
  run_script("slurm", "--wait", "SLURM_CONF=" + (cluster / "slurm.conf").string());
  EXPECT_TRUE(fs::exists(dir_ / "slurm" / "logs" / "shards-from-0-task-1.out"));
  EXPECT_TRUE(fs::exists(dir_ / "slurm" / "logs" / "shards-from-2-task-0.out"));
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

// ---- Issue 28: shards that do not belong together, bounded input, scripts that stay scripts.

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }
void write_json(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(1); }

// `s` inside bash's double quotes.
std::string escape_dq(const std::string& s) {
  std::string q;
  for (const char c : s) {
    if (c == '"' || c == '\\' || c == '$' || c == '`') q += '\\';
    q += c;
  }
  return q;
}

// Stand-ins for the engines and hevctl in DIR/bin, for running a generated script without a
// cluster: each records its arguments (NUL-separated, one file a call, in $LOG) and, for
// parallel, the number of lines on its stdin; sbatch prints a job id; scontrol reports
// MaxArraySize = 1001 (Slurm's default).
fs::path fake_engines(const fs::path& dir) {
  fs::path bin = dir / "bin";
  fs::create_directories(bin);
  const std::string record =
      "#!/bin/bash\n"
      "mkdir -p \"$LOG\"\n"
      "n=$(find \"$LOG\" -mindepth 1 -name \"$(basename \"$0\")-*\" | wc -l)\n"
      "f=\"$LOG/$(basename \"$0\")-$n\"\n"
      "printf '%s\\0' \"$@\" > \"$f\"\n";
  std::ofstream(bin / "sbatch") << record << "echo \"$((1000 + n))\"\n";
  std::ofstream(bin / "parallel") << record << "wc -l > \"$f.stdin\"\n";
  std::ofstream(bin / "hevctl") << record;
  std::ofstream(bin / "scontrol") << "#!/bin/bash\necho 'MaxArraySize            = 1001'\n";
  for (const char* f : {"sbatch", "parallel", "hevctl", "scontrol"}) {
    fs::permissions(bin / f, fs::perms::owner_all);
  }
  return bin;
}

// The arguments one stand-in call recorded.
std::vector<std::string> recorded_args(const fs::path& file) {
  std::vector<std::string> args;
  std::istringstream in(read_file(file));
  for (std::string a; std::getline(in, a, '\0');) args.push_back(a);
  return args;
}

// Every file of `a` is in `b` with the same bytes, and no other.
void expect_same_files(const fs::path& a, const fs::path& b) {
  std::vector<std::string> na;
  std::vector<std::string> nb;
  for (const auto& e : fs::directory_iterator(a)) na.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) nb.push_back(e.path().filename().string());
  std::sort(na.begin(), na.end());
  std::sort(nb.begin(), nb.end());
  EXPECT_EQ(na, nb) << a << " against " << b;
  for (const std::string& n : na)
    EXPECT_TRUE(read_file(a / n) == read_file(b / n)) << n << " differs";
}

// Issue 28 item 6: merge --out writes the unsharded run's files, figures included
// (fig-mc-histograms, and fig-mc-speed-envelope in nonlinear mode, from the speed traces the
// nonlinear shards keep): the same file names and the same bytes (gnuplot's SVG and PNG are
// deterministic for the same data and script).
TEST_F(Campaign, MergeOutIsTheUnshardedRunsOutputFiguresIncluded) {
  for (const std::string& args : {std::string(kLti), std::string(kNonlinear)}) {
    fs::remove_all(dir_ / "full");
    fs::remove_all(dir_ / "m");
    fs::remove_all(dir_ / "s");
    const CommandResult full = run("montecarlo " + args + " --out " + (dir_ / "full").string());
    ASSERT_EQ(full.status, 0) << full.err;
    ASSERT_TRUE(fs::exists(dir_ / "full" / "fig-mc-histograms.svg"));
    shards(args, 3, "s");
    const CommandResult m =
        run("merge --from-dir " + (dir_ / "s").string() + " --out " + (dir_ / "m").string());
    ASSERT_EQ(m.status, 0) << m.err;
    expect_same_files(dir_ / "full", dir_ / "m");
  }
  EXPECT_TRUE(fs::exists(dir_ / "m" / "fig-mc-speed-envelope.svg"));
}

// Issue 28 item 5: every shard edited or mixed the way the issue found merged is refused, exit
// 2, one line naming what is wrong, and no --out directory.
TEST_F(Campaign, ShardsThatDoNotBelongTogetherAreRefused) {
  shards(kLti, 3, "s");
  const fs::path s = dir_ / "s";
  const fs::path e = dir_ / "edited";
  fs::create_directories(e);
  const nlohmann::json s0 = read_json(s / "shard-0-of-3.json");
  const nlohmann::json s1 = read_json(s / "shard-1-of-3.json");
  nlohmann::json j = s1;  // shard 1 with shard 0's range and samples
  j["header"]["first"] = 0;
  j["header"]["last"] = 13;
  j["samples"] = s0["samples"];
  write_json(e / "range0.json", j);
  j = read_json(s / "shard-2-of-3.json");  // a range past n = 40
  j["header"]["first"] = 35;
  j["header"]["last"] = 45;
  write_json(e / "past.json", j);
  j = s1;  // one sample value edited
  j["samples"][3]["overshoot_pct"] = 1.5;
  write_json(e / "value.json", j);
  j = s1;  // shard 7 of 3 (a segfault before)
  j["header"]["shard"] = 7;
  write_json(e / "shard7.json", j);
  j = s1;  // 1e18 shards (exit 3, out of memory, before)
  j["header"]["shards"] = 1e18;
  write_json(e / "shards1e18.json", j);
  j = s1;
  j["header"]["shards"] = 1000000000000000000ULL;
  write_json(e / "shards10e18.json", j);
  // A header nested 100,000 deep (a stack overflow before).
  std::ofstream(e / "nested.json") << "{\"header\":{\"options\":" << std::string(100000, '[')
                                   << std::string(100000, ']') << "}}";
  // 1 MB of one line: the error line quotes at most ~100 characters of it.
  std::ofstream(e / "long.json") << "{\"header\":{\"mode\":\"" << std::string(1000000, 'x');
  j = s1;
  j["header"]["mode"] = std::string(100000, 'y');
  write_json(e / "longmode.json", j);
  const std::string a = (s / "shard-0-of-3.json").string() + " ";
  const std::string c = " " + (s / "shard-2-of-3.json").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {a + (e / "range0.json").string() + c, "range [0, 13) is not shard 1/3's [13, 26)"},
      {a + (s / "shard-1-of-3.json").string() + " " + (e / "past.json").string(),
       "range [35, 45) is not shard 2/3's [26, 40)"},
      {a + (e / "value.json").string() + c, "do not match their checksum"},
      {a + (e / "shard7.json").string() + c, "shard 7 of 3: expected 0 <= shard < shards"},
      {a + (e / "shards1e18.json").string() + c, "shards 1e+18: expected a non-negative integer"},
      {a + (e / "shards10e18.json").string() + c, "shards 1000000000000000000: expected 1 to"},
      {a + (e / "nested.json").string(), "nested deeper than 8 levels"},
      {a + (e / "long.json").string(), "not a readable shard file"},
      {a + (e / "longmode.json").string(), "expected lti or nonlinear"},
      {a + "/dev/zero", "/dev/zero is not a regular file"},
  };
  for (const auto& k : cases) {
    const CommandResult r = run("merge " + k.args + " --out " + (dir_ / "o").string());
    EXPECT_EQ(r.status, 2) << k.args << "\n" << r.err.substr(0, 300);
    EXPECT_EQ(lines(r.err), 1) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 700U) << "an error line quotes at most ~100 characters of input";
    EXPECT_THAT(r.err, HasSubstr(k.message)) << k.args;
    EXPECT_FALSE(fs::exists(dir_ / "o")) << k.args;
  }
}

// Issue 28 item 5: the digest covers the contents of the files the options name: a controller
// file edited between shard 0 and shard 1 is another campaign, and a merge whose controller
// file changed since the shards ran, or cannot be found (a relative path, another directory;
// item 12: no empty --out left), is refused.
TEST_F(Campaign, TheInputFilesContentsBelongToTheCampaign) {
  const fs::path work = dir_ / "work";
  fs::create_directories(work);
  const std::string cd = "cd " + work.string() + " && " + HEVCTL_BINARY + " ";
  // A first-order controller file, K = c/(s + 10), as hinf/reduce --out write it (realization).
  const auto controller = [&](const std::string& num) {
    std::ofstream(work / "k.json")
        << R"({"realization": {"a": [[-10]], "b": [[1]], "c": [[)" << num << R"(]], "d": [[0]]}})";
  };
  controller("1e-3");
  const std::string args = " --controller k.json -n 30 --out s";
  ASSERT_EQ(std::system((cd + "montecarlo" + args + " --shard 0/3 > /dev/null").c_str()), 0);
  controller("2e-3");
  ASSERT_EQ(std::system((cd + "montecarlo" + args + " --shard 1/3 > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((cd + "montecarlo" + args + " --shard 2/3 > /dev/null").c_str()), 0);
  const std::string s0 = (work / "s" / "shard-0-of-3.json").string();
  const std::string s1 = (work / "s" / "shard-1-of-3.json").string();
  const std::string s2 = (work / "s" / "shard-2-of-3.json").string();
  const std::string err = (dir_ / "err").string();
  const auto merge = [&](const std::string& where, const std::string& files) {
    const int st = std::system(("cd " + where + " && " + HEVCTL_BINARY + " merge " + files +
                                " --out o > /dev/null 2> " + err)
                                   .c_str());
    return std::pair{WEXITSTATUS(st), read_file(err)};
  };
  auto [status, message] = merge(work.string(), s0 + " " + s1 + " " + s2);
  EXPECT_EQ(status, 2);
  EXPECT_THAT(message, HasSubstr("belongs to another 'k.json' (the file's contents differ)"));
  controller("3e-3");  // changed again since shards 1 and 2 ran
  std::tie(status, message) = merge(work.string(), s1 + " " + s2 + " --allow-missing");
  EXPECT_EQ(status, 2);
  EXPECT_THAT(message, HasSubstr("'k.json' has changed since the shards ran"));
  controller("2e-3");
  std::tie(status, message) = merge(work.string(), s1 + " " + s2 + " --allow-missing");
  EXPECT_EQ(status, 0) << message;
  std::tie(status, message) = merge(dir_.string(), s1 + " " + s2 + " --allow-missing");
  EXPECT_EQ(status, 2);
  EXPECT_THAT(message, HasSubstr("input file 'k.json'"));
  EXPECT_THAT(message, HasSubstr("cannot be read here"));
  EXPECT_EQ(lines(message), 1) << message;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

// Issue 28 item 5: a shard computed with another BLAS (OpenBLAS through the dynamic loader's
// search path, as Debian's alternatives would select it) is refused, both libraries named.
TEST_F(Campaign, ShardsOfTwoBlasLibrariesAreRefused) {
  const fs::path openblas = "/usr/lib/x86_64-linux-gnu/openblas-pthread";
  if (!fs::exists(openblas / "libblas.so.3")) {
    GTEST_SKIP() << "libopenblas0-pthread is not installed: no second BLAS to mix";
  }
  const std::string s = (dir_ / "s").string();
  for (int i = 0; i < 2; ++i) {
    // Shard 0 with the reference BLAS/LAPACK and shard 1 with OpenBLAS, each selected
    // explicitly: the system's may be either, and .ci/run's openblas stage sets
    // LD_LIBRARY_PATH for every test.
    const std::string reference = "/usr/lib/x86_64-linux-gnu/blas:/usr/lib/x86_64-linux-gnu/lapack";
    const std::string env = "LD_LIBRARY_PATH=" + (i == 1 ? openblas.string() : reference) + " ";
    const std::string cmd = env + HEVCTL_BINARY + " montecarlo " + kLti + " --shard " +
                            std::to_string(i) + "/2 --out " + s + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  const CommandResult r =
      run("merge " + s + "/shard-0-of-2.json " + s + "/shard-1-of-2.json --out " + s + "/m");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("different numerical libraries"));
  EXPECT_THAT(r.err, HasSubstr("openblas-pthread/libblas.so.3"));
  EXPECT_THAT(r.err, HasSubstr("/blas/libblas.so.3"));
  EXPECT_FALSE(fs::exists(dir_ / "s" / "m"));
}

// Issue 28 items 12 and 13: a bad --shard or sample count is refused (exit 2, one line naming
// the value and the limit) before --out exists.
TEST_F(Campaign, BadShardsAndSampleCountsLeaveNoOut) {
  const std::string out = (dir_ / "o").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"-n 40 --shard 3/3", "--shard '3/3'"},
      {"-n 40 --shard 0/0", "--shard '0/0'"},
      {"-n 40 --shard -1/2", "--shard '-1/2'"},
      {"-n 40 --shard 0/2/3", "--shard '0/2/3'"},
      {"-n 40 --shard 0/41",
       "--shard '0/41': expected I/N with 0 <= I < N <= the number of samples (40)"},
      {"--shard 0/2000000 -n 1000000000000", "N <= 1000000"},
      // 1e12 samples in one process: refused, naming the limit and its flag.
      {"-n 1000000000000", "more than --max-mc-samples 1000000"},
      {"-n 1000000000001 --shard 0/1000000", "at most 1000000000000 samples in a run"},
      // The exponent spelling is not an integer: refused, naming the limits too.
      {"-n 1e12",
       "--samples '1e12': expected a positive integer number of samples, at most "
       "1000000 in one process (--max-mc-samples)"},
  };
  for (const auto& c : cases) {
    const CommandResult r = run("montecarlo --controller gain:1e-4 " + c.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // --max-mc-samples lifts the limit: 41 samples with a limit of 40 are refused, then run.
  EXPECT_EQ(run("montecarlo --controller gain:1e-4 -n 41 --max-mc-samples 40").status, 2);
  EXPECT_EQ(run("montecarlo --controller gain:1e-4 -n 41 --max-mc-samples 41").status, 0);
}

// Issue 28 item 7: no argument can make a generated script run a command. Control characters
// (the newline that broke out of "# Generated by:") are refused; quotes, spaces and $(...) are
// quoted, here in --out, which the script must create as one directory of that name.
TEST_F(Campaign, CampaignScriptsRunNoInjectedCommand) {
  for (const std::string engine : {"slurm", "parallel"}) {
    // The issue's reproducer (run() runs /bin/sh, so printf makes the newline).
    const CommandResult nl = run("campaign " + engine +
                                 " --shards 2 --out camp --controller \"$(printf 'gain:1e-4\\n"
                                 "touch INJECTED #')\"");
    EXPECT_EQ(nl.status, 2) << nl.err;
    EXPECT_THAT(nl.err, HasSubstr("holds a control character"));
    EXPECT_TRUE(nl.out.empty());
    const CommandResult cr =
        run("campaign " + engine + " --shards 2 --out \"$(printf 'c\\rtouch INJECTED')\" " + kLti);
    EXPECT_EQ(cr.status, 2) << cr.err;
    EXPECT_THAT(cr.err, HasSubstr("--out 'c?touch INJECTED' holds a control character"));
  }
  // A quote, $(...) and a backquote in --out, run with stand-in engines that record their
  // arguments (fake_engines): the script creates that one directory and nothing else runs.
  const fs::path bin = fake_engines(dir_);
  const std::string out = (dir_ / "c a'm$(touch INJECTED)`touch INJECTED`").string();
  for (const std::string engine : {"slurm", "parallel"}) {
    const CommandResult script =
        run("campaign " + engine + " --shards 2 --out \"" + escape_dq(out) + "\" " + kLti);
    ASSERT_EQ(script.status, 0) << script.err;
    std::ofstream(dir_ / "script.sh") << script.out;
    const std::string cmd = "cd " + dir_.string() + " && PATH=" + bin.string() +
                            ":$PATH HEVCTL=" + (bin / "hevctl").string() +
                            " LOG=" + (dir_ / "log").string() + " bash script.sh > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << script.out;
    EXPECT_TRUE(fs::is_directory(fs::path(out) / "shards")) << out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "INJECTED"));
  EXPECT_FALSE(fs::exists("INJECTED"));
}

// Issue 28 item 8: a campaign whose every shard would fail is refused before it prints a script
// (exit 2, montecarlo's own message: the same checks, not a copy of them).
TEST_F(Campaign, CampaignRefusesWhatEveryShardWouldRefuse) {
  const std::string out = " --out " + (dir_ / "c").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"-n 10 --shards 100 --controller gain:1e-4", "--shard '99/100': expected I/N"},
      {"--shards 3 --controller paper:nosuch", "--controller 'paper:nosuch'"},
      {"--shards 3 --controller gain:1e-4 -n 0", "--samples '0'"},
      {"--shards 3 --controller gain:1e-4 --mode bogus", "--mode 'bogus'"},
      {"--shards 3 --controller gain:1e-4 --threads 4", "--threads is the campaign's own"},
      {"--shards 3 --controller pid --mode nonlinear --profile nosuch", "--profile 'nosuch'"},
      {"--shards 2 --controller gain:1e-4 -n 4000000", "more than --max-mc-samples"},
  };
  for (const auto& c : cases) {
    for (const std::string engine : {"slurm", "parallel"}) {
      const CommandResult r = run("campaign " + engine + out + " " + c.args);
      EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
      EXPECT_TRUE(r.out.empty()) << "no script for " << c.args;
    }
  }
}

// Issue 28 item 8: the scripts of a 100,000-shard campaign, run with stand-in engines
// (fake_engines), pass no list of shards on any command line (the kernel refuses an argv past
// ~2 MB: Slurm's merge --wrap failed above ~3,500 shards, GNU parallel's merge above ~40,000):
// the merge reads DIR/shards.list, which names every shard once, and Slurm's shards go in
// arrays of at most MaxArraySize tasks that together cover 0..N-1.
TEST_F(Campaign, ScriptsOf100000ShardsKeepEveryCommandLineShort) {
  constexpr std::size_t kShards = 100000;
  const fs::path bin = fake_engines(dir_);
  const auto argv_bytes = [](const std::vector<std::string>& args) {
    std::size_t n = 0;
    for (const std::string& a : args) n += a.size() + 1;
    return n;
  };
  for (const std::string engine : {"parallel", "slurm"}) {
    const fs::path out = dir_ / engine;
    const fs::path log = dir_ / (engine + "-log");
    const CommandResult script = run("campaign " + engine + " --shards 100000 --out " +
                                     out.string() + " --controller gain:1e-4 -n 200000");
    ASSERT_EQ(script.status, 0) << script.err;
    std::ofstream(dir_ / "script.sh") << script.out;
    const std::string cmd = "PATH=" + bin.string() + ":$PATH HEVCTL=" + (bin / "hevctl").string() +
                            " LOG=" + log.string() + " bash " + (dir_ / "script.sh").string() +
                            " > " + (dir_ / "run.log").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir_ / "run.log");
    // The list: every shard file once, in order.
    std::istringstream list(read_file(out / "shards.list"));
    std::size_t i = 0;
    for (std::string line; std::getline(list, line); ++i) {
      ASSERT_EQ(line, (out / "shards" /
                       ("shard-" + std::to_string(i) + "-of-" + std::to_string(kShards) + ".json"))
                          .string());
    }
    EXPECT_EQ(i, kShards);
    std::vector<std::string> merge;
    if (engine == "parallel") {
      const std::vector<std::string> p = recorded_args(log / "parallel-0");
      EXPECT_LT(argv_bytes(p), 4096U);
      EXPECT_EQ(read_file(log / "parallel-0.stdin"),
                std::to_string(kShards) + "\n");  // a job a shard
      merge = recorded_args(log / "hevctl-0");
    } else {
      // ceil(100,000 / 1,001) = 100 arrays, then the merge.
      std::size_t covered = 0;
      for (int k = 0; k < 100; ++k) {
        const std::vector<std::string> a = recorded_args(log / ("sbatch-" + std::to_string(k)));
        EXPECT_LT(argv_bytes(a), 4096U);
        const auto it = std::find_if(
            a.begin(), a.end(), [](const std::string& x) { return x.starts_with("--array="); });
        ASSERT_NE(it, a.end());
        EXPECT_EQ(
            *it, "--array=0-" + std::to_string(std::min<std::size_t>(1001, kShards - covered) - 1));
        const auto wrap = std::find_if(
            a.begin(), a.end(), [](const std::string& x) { return x.starts_with("--wrap="); });
        ASSERT_NE(wrap, a.end());
        EXPECT_THAT(*wrap, HasSubstr("SLURM_ARRAY_TASK_ID + " + std::to_string(covered) + ")"));
        covered += std::min<std::size_t>(1001, kShards - covered);
      }
      EXPECT_EQ(covered, kShards);
      const std::vector<std::string> m = recorded_args(log / "sbatch-100");
      EXPECT_LT(argv_bytes(m), 4096U);
      EXPECT_FALSE(fs::exists(log / "sbatch-101"));
      const auto wrap = std::find_if(m.begin(), m.end(),
                                     [](const std::string& x) { return x.starts_with("--wrap="); });
      ASSERT_NE(wrap, m.end());
      EXPECT_THAT(*wrap, HasSubstr(" merge --list "));
      const auto dep = std::find_if(m.begin(), m.end(), [](const std::string& x) {
        return x.starts_with("--dependency=afterok:");
      });
      ASSERT_NE(dep, m.end());
      EXPECT_EQ(std::count(dep->begin(), dep->end(), ':'), 100) << *dep;  // every array
      merge = {"merge", "--list", (out / "shards.list").string(), "--out",
               (out / "merged").string()};
    }
    EXPECT_EQ(merge, (std::vector<std::string>{"merge", "--list", (out / "shards.list").string(),
                                               "--out", (out / "merged").string()}));
  }
}

// Issue 28 item 8: merge reads its shards from --from-dir or --list, with the merge of their
// arguments' bytes.
TEST_F(Campaign, MergeReadsADirectoryOrAList) {
  const std::string files = shards(kLti, 3, "s");
  const CommandResult args = run("merge" + files + " --json");
  ASSERT_EQ(args.status, 0) << args.err;
  const CommandResult dir = run("merge --from-dir " + (dir_ / "s").string() + " --json");
  EXPECT_EQ(dir.status, 0) << dir.err;
  EXPECT_EQ(dir.out, args.out);
  std::ofstream list(dir_ / "list");
  std::istringstream in(files);
  for (std::string f; in >> f;) list << f << "\n";
  list.close();
  const CommandResult l = run("merge --list " + (dir_ / "list").string() + " --json");
  EXPECT_EQ(l.status, 0) << l.err;
  EXPECT_EQ(l.out, args.out);
  const CommandResult none = run("merge --from-dir " + dir_.string());
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("no shard-I-of-N.json files"));
}

}  // namespace
