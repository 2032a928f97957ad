// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/atomic_file.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>
#include <set>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace hevctl::report {

namespace fs = std::filesystem;

namespace {

// What the process wrote and has not declared complete. A recursive mutex: a FileBatch commit
// holds it across its writes, each of which takes it again.
struct Ledger {
  std::recursive_mutex mutex;
  std::vector<fs::path> created_directories;  // the topmost directory each call created
  std::set<fs::path> created_set;
  std::vector<fs::path> files;  // written into directories that existed before
  std::multiset<fs::path> temporaries;
  // (a hard link to the file's previous contents, the file) for each file this run replaced in a
  // directory that existed before: a discard puts the previous contents back.
  // Only in a process that discards its outputs on failure (install_interrupt_cleanup: the CLI);
  // elsewhere (the Python module, the tests) nothing would ever remove the links.
  std::vector<std::pair<fs::path, fs::path>> replaced;
  bool keep_replaced = false;
  std::size_t published = 0;  // files put in place since the last outputs_complete()
  bool failed = false;        // a write or a figure failed since then
};

Ledger& ledger() {
  static Ledger* l = new Ledger();  // never destroyed: the interrupt thread may use it at exit
  return *l;
}

bool inside_created_directory(const Ledger& l, const fs::path& path) {
  for (fs::path p = path.parent_path(); !p.empty() && p != p.parent_path(); p = p.parent_path()) {
    if (l.created_set.contains(p)) return true;
  }
  return false;
}

// "." + the file's name + `tag` + a random number, beside `path`.
fs::path hidden_sibling(const fs::path& path, const char* tag) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::random_device rd;
  return dir / ("." + path.filename().string() + tag + std::to_string(rd()));
}

// Whether `error` (an errno) says the destination itself is wrong -- a path that is not a
// writable directory: bad input, exit 2. Everything else (ENOSPC, EDQUOT, EIO, EFBIG, ENOMEM,
// EMFILE, ...) is the system failing to store what the command computed: exit 1
// (OutputIoError), not the user's input.
bool is_bad_destination(int error) {
  switch (error) {
    case EACCES:
    case EPERM:
    case EROFS:
    case ENOENT:
    case ENOTDIR:
    case EISDIR:
    case ENAMETOOLONG:
    case ELOOP:
    case EEXIST:
    case EXDEV:
      return true;
    default:
      return false;
  }
}

// Throws OutputError for a bad destination, OutputIoError otherwise, and records the failure.
[[noreturn]] void throw_output_failure(const std::string& what, int error) {
  record_output_failure();
  if (is_bad_destination(error)) throw OutputError(what);
  throw OutputIoError(what);
}

[[noreturn]] void throw_cannot_write(const fs::path& path, int error) {
  throw_output_failure("cannot write '" + path.string() + "': " + std::strerror(error), error);
}

}  // namespace

void record_output_file(const fs::path& path) {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  const fs::path absolute = fs::absolute(path).lexically_normal();
  if (!inside_created_directory(l, absolute)) l.files.push_back(absolute);
}

TemporaryOutput::TemporaryOutput(const fs::path& path)
    : path_(fs::absolute(path).lexically_normal()) {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  l.temporaries.insert(path_);
}

TemporaryOutput::~TemporaryOutput() {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  const auto it = l.temporaries.find(path_);
  if (it != l.temporaries.end()) l.temporaries.erase(it);
}

void outputs_complete() {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  for (const auto& [backup, file] : l.replaced) ::unlink(backup.c_str());
  l.created_directories.clear();
  l.created_set.clear();
  l.files.clear();
  l.temporaries.clear();
  l.replaced.clear();
  l.published = 0;
  l.failed = false;
}

void record_output_failure() {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  l.failed = true;
}

bool outputs_intact() {
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  return l.published > 0 && !l.failed;
}

std::size_t discard_incomplete_outputs() {
  Ledger& l = ledger();
  // Taken and never released: a write in flight finishes first, none starts after.
  l.mutex.lock();
  std::size_t removed = 0;
  std::error_code ec;
  for (const fs::path& p : l.temporaries) removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
  for (const fs::path& p : l.files) removed += fs::remove(p, ec) ? 1 : 0;
  // Latest first: a file replaced twice gets its contents from before the run.
  for (auto it = l.replaced.rbegin(); it != l.replaced.rend(); ++it)
    fs::rename(it->first, it->second, ec);
  for (auto it = l.created_directories.rbegin(); it != l.created_directories.rend(); ++it)
    removed += fs::remove_all(*it, ec) > 0 ? 1 : 0;
  return removed;
}

