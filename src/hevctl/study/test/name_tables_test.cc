// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of study: each entry round-trips through to_string() (and the parse function
// where there is one), and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/study/comparison.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/hinf_design.h"
#include "hevctl/study/physical_box.h"

namespace hevctl::study {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(StudyNameTables, LumpedMode) { expect_round_trip(kLumpedModeNames, lumped_mode_from_string); }

TEST(StudyNameTables, HinfMethod) { expect_round_trip(kHinfMethodNames, hinf_method_from_string); }

TEST(StudyNameTables, ToStringOnly) {
  expect_names_match(kComparisonStatusNames);
  expect_names_match(kControllerFamilyNames);
}

}  // namespace
}  // namespace hevctl::study
