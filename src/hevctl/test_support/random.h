// SPDX-License-Identifier: GPL-3.0-or-later
// Random test inputs that are the same on every platform: std::uniform_real_distribution is
// implementation-defined, the output of std::mt19937 and std::mt19937_64 is not.
#pragma once

#include <random>

#include <Eigen/Dense>

namespace hevctl::test_support {

// A double in [0, 1) from the top 53 bits of one draw (the inverse of 2^53 times an integer
// below 2^53: every value exact).
inline double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A double in [-1, 1) from one draw of the 32-bit generator (k / 2^31 − 1, exact).
inline double symmetric_uniform(std::mt19937& gen) {
  return static_cast<double>(gen()) / 4294967296.0 * 2.0 - 1.0;
}

// A rows × cols matrix of symmetric_uniform() entries, drawn column by column.
inline Eigen::MatrixXd random_matrix(std::mt19937& gen, int rows, int cols) {
  Eigen::MatrixXd x(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) x(i, j) = symmetric_uniform(gen);
  }
  return x;
}

}  // namespace hevctl::test_support
