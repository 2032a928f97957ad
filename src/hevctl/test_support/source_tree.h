// SPDX-License-Identifier: GPL-3.0-or-later
// Files of the source tree for the tests: reference data (tools/reference/*.json, data/*) and
// golden files, found from HEVCTL_SOURCE_DIR.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace hevctl::test_support {

// The root of the source tree: $HEVCTL_SOURCE_DIR (CTest sets it for every test) or, when it is
// unset (a test binary run by hand), the source directory the tests were configured from.
std::filesystem::path source_dir();

// source_dir() / relative, e.g. source_path("tools/reference/c2d_reference.json").
std::filesystem::path source_path(std::string_view relative);

// The bytes of source_path(relative). Throws std::runtime_error naming the full path if the
// file cannot be opened or read.
std::string read_source_file(std::string_view relative);

// source_path(relative) parsed as JSON. Throws std::runtime_error naming the full path if the
// file is missing, unreadable or not valid JSON (with the parser's message and position).
nlohmann::json load_json(std::string_view relative);

// load_json(relative), parsed once per process and kept for the process's lifetime (the
// reference tables are read by many tests of one executable). Not thread-safe on first use of
// a given file from two threads; GoogleTest runs the tests of a process one at a time.
const nlohmann::json& reference_json(std::string_view relative);

}  // namespace hevctl::test_support
