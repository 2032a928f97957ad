// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/test_support/source_tree.h"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace hevctl::test_support {

std::filesystem::path source_dir() {
  const char* dir = std::getenv("HEVCTL_SOURCE_DIR");
  if (dir != nullptr && *dir != '\0') return dir;
  return HEVCTL_TEST_SUPPORT_SOURCE_DIR;
}

std::filesystem::path source_path(std::string_view relative) { return source_dir() / relative; }

std::string read_source_file(std::string_view relative) {
  const std::filesystem::path path = source_path(relative);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("cannot open " + path.string() +
                             " (the source tree is $HEVCTL_SOURCE_DIR, else " +
                             HEVCTL_TEST_SUPPORT_SOURCE_DIR + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read " + path.string());
  return text.str();
}

nlohmann::json load_json(std::string_view relative) {
  const std::string text = read_source_file(relative);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(source_path(relative).string() + " is not valid JSON: " + e.what());
  }
}

const nlohmann::json& reference_json(std::string_view relative) {
  static std::map<std::string, nlohmann::json, std::less<>> cache;
  const auto found = cache.find(relative);
  if (found != cache.end()) return found->second;
  return cache.emplace(std::string(relative), load_json(relative)).first->second;
}

}  // namespace hevctl::test_support
