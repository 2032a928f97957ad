// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of lti: each entry round-trips through to_string() and its parse function.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/lti/step_info.h"

namespace hevctl::lti {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(LtiNameTables, C2dMethod) { expect_round_trip(kC2dMethodNames, parse_c2d_method); }

TEST(LtiNameTables, StepStatusIsSnakeCase) {
  expect_names_match(kStepStatusNames);
  EXPECT_EQ(to_string(StepStatus::kNotSettled), "not_settled");
  EXPECT_EQ(to_string(StepStatus::kZeroFinalValue), "zero_final_value");
}

}  // namespace
}  // namespace hevctl::lti
