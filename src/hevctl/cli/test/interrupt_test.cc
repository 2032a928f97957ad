// SPDX-License-Identifier: GPL-3.0-or-later
// SIGINT or SIGTERM during a long run leaves no half-written output: --out is either absent or
// complete (report::install_interrupt_cleanup). Each case starts the real binary on a run that
// takes far longer than a second, signals it after one second, and checks the exit status
// (128 + the signal), the one stderr line, and what is left on disk.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

namespace {

namespace fs = std::filesystem;

struct Interrupted {
  int exit_code = -1;
  std::string err;
  std::string maps;  // the child's /proc/PID/maps just before the signal: the libraries it loaded
};

// Runs `hevctl args...` with stderr to a file and `env` added to the environment, sends
// `signal` after `delay`, waits.
Interrupted run_and_signal(const std::vector<std::string>& args, int signal,
                           std::chrono::milliseconds delay, const fs::path& err_file,
                           const std::vector<std::string>& env = {}) {
  std::vector<std::string> storage = {HEVCTL_BINARY};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> env_storage = env;
  for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  Interrupted out;
  if (rc != 0) return out;
  std::this_thread::sleep_for(delay);
  {
    std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
    std::stringstream text;
    text << maps.rdbuf();
    out.maps = text.str();
  }
  ::kill(pid, signal);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  out.err = text.str();
  return out;
}

class InterruptTest : public ::testing::Test {
 protected:
  hevctl::test_support::ScratchDir scratch_{"interrupt"};
  const fs::path root_ = scratch_.path();
};

TEST_F(InterruptTest, SigintDuringAMillionSampleMonteCarloLeavesNoOutput) {
  const fs::path out = root_ / "new" / "out";
  const Interrupted r = run_and_signal(
      {"montecarlo", "--controller", "gain:1e-4", "-n", "1000000", "--out", out.string()}, SIGINT,
      std::chrono::seconds(1), root_ / "stderr.txt");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("interrupted by SIGINT"));
  // The directory the run created (root/new, the topmost one) is gone.
  EXPECT_FALSE(fs::exists(root_ / "new"));
}

TEST_F(InterruptTest, SigtermDuringReproduceFullLeavesNoOutput) {
  const fs::path out = root_ / "report";
  const Interrupted r = run_and_signal({"reproduce", "--full", "--out", out.string()}, SIGTERM,
                                       std::chrono::seconds(1), root_ / "stderr.txt");
  EXPECT_EQ(r.exit_code, 143) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("terminated by SIGTERM"));
  EXPECT_FALSE(fs::exists(out));
}

// Issue 28 item 9: a library may start threads before main (OpenBLAS's pthread build does, from
// its ELF constructor, with SIGINT and SIGTERM unblocked), and the kernel may give the signal to
// one of them. With the cleanup a sigwait thread (the signals blocked in main only), such a
// thread took the default action: exit 143, no line, o/ left behind. The preloaded library
// (early_thread_preload.cc) is such a thread, whatever BLAS the machine has.
TEST_F(InterruptTest, AThreadStartedBeforeMainDoesNotEscapeTheCleanup) {
  const fs::path out = root_ / "o";
  const Interrupted r = run_and_signal(
      {"simulate", "--profile", "cycle:wltc3b", "--t-final", "50000", "--out", out.string()},
      SIGTERM, std::chrono::seconds(1), root_ / "stderr.txt",
      {std::string("LD_PRELOAD=") + HEVCTL_EARLY_THREAD_PRELOAD});
  EXPECT_THAT(r.maps, ::testing::HasSubstr("early_thread_preload")) << "not preloaded";
  EXPECT_EQ(r.exit_code, 143) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("terminated by SIGTERM"));
  EXPECT_FALSE(fs::exists(out));
}

// The reproducer (there 5000 s of cycle and the signal after 0.5 s; here a run of about
// 12 s, signalled after 1 s as in the other cases, so that a slower start under ASan or load
// still has the handler installed), with OpenBLAS (Debian libopenblas0-pthread, installed by
// tools/setup-deps.sh) selected for this run only through LD_LIBRARY_PATH, as .ci/run's
// openblas stage selects it for the whole suite; skipped where OpenBLAS is not installed.
TEST_F(InterruptTest, SigintAndSigtermUnderOpenBlasLeaveNoOutput) {
  const fs::path dir = "/usr/lib/x86_64-linux-gnu/openblas-pthread";
  if (!fs::exists(dir / "libblas.so.3")) GTEST_SKIP() << dir << ": OpenBLAS is not installed";
  for (const int signal : {SIGINT, SIGTERM}) {
    const fs::path out = root_ / ("o" + std::to_string(signal));
    const Interrupted r = run_and_signal(
        {"simulate", "--profile", "cycle:wltc3b", "--t-final", "50000", "--out", out.string()},
        signal, std::chrono::seconds(1), root_ / "stderr.txt", {"LD_LIBRARY_PATH=" + dir.string()});
    // OpenBLAS really is the BLAS of this run (hevctl's and libslicot's calls alike: one
    // libblas.so.3 is loaded, OpenBLAS's), and its threads are there before main.
    EXPECT_THAT(r.maps, ::testing::HasSubstr("libopenblas")) << "OpenBLAS not loaded";
    EXPECT_THAT(r.maps, ::testing::Not(::testing::HasSubstr("/blas/libblas.so")));
    EXPECT_EQ(r.exit_code, 128 + signal) << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr(signal == SIGINT ? "interrupted by SIGINT"
                                                             : "terminated by SIGTERM"));
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(InterruptTest, AnExistingDirectoryKeepsItsFilesAndGetsNoneOfTheRun) {
  // --out names a directory that existed: it stays, with what it had, and nothing new.
  const fs::path out = root_ / "existing";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "user data\n";
  const Interrupted r = run_and_signal({"montecarlo", "--controller", "paper:C_hinf", "--mode",
                                        "nonlinear", "-n", "1000000", "--out", out.string()},
                                       SIGINT, std::chrono::seconds(1), root_ / "stderr.txt");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(out)) names.push_back(entry.path().filename());
  EXPECT_THAT(names, ::testing::ElementsAre("keep.txt"));
}

}  // namespace
