// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/test_support/golden.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "hevctl/test_support/source_tree.h"

namespace hevctl::test_support {
namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A line cut into text and number pieces, alternately: text[0] number[0] text[1] ... text[n].
struct Pieces {
  std::vector<std::string> text;
  std::vector<std::string> numbers;
};

Pieces cut(const std::string& line) {
  // A number as printed: optional sign, digits with an optional point, optional exponent. It
  // may not continue a name (G_N2, rm3): the character before is not a letter, digit, '_' or '.'.
  static const std::regex kNumber(R"((^|[^A-Za-z0-9_.])([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?))");
  Pieces p;
  std::string::size_type done = 0;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), kNumber);
       it != std::sregex_iterator(); ++it) {
    const auto start = static_cast<std::string::size_type>(it->position(2));
    p.text.push_back(line.substr(done, start - done));
    p.numbers.push_back((*it)[2].str());
    done = start + (*it)[2].str().size();
  }
  p.text.push_back(line.substr(done));
  return p;
}

bool numbers_agree(const std::string& a, const std::string& b, const GoldenOptions& options) {
  if (a == b) return true;
  if (options.digits <= 0) return false;
  const double x = std::strtod(a.c_str(), nullptr);
  const double y = std::strtod(b.c_str(), nullptr);
  const double diff = std::abs(x - y);
  return diff <= options.abs_floor ||
         diff <= std::pow(10.0, 1 - options.digits) * std::max(std::abs(x), std::abs(y));
}

bool lines_agree(const std::string& expected, const std::string& actual,
                 const GoldenOptions& options) {
  if (expected == actual) return true;
  const Pieces e = cut(expected);
  const Pieces a = cut(actual);
  if (e.text != a.text) return false;
  for (std::size_t i = 0; i < e.numbers.size(); ++i) {
    if (!numbers_agree(e.numbers[i], a.numbers[i], options)) return false;
  }
  return true;
}

}  // namespace

::testing::AssertionResult matches_golden_text(const std::string& actual, std::string_view relative,
                                               const GoldenOptions& options) {
  const std::filesystem::path path = source_path(relative);
  if (std::getenv("HEVCTL_UPDATE_GOLDEN") != nullptr) {
    std::ofstream out(path, std::ios::binary);
    out << actual;
    if (!out) return ::testing::AssertionFailure() << "cannot write " << path.string();
    return ::testing::AssertionSuccess() << "wrote " << path.string();
  }
  const std::string regenerate =
      "; if the change is deliberate, rerun the test with HEVCTL_UPDATE_GOLDEN=1 and review the "
      "diff of " +
      path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return ::testing::AssertionFailure() << "no golden file " << path.string() << regenerate;
  std::ostringstream golden;
  golden << in.rdbuf();
  const std::vector<std::string> expected = split_lines(golden.str());
  const std::vector<std::string> got = split_lines(actual);
  const std::size_t n = std::min(expected.size(), got.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!lines_agree(expected[i], got[i], options)) {
      return ::testing::AssertionFailure()
             << path.string() << ":" << i + 1 << " differs"
             << (options.digits > 0 ? " (numbers compared to " + std::to_string(options.digits) +
                                          " significant digits)"
                                    : std::string())
             << "\n  golden: " << expected[i] << "\n  actual: " << got[i] << "\n"
             << regenerate;
    }
  }
  if (expected.size() != got.size()) {
    return ::testing::AssertionFailure()
           << path.string() << " has " << expected.size() << " lines, the output " << got.size()
           << "; first extra line: "
           << (expected.size() > got.size() ? "golden: " + expected[n] : "actual: " + got[n])
           << regenerate;
  }
  return ::testing::AssertionSuccess();
}

std::string mask_lines(const std::string& text, std::string_view prefix) {
  std::string masked;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto indent = line.find_first_not_of(" \t");
    if (indent != std::string::npos && std::string_view(line).substr(indent).starts_with(prefix)) {
      line.replace(indent, std::string::npos, std::string(prefix) + " <masked>");
    }
    masked += line;
    masked += '\n';
  }
  return masked;
}

}  // namespace hevctl::test_support
