// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "hevctl/core/name_table.h"

namespace hevctl::study {

/// How a number of ours compares with the paper's (the `status` of a reproduce entry).
enum class ComparisonStatus {
  kReproduced,     ///< agrees to the paper's printed digits, allowing for its rounding
  kDiffers,        ///< outside the printed rounding; the entry's note says why
  kNotComparable,  ///< the paper gives nothing comparable (or ours is not a number)
};
inline constexpr core::NameTable<ComparisonStatus, 3> kComparisonStatusNames = {{
    {ComparisonStatus::kReproduced, "reproduced"},
    {ComparisonStatus::kDiffers, "differs"},
    {ComparisonStatus::kNotComparable, "not_comparable"},
}};
std::string_view to_string(ComparisonStatus status);

/// Half a unit in the last printed digit of `printed`, a decimal as the paper prints it
/// ("12.51" → 0.005, "7906" → 0.5, "1.13e7" → 5e4, "0.002" → 0.0005). Throws
/// std::invalid_argument when `printed` is not a decimal number.
double printed_half_ulp(std::string_view printed);

/// kReproduced when |ours − printed| ≤ printed_half_ulp(printed) (plus 1e-12 relative for the
/// binary representation), kDiffers otherwise, kNotComparable when ours is not finite.
ComparisonStatus compare_to_printed(std::string_view printed, double ours);

}  // namespace hevctl::study
