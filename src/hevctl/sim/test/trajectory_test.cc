// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/trajectory.h"

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hevctl::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Trajectory, ReserveThenPushBackKeepsTheStorage) {
  Trajectory tr;
  tr.reserve(1000);
  const double* t_data = tr.t.data();
  const double* beta_data = tr.beta.data();
  for (int k = 0; k < 1000; ++k) tr.push_back({.t = k * 1e-3, .v = 20.0, .F_e = 100.0 * k});
  EXPECT_EQ(tr.t.data(), t_data);  // no reallocation
  EXPECT_EQ(tr.beta.data(), beta_data);
  EXPECT_EQ(tr.size(), 1000u);
  const TrajectorySample s = tr.sample(999);
  EXPECT_EQ(s.F_e, 99900.0);
  EXPECT_EQ(s.v, 20.0);
  tr.clear();
  EXPECT_TRUE(tr.empty());
}

TEST(Trajectory, CsvHeaderAndFullPrecisionRoundTrip) {
  // Shortest round-trip formatting (std::to_chars): every value must read back bit-exactly
  // with strtod, including awkward ones (1/3, subnormals, the largest double, −0).
  const std::vector<double> awkward = {0.1,    1.0 / 3.0, -2.0 / 7.0,
                                       1e-300, 5e-324,    std::numeric_limits<double>::max(),
                                       -0.0,   20.0,      1e22};
  Trajectory tr;
  for (std::size_t k = 0; k < awkward.size(); ++k) {
    const double a = awkward[k];
    tr.push_back({static_cast<double>(k), a, -a, a * 0.5, a, a, a, a, a});
  }
  const std::string csv = to_csv(tr);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,v_ref,v,theta_ref,theta,i_a,e_a,F_e,beta");
  EXPECT_EQ(line, kTrajectoryCsvHeader);
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(row, awkward.size());
    std::vector<double> cells;
    std::istringstream cols(line);
    std::string cell;
    while (std::getline(cols, cell, ',')) cells.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(cells.size(), 9u) << line;
    const TrajectorySample s = tr.sample(row);
    const double expected[9] = {s.t,   s.v_ref, s.v,   s.theta_ref, s.theta,
                                s.i_a, s.e_a,   s.F_e, s.beta};
    for (int c = 0; c < 9; ++c) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(cells[c]), std::bit_cast<std::uint64_t>(expected[c]))
          << line << " column " << c;
    }
    ++row;
  }
  EXPECT_EQ(row, awkward.size());
  EXPECT_NE(csv.find("\n0,0.1,-0.1,0.05,"), std::string::npos) << csv;  // shortest form
}

TEST(Trajectory, CsvOfEmptyTrajectoryIsTheHeaderAndRaggedColumnsThrow) {
  EXPECT_EQ(to_csv(Trajectory{}), std::string(kTrajectoryCsvHeader) + "\n");
  Trajectory tr;
  tr.push_back({});
  tr.F_e.push_back(1.0);
  EXPECT_THAT([&] { (void)to_csv(tr); }, ThrowsMessage<std::invalid_argument>(
                                             HasSubstr("column F_e has 2 entries but t has 1")));
}

}  // namespace
}  // namespace hevctl::sim
