// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of sim: each entry round-trips through to_string() (and the parse function
// where there is one), and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/metrics.h"
#include "hevctl/sim/ode.h"
#include "hevctl/sim/ode_core.h"

namespace hevctl::sim {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(SimNameTables, IntegratorMethod) {
  expect_round_trip(
      kIntegratorMethodNames, [](IntegratorMethod v) { return to_string(v); },
      [](std::string_view s) { return integrator_method_from_string(s); });
}

TEST(SimNameTables, StartMode) {
  expect_round_trip(
      kStartModeNames, [](StartMode v) { return to_string(v); },
      [](std::string_view s) { return start_mode_from_string(s); });
}

TEST(SimNameTables, ToStringOnly) {
  expect_names_match(kOdeStatusNames, [](OdeStatus v) { return to_string(v); });
  expect_names_match(kRestartPolicyNames, [](RestartPolicy v) { return to_string(v); });
  expect_names_match(kRunStatusNames, [](RunStatus v) { return to_string(v); });
  expect_names_match(kLoopTopologyNames, [](LoopTopology v) { return to_string(v); });
  expect_names_match(kStepMetricsStatusNames, [](StepMetricsStatus v) { return to_string(v); });
}

}  // namespace
}  // namespace hevctl::sim
