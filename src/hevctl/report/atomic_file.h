// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hevctl::report {

/// Thrown when an output directory or file cannot be created or written (bad --out).
class OutputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Creates `dir` (and parents) if needed and checks that it is a writable directory.
/// Throws OutputError naming the path and the reason.
void prepare_output_directory(const std::filesystem::path& dir);

/// Writes `contents` to `path` atomically: a temporary file in the same directory, flushed
/// and closed, then renamed over `path`. On any failure the temporary is removed, `path` is
/// untouched, and OutputError is thrown.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// The ledger of what this process wrote under its output directories, so that an interrupted
/// command leaves each --out either absent or complete (install_interrupt_cleanup).
/// prepare_output_directory records the directories it created, write_file_atomic and
/// record_output_file the files written into directories that existed before, and
/// TemporaryOutput the temporaries in flight. Thread-safe.
void record_output_file(const std::filesystem::path& path);

/// A temporary file or directory under an output directory, removed by an interrupt cleanup
/// while it is alive (the owner still removes it itself on the normal path).
class TemporaryOutput {
 public:
  explicit TemporaryOutput(const std::filesystem::path& path);
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

 private:
  std::filesystem::path path_;
};

/// The command finished: its outputs are complete and an interrupt from now on removes
/// nothing.
void outputs_complete();

/// Removes every output this process started and did not complete: the directories it created
/// (recursively), the files it wrote into directories that existed before, the temporaries.
/// Waits for a write or FileBatch commit in flight to finish first (all-or-nothing), and
/// blocks any later write. Returns the number of paths removed.
std::size_t discard_incomplete_outputs();

/// Blocks SIGINT and SIGTERM in the calling thread (call it first in main, before any thread
/// exists: threads inherit the mask) and starts a thread that waits for them; on either it runs
/// discard_incomplete_outputs(), prints one line "hevctl: interrupted by SIGINT; ..." on
/// stderr and exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
void install_interrupt_cleanup();

/// A batch of files written only once every one of them has been rendered: call add() for
/// each, then commit(), which writes them atomically one by one (each file is whole or absent).
class FileBatch {
 public:
  void add(std::filesystem::path path, std::string contents);
  void commit() const;
  const std::vector<std::filesystem::path>& paths() const { return paths_; }

 private:
  std::vector<std::filesystem::path> paths_;
  std::vector<std::string> contents_;
};

}  // namespace hevctl::report