namespace {

// The self-pipe of the interrupt cleanup: the handler writes the signal's number to it, the
// watcher thread reads it. -1 until install_interrupt_cleanup has made it.
int g_interrupt_pipe[2] = {-1, -1};

// Async-signal-safe (write(2) only, errno kept): it may run in any thread of the process.
extern "C" void on_interrupt(int signal) {
  const int saved = errno;
  const auto byte = static_cast<unsigned char>(signal);
  const ssize_t ignored = ::write(g_interrupt_pipe[1], &byte, 1);
  static_cast<void>(ignored);
  errno = saved;
}

[[noreturn]] void clean_up_and_exit(int signal) {
  discard_incomplete_outputs();
  const char* text = signal == SIGINT ? "hevctl: interrupted by SIGINT; the incomplete "
                                        "output was removed\n"
                                      : "hevctl: terminated by SIGTERM; the incomplete "
                                        "output was removed\n";
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  static_cast<void>(ignored);
  ::_exit(128 + signal);
}

}  // namespace

void install_interrupt_cleanup() {
  // Which thread the kernel hands a process-directed signal to is not ours to choose: any thread
  // that does not block it, and libraries start threads before main (OpenBLAS's pthread build
  // starts its worker pool from its ELF constructor, with the default mask). A sigwait thread
  // alone therefore misses the signals such a thread takes (their default action kills the
  // process with no cleanup). So the signals get a process-wide handler, which works in
  // whichever thread runs it: it only writes the signal's number to a self-pipe, and the watcher
  // thread, blocked in read(2) on the pipe, does the cleanup. The threads hevctl starts inherit
  // main's mask, which blocks the signals, so their system calls are never interrupted (EINTR)
  // by it; the watcher unblocks them, so that one thread at least always takes them. A signal
  // that was ignored when hevctl started (nohup, a background job of a non-interactive shell)
  // stays ignored, as the convention is.
  {
    Ledger& l = ledger();
    const std::lock_guard<std::recursive_mutex> lock(l.mutex);
    l.keep_replaced = true;
  }
  const std::array<int, 2> signals = {SIGINT, SIGTERM};
  sigset_t set;
  sigemptyset(&set);
  for (const int s : signals) sigaddset(&set, s);
  if (::pipe2(g_interrupt_pipe, O_CLOEXEC) != 0) return;  // then the default actions stay
  const int flags = ::fcntl(g_interrupt_pipe[1], F_GETFL);
  ::fcntl(g_interrupt_pipe[1], F_SETFL, flags | O_NONBLOCK);  // the handler never blocks
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  try {
    std::thread([set] {
      pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
      unsigned char byte = 0;
      for (;;) {
        const ssize_t n = ::read(g_interrupt_pipe[0], &byte, 1);
        if (n == 1) clean_up_and_exit(byte);
        if (n < 0 && errno == EINTR) continue;
        return;  // the pipe failed: no cleanup, and the handler's bytes go nowhere
      }
    }).detach();
  } catch (const std::system_error&) {
    // No thread to do the cleanup: the signals keep their default action.
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    return;
  }
  for (const int s : signals) {
    struct sigaction previous {};
    if (::sigaction(s, nullptr, &previous) != 0 || previous.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    action.sa_mask = set;
    action.sa_flags = SA_RESTART;
    ::sigaction(s, &action, nullptr);
  }
}

void prepare_output_directory(const fs::path& dir) {
  std::error_code ec;
  if (dir.empty()) throw OutputError("output directory: empty path");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw OutputError("output directory '" + dir.string() + "' exists and is not a directory");
  }
  // Each missing level is created here, top-down, under the ledger's lock; the first one that
  // this call creates (create_directory returns true) is recorded, so that a directory someone
  // else made in the meantime is never taken for this run's.
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  const fs::path absolute = fs::absolute(dir).lexically_normal();
  std::vector<fs::path> levels;
  for (fs::path p = absolute; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    levels.push_back(p);
    if (p == p.parent_path()) break;
  }
  bool recorded = false;
  for (auto it = levels.rbegin(); it != levels.rend(); ++it) {
    const bool created = fs::create_directory(*it, ec);
    if (ec) {
      throw_output_failure("cannot create output directory '" + dir.string() + "': " + ec.message(),
                           ec.value());
    }
    if (created && !recorded && !l.created_set.contains(*it) && !inside_created_directory(l, *it)) {
      l.created_directories.push_back(*it);
      l.created_set.insert(*it);
      recorded = true;
    }
  }
  if (!fs::is_directory(absolute, ec)) {
    throw OutputError("cannot create output directory '" + dir.string() + "'");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw OutputError("output directory '" + dir.string() +
                      "' is not writable: " + std::strerror(errno));
  }
}

