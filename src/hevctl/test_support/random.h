// SPDX-License-Identifier: GPL-3.0-or-later
// Random test inputs that are the same on every platform: std::uniform_real_distribution is
// implementation-defined, std::mt19937_64's output is not.
#pragma once

#include <random>

namespace hevctl::test_support {

// A double in [0, 1) from the top 53 bits of one draw (the inverse of 2^53 times an integer
// below 2^53: every value exact).
inline double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace hevctl::test_support
