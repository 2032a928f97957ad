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

// The digits for the number between the texts `before_number` and `after_number` of a line.
int digits_between(const std::string& before_number, const std::string& after_number,
                   const GoldenOptions& options) {
  for (const FewerDigits& f : options.fewer_digits) {
    if (!f.after.empty() && before_number.ends_with(f.after) &&
        after_number.starts_with(f.before)) {
      return f.digits;
    }
  }
  return options.digits;
}

bool printed_numbers_agree(const std::string& a, const std::string& b, int digits,
                           double abs_floor) {
  if (a == b) return true;
  if (digits <= 0) return false;
  return numbers_agree(std::strtod(a.c_str(), nullptr), std::strtod(b.c_str(), nullptr), digits,
                       abs_floor);
}

bool lines_agree(const std::string& expected, const std::string& actual,
                 const GoldenOptions& options) {
  if (expected == actual) return true;
  const Pieces e = cut(expected);
  const Pieces a = cut(actual);
  if (e.text != a.text) return false;
  for (std::size_t i = 0; i < e.numbers.size(); ++i) {
    if (!printed_numbers_agree(e.numbers[i], a.numbers[i],
                               digits_between(e.text[i], e.text[i + 1], options),
                               options.abs_floor)) {
      return false;
    }
  }
  return true;
}

::testing::AssertionResult json_agree_at(const nlohmann::json& g, const nlohmann::json& a,
                                         int digits, const std::string& pointer) {
  auto differ = [&] {
    return ::testing::AssertionFailure()
           << "at '" << pointer << "': golden " << g.dump() << ", actual " << a.dump()
           << (g.is_number() && a.is_number()
                   ? " (compared to " + std::to_string(digits) + " significant digits)"
                   : std::string());
  };
  if (g.is_number() && a.is_number()) {
    return numbers_agree(g.get<double>(), a.get<double>(), digits) ? ::testing::AssertionSuccess()
                                                                   : differ();
  }
  if (g.type() != a.type() || g.size() != a.size()) return differ();
  if (g.is_array()) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      auto r = json_agree_at(g[i], a[i], digits, pointer + "/" + std::to_string(i));
      if (!r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (g.is_object()) {
    for (auto it = g.begin(); it != g.end(); ++it) {
      if (!a.contains(it.key())) return differ();
      auto r = json_agree_at(it.value(), a.at(it.key()), digits, pointer + "/" + it.key());
      if (!r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  return g == a ? ::testing::AssertionSuccess() : differ();
}

}  // namespace

bool numbers_agree(double golden, double actual, int digits, double abs_floor) {
  if (golden == actual) return true;  // infinities too
  if (digits <= 0) return false;
  const double diff = std::abs(golden - actual);
  return diff <= abs_floor ||
         diff <= std::pow(10.0, 1 - digits) * std::max(std::abs(golden), std::abs(actual));
}

::testing::AssertionResult json_numbers_agree(const nlohmann::json& golden,
                                              const nlohmann::json& actual, int digits) {
  return json_agree_at(golden, actual, digits, "");
}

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
