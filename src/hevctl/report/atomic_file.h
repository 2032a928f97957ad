// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hevctl::report {

/// Thrown when an output directory or file cannot be created or written because of the path
/// itself (bad --out: not a directory, no permission, a read-only file system, a missing
/// parent): bad input, exit 2.
class OutputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Thrown when the system fails to store what was computed (ENOSPC, EDQUOT, EIO, EFBIG, ...:
/// any errno that OutputError does not take): not the user's input, exit 1. The message names
/// the file, as OutputError's does.
class OutputIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creates `dir` (and parents) if needed and checks that it is a writable directory.
/// Throws OutputError naming the path and the reason.
void prepare_output_directory(const std::filesystem::path& dir);

/// Writes `contents` to `path` atomically: a temporary file in the same directory, flushed
/// and closed, then renamed over `path`. On any failure the temporary is removed, `path` is
/// untouched, and OutputError (a bad destination) or OutputIoError (a full disk, an I/O error)
/// naming `path` is thrown.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// The ledger of what this process wrote under its output directories, so that an interrupted
/// command leaves no half-written output (install_interrupt_cleanup): a --out it created is
/// absent, and one that existed keeps its other files but none this run wrote.
/// prepare_output_directory records the directories it created, write_file_atomic and
/// record_output_file the files written into directories that existed before, and
/// TemporaryOutput the temporaries in flight. In a process that installed the interrupt cleanup
/// (the CLI), a file replaced in a directory that existed before is kept as a hidden hard link
/// (".NAME.old<random>") until outputs_complete(), and a discard puts it back. Thread-safe.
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
/// nothing (the replaced files' links are removed).
void outputs_complete();

/// Records that an output of this run could not be made whole (a figure gnuplot failed to
/// write; the write functions here record their own failures).
void record_output_failure();

/// Whether what this run wrote since the start (or the last outputs_complete()) is whole: at
/// least one file was put in place and no write or figure failed. The CLI keeps such outputs
/// when the command then ends with a numerical failure (an unstable loop's analysis, a run that
/// stopped early: written, then reported with exit 1), and discards them after any other error.
bool outputs_intact();

/// Removes every output this process started and did not complete: the directories it created
/// (recursively), the files it wrote into directories that existed before (putting back the
/// ones they replaced), the temporaries. Waits for a write or FileBatch commit in flight to
/// finish first (all-or-nothing), and keeps the ledger locked for good, so that no other thread
/// writes after it: it is for the interrupt thread and the CLI's error path, just before the
/// process exits. Returns the number of paths removed.
std::size_t discard_incomplete_outputs();

/// Installs a process-wide handler for SIGINT and SIGTERM that works in whichever thread the
/// kernel gives the signal to, including threads that libraries started before main (OpenBLAS):
/// the handler writes the signal's number to a self-pipe, and a watcher thread started here
/// runs discard_incomplete_outputs(), prints one line "hevctl: interrupted by SIGINT; ..." on
/// stderr and exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM). Call it
/// first in main: the calling thread blocks both signals, so the threads it starts (which
/// inherit the mask) never see EINTR from them. A signal ignored at start stays ignored.
void install_interrupt_cleanup();

/// Renames `from` (a temporary under an output directory) to `to` and records `to` in the
/// ledger, as one step for an interrupt. Throws OutputError naming `to` on failure.
void rename_into_output(const std::filesystem::path& from, const std::filesystem::path& to);

/// Creates a temporary directory under `dir` (mkdtemp) and registers it in `guard` in the same
/// step, so that an interrupt in between cannot leave it behind; returns its path.
std::filesystem::path make_temporary_directory(const std::filesystem::path& dir,
                                               std::optional<TemporaryOutput>& guard);

/// For a program that failed to write `file` into `dir` (gnuplot, which only says it wrote
/// nothing): throws OutputIoError "cannot write 'FILE': <reason>" if a probe of `bytes` bytes
/// cannot be written into `dir` either for a reason that is not the path's (ENOSPC, EDQUOT,
/// EIO, EFBIG, ...), and returns otherwise (the probe is removed).
void throw_if_no_room(const std::filesystem::path& dir, const std::filesystem::path& file,
                      std::size_t bytes = 65536);

/// A batch of files written only once every one of them has been rendered: call add() for
/// each, then commit(), which writes every file to its temporary first and renames them into
/// place only when all are written, so that a full disk (or any write failure) leaves none of
/// the batch: it throws OutputError/OutputIoError naming the file that failed.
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
