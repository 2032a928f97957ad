// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of sim: each entry round-trips through to_string() (and the parse function
// where there is one), and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/metrics.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/sim/ode/ode_core.h"

namespace hevctl::sim {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(SimNameTables, IntegratorMethod) {
  expect_round_trip(kIntegratorMethodNames, integrator_method_from_string);
}

TEST(SimNameTables, StartMode) { expect_round_trip(kStartModeNames, start_mode_from_string); }

TEST(SimNameTables, ToStringOnly) {
  expect_names_match(kOdeStatusNames);
  expect_names_match(kRestartPolicyNames);
  expect_names_match(kRunStatusNames);
  expect_names_match(kLoopTopologyNames);
  expect_names_match(kLoopRealizationNames);
  expect_names_match(kStepMetricsStatusNames);
}

}  // namespace
}  // namespace hevctl::sim
