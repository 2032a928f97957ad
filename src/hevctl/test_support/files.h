// SPDX-License-Identifier: GPL-3.0-or-later
// Files the tests write and read back: the bytes of a file, and a scratch directory of one
// test that is gone when the test ends.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace hevctl::test_support {

// The bytes of `path` (binary: no newline translation); "" when it cannot be opened, so that
// a test of a file's content fails on the content and a test of a missing file can compare
// with "".
std::string read_file(const std::filesystem::path& path);

// temp_directory_path()/hevctl_<tag>_<pid>, removed with everything in it if it exists: a path
// of this process alone (ctest runs tests in parallel processes) for a command's --out to
// create. The caller removes it.
std::filesystem::path fresh_path(std::string_view tag);

// A fresh, empty directory fresh_path(<tag>_<n>) (n counts the directories this process has
// made, so two in one process never meet), removed with everything in it by the destructor:
// a test fixture's member. Throws std::filesystem::filesystem_error if it cannot be made.
class ScratchDir {
 public:
  explicit ScratchDir(std::string_view tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace hevctl::test_support
