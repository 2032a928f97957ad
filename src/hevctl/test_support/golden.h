// SPDX-License-Identifier: GPL-3.0-or-later
// Golden text files: a command's human-readable output kept in the source tree and compared
// line by line, numbers to a stated number of significant digits.
//
//   EXPECT_TRUE(matches_golden_text(out, "src/hevctl/cli/test/data/hinf.golden.txt", {.digits =
//   6}));
//
// With HEVCTL_UPDATE_GOLDEN set in the environment (to anything), the comparison writes
// `actual` to the golden file instead and succeeds, so a deliberate change of the output is
// `HEVCTL_UPDATE_GOLDEN=1 build/bin/<test>` followed by a review of the diff.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hevctl::test_support {

// Whether `golden` and `actual` agree to `digits` significant digits:
// |a - b| <= 10^(1 - digits) * max(|a|, |b|), or |a - b| <= abs_floor; digits <= 0 asks for
// equality. Every golden comparison (text and JSON) uses this one rule.
bool numbers_agree(double golden, double actual, int digits, double abs_floor = 0.0);

// A number that the computation determines to fewer digits than the file's default: the one
// printed right after the text `after` (the end of the text between the previous number and
// this one, e.g. "spectral abscissa ") and, if `before` is not empty, right before the text
// `before` (the start of the text up to the next number, e.g. ")/(" after a numerator's last
// coefficient) is compared to `digits`. Each use says why in a comment (a nearly cancelled pole,
// a simulation's accumulated error, ...) and how far two BLAS/LAPACK builds were seen to differ
// there.
struct FewerDigits {
  std::string after;
  int digits = 0;
  std::string before = {};
};

struct GoldenOptions {
  // Numbers (decimal or scientific, as printed) in the same place on a line must agree to this
  // many significant digits (numbers_agree), or |a - b| <= abs_floor. 0 compares numbers as
  // text, like everything else on the line.
  int digits = 0;
  double abs_floor = 0.0;
  // Per-number exceptions to `digits`, for the numbers that follow these texts.
  std::vector<FewerDigits> fewer_digits = {};
};

// Whether `actual` matches the golden file at source_path(relative): the same lines, the text
// between numbers identical, the numbers within options.digits. The failure message names the
// file, the first differing line of each and how to regenerate the file. A missing golden file
// is a failure (run with HEVCTL_UPDATE_GOLDEN=1 to create it).
::testing::AssertionResult matches_golden_text(const std::string& actual, std::string_view relative,
                                               const GoldenOptions& options = {});

// Whether the JSON values agree: the same structure, strings, booleans and nulls exactly, every
// number to `digits` significant digits (numbers_agree). The failure message gives the JSON
// pointer of the first difference and both values.
::testing::AssertionResult json_numbers_agree(const nlohmann::json& golden,
                                              const nlohmann::json& actual, int digits);

// `text` with every line that starts with `prefix` (after leading blanks) replaced by
// "<indent><prefix> <masked>", e.g. a wall-time line that differs from run to run.
std::string mask_lines(const std::string& text, std::string_view prefix);

}  // namespace hevctl::test_support
