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

#include <gtest/gtest.h>

namespace hevctl::test_support {

struct GoldenOptions {
  // Numbers (decimal or scientific, as printed) in the same place on a line must agree to this
  // many significant digits: |a - b| <= 10^(1 - digits) * max(|a|, |b|), or |a - b| <= abs_floor.
  // 0 compares numbers as text, like everything else on the line.
  int digits = 0;
  double abs_floor = 0.0;
};

// Whether `actual` matches the golden file at source_path(relative): the same lines, the text
// between numbers identical, the numbers within options.digits. The failure message names the
// file, the first differing line of each and how to regenerate the file. A missing golden file
// is a failure (run with HEVCTL_UPDATE_GOLDEN=1 to create it).
::testing::AssertionResult matches_golden_text(const std::string& actual, std::string_view relative,
                                               const GoldenOptions& options = {});

// `text` with every line that starts with `prefix` (after leading blanks) replaced by
// "<indent><prefix> <masked>", e.g. a wall-time line that differs from run to run.
std::string mask_lines(const std::string& text, std::string_view prefix);

}  // namespace hevctl::test_support
