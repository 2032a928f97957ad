// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the hevctl binary (HEVCTL_BINARY, set by CMake) and captures exit status, stdout and
// stderr, for the end-to-end CLI tests; and the names those tests share.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"

namespace hevctl::cli::testing {

// The vocabulary every CLI test uses, for its `using namespace hevctl::cli::testing;`: the
// runner below, JSON documents, paths, and the files of test_support/files.h.
using nlohmann::json;
namespace fs = std::filesystem;
using test_support::fresh_path;
using test_support::read_file;
using test_support::ScratchDir;

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

/// `hevctl args` with stdout and stderr captured; `prefix`, if given, runs first in the same
/// /bin/sh command line (e.g. "trap '' XFSZ; exec prlimit --fsize=4096").
inline CommandResult run(const std::string& args, const std::string& prefix = "") {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("hevctl_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = (prefix.empty() ? std::string() : prefix + " ") +
                          std::string(HEVCTL_BINARY) + " " + args + " 2>" + err_file.string();
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  std::filesystem::remove(err_file);
  return r;
}

// A golden-file record of one run: "$ hevctl <args>", its stdout, its stderr with each line
// prefixed "stderr: ", and "exit <status>", for test_support::matches_golden_text.
inline std::string transcript(const std::string& args, const CommandResult& r) {
  std::string text = "$ hevctl " + args + "\n" + r.out;
  if (!r.out.empty() && r.out.back() != '\n') text += '\n';
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);) text += "stderr: " + line + "\n";
  return text + "exit " + std::to_string(r.status) + "\n";
}

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// The contract of a usage error: exit 2, one line on stderr that quotes `needle`, nothing on
/// stdout.
inline void expect_usage_error(const CommandResult& r, std::string_view needle) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace hevctl::cli::testing
