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

namespace {

namespace fs = std::filesystem;

struct Interrupted {
  int exit_code = -1;
  std::string err;
};

// Runs `hevctl args...` with stderr to a file, sends `signal` after `delay`, waits.
Interrupted run_and_signal(const std::vector<std::string>& args, int signal,
                           std::chrono::milliseconds delay, const fs::path& err_file) {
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
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  Interrupted out;
  if (rc != 0) return out;
  std::this_thread::sleep_for(delay);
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
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("hevctl_interrupt_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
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
