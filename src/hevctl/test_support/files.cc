// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/test_support/files.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace hevctl::test_support {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path fresh_path(std::string_view tag) {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("hevctl_" + std::string(tag) + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

namespace {

// fresh_path(<tag>_<n>), n counting the calls of this process.
std::filesystem::path next_scratch_path(std::string_view tag) {
  static std::atomic<int> made{0};
  return fresh_path(std::string(tag) + "_" + std::to_string(made++));
}

}  // namespace

ScratchDir::ScratchDir(std::string_view tag) : path_(next_scratch_path(tag)) {
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;  // a destructor must not throw; a left-over directory is harmless
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace hevctl::test_support