namespace {

// Drops `path` (absolute, normalized) from the ledger's temporaries, if there.
void forget_temporary(Ledger& l, const fs::path& path) {
  const auto it = l.temporaries.find(fs::absolute(path).lexically_normal());
  if (it != l.temporaries.end()) l.temporaries.erase(it);
}

// Writes all of `bytes` to `fd` (again after a short write or EINTR), flushes it to the device
// (fsync) and closes it, whatever the write and fsync said; returns the first errno of the
// three, 0 when all succeeded.
int write_sync_close(int fd, std::string_view bytes) {
  int error = 0;
  std::size_t written = 0;
  while (written < bytes.size() && error == 0) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n >= 0) {
      written += static_cast<std::size_t>(n);
    } else if (errno != EINTR) {
      error = errno;
    }
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

// Writes `contents` to a new temporary beside `path`, flushed to the device (fsync) and closed,
// and records it in the ledger; returns its name. On failure the temporary is gone and
// OutputError/OutputIoError names `path`. The caller holds the ledger's lock.
fs::path write_temporary(const fs::path& path, std::string_view contents) {
  Ledger& l = ledger();
  fs::path tmp = hidden_sibling(path, ".tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw_cannot_write(path, errno);
  l.temporaries.insert(fs::absolute(tmp).lexically_normal());
  const int error = write_sync_close(fd, contents);
  if (error != 0) {
    ::unlink(tmp.c_str());
    forget_temporary(l, tmp);
    throw_cannot_write(path, error);
  }
  return tmp;
}

// Renames the temporary `tmp` (from write_temporary, or any temporary under an output
// directory) to `path` and records `path` in the ledger; a file `path` replaces in a directory
// that existed before is kept as a hard link until the outputs are complete, so that a discard
// can put it back. The caller holds the ledger's lock. Throws naming `path`; `tmp` is then
// left to the caller.
void publish(const fs::path& tmp, const fs::path& path) {
  Ledger& l = ledger();
  const fs::path absolute = fs::absolute(path).lexically_normal();
  std::optional<fs::path> backup;
  if (l.keep_replaced && !inside_created_directory(l, absolute)) {
    // Without a link (a file system without hard links, no room for the entry) the file is
    // replaced all the same, and a discard removes it, as before.
    const fs::path b = hidden_sibling(absolute, ".old");
    if (::link(absolute.c_str(), b.c_str()) == 0) backup = b;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    if (backup) ::unlink(backup->c_str());
    throw_cannot_write(path, error);
  }
  forget_temporary(l, tmp);
  if (backup) l.replaced.emplace_back(*backup, absolute);
  ++l.published;
  record_output_file(path);
}

}  // namespace

void write_file_atomic(const fs::path& path, std::string_view contents) {
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  const fs::path tmp = write_temporary(path, contents);
  try {
    publish(tmp, path);
  } catch (const std::exception&) {
    ::unlink(tmp.c_str());
    forget_temporary(ledger(), tmp);
    throw;
  }
}

void rename_into_output(const fs::path& from, const fs::path& to) {
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  publish(from, to);
}

fs::path make_temporary_directory(const fs::path& dir, std::optional<TemporaryOutput>& guard) {
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  std::string tmpl = (dir / ".hevctl-tmp-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    const int error = errno;
    const std::string what =
        "cannot create a temporary directory in '" + dir.string() + "': " + std::strerror(error);
    if (is_bad_destination(error)) throw OutputError(what);
    throw OutputIoError(what);
  }
  guard.emplace(tmpl);
  return tmpl;
}

void throw_if_no_room(const fs::path& dir, const fs::path& file, std::size_t bytes) {
  const fs::path probe = hidden_sibling(dir / file.filename(), ".probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  int error = fd < 0 ? errno : 0;
  if (fd >= 0) {
    error = write_sync_close(fd, std::string(bytes, '\0'));
    ::unlink(probe.c_str());
  }
  if (error != 0 && !is_bad_destination(error)) throw_cannot_write(file, error);
}

void FileBatch::add(fs::path path, std::string contents) {
  paths_.push_back(std::move(path));
  contents_.push_back(std::move(contents));
}

void FileBatch::commit() const {
  // One interrupt-atomic unit: a signal during the batch waits for its end.
  Ledger& l = ledger();
  const std::lock_guard<std::recursive_mutex> lock(l.mutex);
  // First every file to its temporary: a full disk fails here, before any file is in place,
  // and the batch leaves nothing.
  std::vector<fs::path> temporaries;
  try {
    for (std::size_t i = 0; i < paths_.size(); ++i) {
      temporaries.push_back(write_temporary(paths_[i], contents_[i]));
    }
  } catch (const std::exception&) {
    for (const fs::path& tmp : temporaries) {
      ::unlink(tmp.c_str());
      forget_temporary(l, tmp);
    }
    throw;
  }
  // Then the renames, which need no room for data. One failing leaves the files before it in
  // place, in the ledger: the command's error path (discard_incomplete_outputs) removes them.
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    try {
      publish(temporaries[i], paths_[i]);
    } catch (const std::exception&) {
      for (std::size_t k = i; k < temporaries.size(); ++k) {
        ::unlink(temporaries[k].c_str());
        forget_temporary(l, temporaries[k]);
      }
      throw;
    }
  }
}

}  // namespace hevctl::report
