// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of plant: each entry round-trips through to_string() and its parse function,
// and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/test/name_table_checks.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/plant/throttle_model.h"
#include "hevctl/plant/trim.h"
#include "hevctl/plant/vehicle_model.h"

namespace hevctl::plant {
namespace {

using core::testing::expect_names_match;
using core::testing::expect_round_trip;

TEST(PlantNameTables, EngineMap) { expect_round_trip(kEngineMapNames, engine_map_from_string); }

TEST(PlantNameTables, RollingResistance) {
  expect_round_trip(kRollingResistanceNames, rolling_resistance_from_string);
}

TEST(PlantNameTables, ManifoldPressureModel) {
  expect_round_trip(kManifoldPressureModelNames, manifold_pressure_model_from_string);
}

TEST(PlantNameTables, Subsystem) { expect_round_trip(kSubsystemNames, subsystem_from_string); }

TEST(PlantNameTables, LinearizationMethod) {
  expect_round_trip(kLinearizationMethodNames, linearization_method_from_string);
}

TEST(PlantNameTables, TableColumnNamesAreTheParameterSpecs) {
  expect_names_match(kTableColumnNames);
  for (const auto& [column, name] : kTableColumnNames) {
    EXPECT_EQ(parameters_from_spec(name).K_t, table1_parameters(column).K_t) << name;
  }
}

TEST(PlantNameTables, TrimStatusIsSnakeCase) {
  expect_names_match(kTrimStatusNames);
  EXPECT_EQ(to_string(TrimStatus::kWideOpenTooWeak), "wide_open_too_weak");
}

}  // namespace
}  // namespace hevctl::plant
