// SPDX-License-Identifier: GPL-3.0-or-later
// A full disk is not bad input (issue 28 item 11): a command whose --out cannot be stored exits
// 1 with one line naming the file ("hevctl: I/O failure: cannot write 'FILE': ..."), and leaves
// --out as it was: absent if the run created it, with its previous files (and only those) if
// it existed. Two ways to fill the disk: a file-size limit (RLIMIT_FSIZE through prlimit(1),
// SIGXFSZ ignored, so write(2) fails with EFBIG), which needs no privileges and runs
// everywhere; and, as root (CI), a real 64 KiB tmpfs (ENOSPC), the reproducer.
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace hevctl::cli {
namespace {

namespace fs = std::filesystem;
using test_support::read_file;
using testing::CommandResult;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The file-size limit of most cases below (the sizes of the files each command writes, measured
// with these commands, are beside them).
constexpr int kLimitBytes = 4096;

// `hevctl args` with stderr captured, run by /bin/sh after `prefix` (e.g. a prlimit).
CommandResult run_with(const std::string& prefix, const std::string& args) {
  return testing::run(args, prefix);
}

// With the .h (1.6 kB) and the .c (4.7 kB) of codegen's C_hinf inside the limit, and its
// _vectors.csv (87 kB) beyond it.
CommandResult run_codegen_limited(const std::string& out) {
  return run_with("trap '' XFSZ; exec prlimit --fsize=20000",
                  "codegen --controller paper:C_hinf --sample-period 0.01 --out " + out);
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class FullDisk : public ::testing::Test {
 protected:
  hevctl::test_support::ScratchDir scratch_{"full_disk"};
  const fs::path root_ = scratch_.path();
};

// The codegen: .h (1.6 kB) and .c (4.7 kB) fit, _vectors.csv (87 kB) does not. Before:
// exit 2 ("bad input"), the .h and .c left without their vectors.
TEST_F(FullDisk, CodegenLeavesNoOutputAndExitsOneNamingTheFile) {
  const fs::path out = root_ / "new" / "o";
  const CommandResult r = run_codegen_limited(out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "hevctl: I/O failure: cannot write '" +
                       (out / "hevctl_controller_vectors.csv").string() + "': File too large\n");
  EXPECT_FALSE(fs::exists(root_ / "new"));  // the topmost directory the run created
}

// An --out that existed keeps what it had, including a file of the same name as one the run
// writes, and gets nothing of the run.
TEST_F(FullDisk, AnExistingDirectoryKeepsItsFilesAndTheirContents) {
  const fs::path out = root_ / "existing";
  fs::create_directories(out);
  std::ofstream(out / "hevctl_controller.h") << "/* the user's own */\n";
  std::ofstream(out / "notes.txt") << "user data\n";
  const CommandResult r = run_codegen_limited(out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"hevctl_controller.h", "notes.txt"}));
  EXPECT_EQ(read_file(out / "hevctl_controller.h"), "/* the user's own */\n");
}

// The lines of `err` that start with "hevctl: " (the error lines; progress lines are apart).
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("hevctl: ")) out.push_back(line);
  }
  return out;
}

// Every command that writes --out: exit 1, the one I/O line, --out absent. (The figures are
// skipped: gnuplot is not what is tested here.) Each limit lets some of the command's files be
// written and not the last ones, or none: the file sizes are in the comments.
TEST_F(FullDisk, EveryCommandWithOutRollsBackAndExitsOne) {
  // Shards for merge, written without the limit.
  const fs::path shards = root_ / "shards";
  for (const char* shard : {"0/2", "1/2"}) {
    const CommandResult s = testing::run("montecarlo --controller gain:1e-4 -n 200 --shard " +
                                         std::string(shard) + " --out " + shards.string());
    ASSERT_EQ(s.status, 0) << s.err;
  }
  struct Case {
    std::string command;
    int limit_bytes;
  };
  const std::vector<Case> cases = {
      // metrics.json 2.8 kB, timings.json 0.1 kB, trajectory.csv 263 kB
      {"simulate --no-figures", kLimitBytes},
      // bode.csv 39 kB, step.csv 2.5 MB
      {"analyze --plant paper:G_N --controller gain:1e-4 --no-figures", kLimitBytes},
      // controller.json 4.9 kB, iterations.csv 0.5 kB
      {"hinf --no-figures", kLimitBytes},
      // controller.json 7.0 kB
      {"reduce --order 4 --no-figures", kLimitBytes},
      // kharitonov.json 3.0 kB
      {"kharitonov --case paper:2 --no-figures", 2048},
      // samples.csv 103 kB
      {"montecarlo --controller gain:1e-4 -n 200 --no-figures", kLimitBytes},
      // shard-0-of-2.json 92 kB
      {"montecarlo --controller gain:1e-4 -n 200 --shard 0/2", kLimitBytes},
      // samples.csv 103 kB
      {"merge --from-dir " + shards.string() + " --no-figures", kLimitBytes},
      // .h 1.6 kB, .c 4.7 kB, _vectors.csv 87 kB
      {"codegen --controller paper:C_hinf --sample-period 0.01", 20000},
      // results.json 2.7 kB, report.md 2.9 kB, tables/table7.csv 1.0 kB, report.html 10.8 kB
      {"reproduce --only table7.P.nominal --no-figures", kLimitBytes},
  };
  int k = 0;
  for (const Case& c : cases) {
    const fs::path out = root_ / ("out" + std::to_string(k++));
    const CommandResult r =
        run_with("trap '' XFSZ; exec prlimit --fsize=" + std::to_string(c.limit_bytes),
                 c.command + " --out " + out.string());
    EXPECT_EQ(r.status, 1) << c.command << ": " << r.err;
    const std::vector<std::string> errors = error_lines(r.err);
    ASSERT_EQ(errors.size(), 1U) << c.command << ": " << r.err;
    EXPECT_THAT(errors[0], StartsWith("hevctl: I/O failure: cannot write '" + out.string()))
        << c.command;
    EXPECT_THAT(errors[0], HasSubstr("': File too large")) << c.command;
    EXPECT_FALSE(fs::exists(out)) << c.command;
  }
}

