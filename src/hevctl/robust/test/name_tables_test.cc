// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of robust: each entry round-trips through to_string() (and the parse function
// where there is one), and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/robust/box_search.h"
#include "hevctl/robust/hinf.h"
#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/lambda_margin.h"
#include "hevctl/robust/sampling.h"

namespace hevctl::robust {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(RobustNameTables, SamplingScheme) {
  expect_round_trip(kSamplingSchemeNames, sampling_scheme_from_string);
}

TEST(RobustNameTables, ToStringOnly) {
  expect_names_match(kLambdaFormulaNames);
  expect_names_match(kLambdaStatusNames);
  expect_names_match(kHinfInfoNames);
  expect_names_match(kHinfStatusNames);
  expect_names_match(kSearchStageNames);
  expect_names_match(kMaxRobustGainStatusNames);
}

TEST(RobustNameTables, StatusNamesAreSnakeCase) {
  EXPECT_EQ(to_string(LambdaStatus::kNonPositiveCoefficient), "non_positive_coefficient");
  EXPECT_EQ(to_string(MaxRobustGain::Status::kUnstableAtZero), "unstable_at_zero");
}

}  // namespace
}  // namespace hevctl::robust
