// SPDX-License-Identifier: GPL-3.0-or-later
// The render check of a page hevctl writes (report.html, figures.html): the page loaded in
// headless Chromium (Debian chromium, installed by tools/setup-deps.sh), whose script sets the
// #render-check element's data-loaded and data-total once every image has loaded or failed.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace hevctl::cli::testing {

/// Loads `html` in headless Chromium (profile in `profile`, which must exist) and returns the
/// #render-check element's (data-loaded, data-total); (-1, -1) with a test failure when the
/// page has none.
inline std::pair<int, int> images_loaded_in_chromium(const std::filesystem::path& html,
                                                     const std::filesystem::path& profile) {
  const std::filesystem::path dom = profile / "dom.html";
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run "
      "--allow-file-access-from-files --virtual-time-budget=10000 --user-data-dir=" +
      profile.string() + " --dump-dom file://" + std::filesystem::absolute(html).string() + " > " +
      dom.string() + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::ifstream in(dom);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::smatch m;
  const std::regex re("id=\"render-check\" data-loaded=\"([0-9]+)\" data-total=\"([0-9]+)\"");
  if (!std::regex_search(text, m, re)) {
    ADD_FAILURE() << "no #render-check in Chromium's DOM: " << text.substr(0, 400);
    return {-1, -1};
  }
  return {std::stoi(m[1]), std::stoi(m[2])};
}

}  // namespace hevctl::cli::testing