// gnuplot does not check its writes: past the limit (or on a full disk) it leaves truncated
// images and exits 0, and hevctl took them. Now an incomplete image is an I/O failure naming
// the figure when the disk is what failed (report::throw_if_no_room), and the data files
// written before are gone too. kharitonov.json (3.0 kB), the gnuplot script and the figure's
// CSV (2.0 kB) fit in 8 kB, fig-value-sets.png (97 kB) and .svg (103 kB) do not.
TEST_F(FullDisk, AFigureGnuplotCouldNotWriteIsAnIoFailureNamingIt) {
  const fs::path out = root_ / "k";
  const CommandResult r = run_with("trap '' XFSZ; exec prlimit --fsize=8192",
                                   "kharitonov --case paper:2 --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  const std::vector<std::string> errors = error_lines(r.err);
  ASSERT_EQ(errors.size(), 1U) << r.err;
  EXPECT_THAT(errors[0], StartsWith("hevctl: I/O failure: cannot write '" +
                                    (out / "fig-value-sets.").string()));
  EXPECT_THAT(errors[0], HasSubstr("': File too large"));
  EXPECT_FALSE(fs::exists(out));
}

// The reproducer on a real full file system: a 64 KiB tmpfs, mounted for this test
// only; root only (CI runs as root), skipped elsewhere.
TEST_F(FullDisk, ATinyTmpfsIsNoSpaceLeftAndLeavesItEmpty) {
  const fs::path mnt = root_ / "mnt";
  fs::create_directories(mnt);
  if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0) {
    GTEST_SKIP() << "mounting a tmpfs needs root";
  }
  struct Unmount {
    fs::path path;
    ~Unmount() { ::umount(path.c_str()); }
  } const unmount{mnt};
  const CommandResult c = testing::run(
      "codegen --controller paper:C_hinf --sample-period 0.01 --out " + (mnt / "o").string());
  EXPECT_EQ(c.status, 1) << c.err;
  EXPECT_EQ(c.err, "hevctl: I/O failure: cannot write '" +
                       (mnt / "o" / "hevctl_controller_vectors.csv").string() +
                       "': No space left on device\n");
  EXPECT_TRUE(names_in(mnt).empty());
  // simulate with its figures: gnuplot's script (the data inline) is what does not fit; the
  // line names the figure, not the staging directory's script.
  const CommandResult sim = testing::run("simulate --t-final 20 --out " + (mnt / "s").string());
  EXPECT_EQ(sim.status, 1) << sim.err;
  EXPECT_THAT(sim.err,
              StartsWith("hevctl: I/O failure: cannot write '" + (mnt / "s" / "fig-").string()));
  EXPECT_THAT(sim.err, HasSubstr("No space left on device"));
  EXPECT_TRUE(names_in(mnt).empty());
  // merge of 2000 samples (samples.csv about 1 MB): before, an empty merged/ was left.
  const fs::path shards = root_ / "shards";
  for (const char* shard : {"0/2", "1/2"}) {
    const CommandResult s = testing::run("montecarlo --controller gain:1e-4 -n 2000 --shard " +
                                         std::string(shard) + " --out " + shards.string());
    ASSERT_EQ(s.status, 0) << s.err;
  }
  // With its figures (gnuplot's images truncated on the full tmpfs) and without.
  for (const char* figures : {"", " --no-figures"}) {
    const CommandResult m = testing::run("merge --from-dir " + shards.string() + figures +
                                         " --out " + (mnt / "merged").string());
    EXPECT_EQ(m.status, 1) << figures << ": " << m.err;
    EXPECT_THAT(m.err,
                StartsWith("hevctl: I/O failure: cannot write '" + (mnt / "merged").string()));
    EXPECT_THAT(m.err, HasSubstr("No space left on device"));
    EXPECT_TRUE(names_in(mnt).empty()) << figures;
  }
}

// The other side of the rule: a command that wrote its outputs whole and then reports a
// numerical outcome (exit 1) keeps them -- an unstable loop's analysis is complete, and so is
// the Kharitonov verdict "not robustly stable" (cli/main.cc, report::outputs_intact). Only bad
// input, a bug or a failed write discard them.
TEST_F(FullDisk, ANumericalOutcomeAfterWholeOutputsKeepsThem) {
  const fs::path a = root_ / "a";
  const CommandResult r = testing::run(
      "analyze --plant paper:G_N --controller gain:1e-2 --no-figures --out " + a.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("hevctl: numerical failure: the closed loop is unstable"));
  EXPECT_EQ(names_in(a), (std::vector<std::string>{"bode.csv", "step.csv"}));
  const fs::path k = root_ / "k";
  const CommandResult q =
      testing::run("kharitonov --case paper:1 --no-figures --out " + k.string());
  EXPECT_EQ(q.status, 1) << q.err;
  EXPECT_EQ(names_in(k), std::vector<std::string>{"kharitonov.json"});
}

}  // namespace
}  // namespace hevctl::cli
