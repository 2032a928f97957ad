// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/atomic_file.h"

#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

namespace hevctl::report {
namespace {

using test_support::read_file;

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test_support::fresh_path("atomic_" + name); }

TEST(AtomicFile, WritesWholeFileAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("write");
  prepare_output_directory(dir / "nested");
  write_file_atomic(dir / "nested" / "a.csv", "t,y\n0,1\n");
  EXPECT_EQ(read_file(dir / "nested" / "a.csv"), "t,y\n0,1\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "nested")) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, OverwritesExistingFile) {
  const fs::path dir = fresh_dir("overwrite");
  prepare_output_directory(dir);
  write_file_atomic(dir / "a.txt", "old");
  write_file_atomic(dir / "a.txt", "new contents");
  EXPECT_EQ(read_file(dir / "a.txt"), "new contents");
  fs::remove_all(dir);
}

TEST(AtomicFile, RejectsAFileWhereADirectoryIsExpected) {
  const fs::path dir = fresh_dir("notdir");
  prepare_output_directory(dir);
  write_file_atomic(dir / "plain", "x");
  EXPECT_THROW(prepare_output_directory(dir / "plain"), OutputError);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryThrowsAndWritesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can write anywhere";
  const fs::path dir = fresh_dir("ro");
  prepare_output_directory(dir);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(write_file_atomic(dir / "a.txt", "x"), OutputError);
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  fs::remove_all(dir);
}

TEST(AtomicFile, MissingParentDirectoryThrows) {
  const fs::path dir = fresh_dir("missing");
  EXPECT_THROW(write_file_atomic(dir / "no" / "a.txt", "x"), OutputError);
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Issue 28 item 11: a batch is all or nothing. The second file cannot be written (its
// directory does not exist): the first, whose write succeeded, is not in place either, and no
// temporary is left. Before, the files were written one by one and the first stayed.
TEST(FileBatch, AFileThatCannotBeWrittenLeavesNoneOfTheBatch) {
  const fs::path dir = fresh_dir("batch");
  prepare_output_directory(dir);
  FileBatch batch;
  batch.add(dir / "a.txt", "first\n");
  batch.add(dir / "missing" / "b.txt", "second\n");
  EXPECT_THROW(batch.commit(), OutputError);
  EXPECT_TRUE(names_in(dir).empty());
  fs::remove_all(dir);
}

// A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored: write(2) fails with EFBIG) stands for a
// full disk (ENOSPC) without root: the system failed to store the output, which is not bad
// input, so OutputIoError (exit 1 in the CLI), naming the file; nothing of the batch is left.
// In a forked child: 0 if the batch fails with OutputIoError naming big.csv, 1 or 2 if not.
int commit_past_a_file_size_limit(const fs::path& dir) {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{100, 100};
  ::setrlimit(RLIMIT_FSIZE, &limit);
  FileBatch batch;
  batch.add(dir / "small.h", "int x;\n");
  batch.add(dir / "big.csv", std::string(1000, 'x'));
  batch.add(dir / "after.c", "int y;\n");
  try {
    batch.commit();
  } catch (const OutputIoError& e) {
    return std::string(e.what()) ==
                   "cannot write '" + (dir / "big.csv").string() + "': File too large"
               ? 0
               : 2;
  }
  return 1;
}

TEST(FileBatch, AFullDiskIsAnIoErrorNamingTheFileAndLeavesNothing) {
  const fs::path dir = fresh_dir("efbig");
  prepare_output_directory(dir);
  EXPECT_EXIT(std::_Exit(commit_past_a_file_size_limit(dir)), ::testing::ExitedWithCode(0), "");
  EXPECT_TRUE(names_in(dir).empty());
  fs::remove_all(dir);
}

// The interrupt ledger. discard_incomplete_outputs() keeps the ledger locked for good (the
// process is about to exit), so each case runs it in a forked child (a death test) and checks
// the filesystem the child left.
TEST(OutputLedger, DiscardRemovesCreatedDirectoriesAndNewFilesOnly) {
  const fs::path root = fresh_dir("ledger");
  fs::create_directories(root / "existing");
  std::ofstream(root / "existing" / "keep.txt") << "user data\n";
  EXPECT_EXIT(
      {
        prepare_output_directory(root / "new" / "deep");
        write_file_atomic(root / "new" / "deep" / "a.csv", "1\n");
        prepare_output_directory(root / "existing");
        FileBatch batch;
        batch.add(root / "existing" / "b.json", "{}\n");
        batch.commit();
        const TemporaryOutput staging(root / "existing" / ".staging");
        fs::create_directories(root / "existing" / ".staging");
        std::_Exit(discard_incomplete_outputs() == 3 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_FALSE(fs::exists(root / "new"));  // the topmost directory the run created
  EXPECT_TRUE(fs::exists(root / "existing" / "keep.txt"));
  EXPECT_FALSE(fs::exists(root / "existing" / "b.json"));
  EXPECT_FALSE(fs::exists(root / "existing" / ".staging"));
  fs::remove_all(root);
}

// In the CLI (install_interrupt_cleanup), a file that a failed or interrupted run replaced in a
// directory that existed before gets its previous contents back; a complete run keeps the new
// contents and leaves no link behind.
TEST(OutputLedger, DiscardPutsBackAReplacedFileAndCompletionDropsTheLink) {
  const fs::path root = fresh_dir("ledger_replaced");
  fs::create_directories(root);
  std::ofstream(root / "keep.txt") << "user data\n";
  EXPECT_EXIT(
      {
        install_interrupt_cleanup();
        prepare_output_directory(root);
        write_file_atomic(root / "keep.txt", "this run's\n");
        FileBatch batch;
        batch.add(root / "keep.txt", "this run's, again\n");
        batch.commit();
        discard_incomplete_outputs();
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(read_file(root / "keep.txt"), "user data\n");
  EXPECT_EQ(names_in(root), std::vector<std::string>{"keep.txt"});
  EXPECT_EXIT(
      {
        install_interrupt_cleanup();
        write_file_atomic(root / "keep.txt", "this run's\n");
        outputs_complete();
        std::_Exit(discard_incomplete_outputs() == 0 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(read_file(root / "keep.txt"), "this run's\n");
  EXPECT_EQ(names_in(root), std::vector<std::string>{"keep.txt"});
  fs::remove_all(root);
}

TEST(OutputLedger, CompleteOutputsAreKept) {
  const fs::path root = fresh_dir("ledger_complete");
  EXPECT_EXIT(
      {
        prepare_output_directory(root / "out");
        write_file_atomic(root / "out" / "a.csv", "1\n");
        outputs_complete();
        std::_Exit(discard_incomplete_outputs() == 0 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_TRUE(fs::exists(root / "out" / "a.csv"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace hevctl::report
