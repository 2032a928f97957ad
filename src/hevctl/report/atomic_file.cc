// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/atomic_file.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>
#include <set>
#include <system_error>
#include <thread>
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
  l.created_directories.clear();
  l.created_set.clear();
  l.files.clear();
  l.temporaries.clear();
}

std::size_t discard_incomplete_outputs() {
  Ledger& l = ledger();
  // Taken and never released: a write in flight finishes first, none starts after.
  l.mutex.lock();
  std::size_t removed = 0;
  std::error_code ec;
  for (const fs::path& p : l.temporaries) removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
  for (const fs::path& p : l.files) removed += fs::remove(p, ec) ? 1 : 0;
  for (auto it = l.created_directories.rbegin(); it != l.created_directories.rend(); ++it)
    removed += fs::remove_all(*it, ec) > 0 ? 1 : 0;
  return removed;
}

void install_interrupt_cleanup() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;  // then the default action stays
  try {
    std::thread([set] {
      int signal = 0;
      if (sigwait(&set, &signal) != 0) return;
      discard_incomplete_outputs();
      const char* text = signal == SIGINT ? "hevctl: interrupted by SIGINT; the incomplete "
                                            "output was removed\n"
                                          : "hevctl: terminated by SIGTERM; the incomplete "
                                            "output was removed\n";
      const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
      static_cast<void>(ignored);
      ::_exit(128 + signal);
    }).detach();
  } catch (const std::system_error&) {
    // No thread to wait for the signals: give them back their default action.
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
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
      throw OutputError("cannot create output directory '" + dir.string() + "': " + ec.message());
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

void write_file_atomic(const fs::path& path, std::string_view contents) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::random_device rd;
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  const TemporaryOutput in_flight(tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw OutputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw OutputError("cannot write '" + path.string() + "': " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  const bool closed = ::close(fd) == 0;  // always closed, whatever fsync said
  if (!synced || !closed) {
    const std::string reason = std::strerror(synced ? errno : sync_errno);
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + path.string() + "': " + reason);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + path.string() + "': " + reason);
  }
  record_output_file(path);
}

void rename_into_output(const fs::path& from, const fs::path& to) {
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw OutputError("cannot write '" + to.string() + "': " + ec.message());
  record_output_file(to);
}

fs::path make_temporary_directory(const fs::path& dir, std::optional<TemporaryOutput>& guard) {
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  std::string tmpl = (dir / ".hevctl-tmp-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw OutputError("cannot create a temporary directory in '" + dir.string() +
                      "': " + std::strerror(errno));
  }
  guard.emplace(tmpl);
  return tmpl;
}

void FileBatch::add(fs::path path, std::string contents) {
  paths_.push_back(std::move(path));
  contents_.push_back(std::move(contents));
}

void FileBatch::commit() const {
  // One interrupt-atomic unit: a signal during the batch waits for its end.
  const std::lock_guard<std::recursive_mutex> lock(ledger().mutex);
  for (std::size_t i = 0; i < paths_.size(); ++i) write_file_atomic(paths_[i], contents_[i]);
}

}  // namespace hevctl::report
