// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of plant: each entry round-trips through to_string() and its parse function,
// an unknown name's error lists every valid name, and the *_names() lists are the tables'.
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

TEST(PlantNameTables, EngineMap) {
  expect_round_trip(kEngineMapNames, engine_map_from_string);
  EXPECT_EQ(engine_map_names(), core::names_of(kEngineMapNames));
}

TEST(PlantNameTables, RollingResistance) {
  expect_round_trip(kRollingResistanceNames, rolling_resistance_from_string);
  EXPECT_EQ(rolling_resistance_names(), core::names_of(kRollingResistanceNames));
}

TEST(PlantNameTables, ManifoldPressureModel) {
  expect_round_trip(kManifoldPressureModelNames, manifold_pressure_model_from_string);
  EXPECT_EQ(manifold_pressure_model_names(), core::names_of(kManifoldPressureModelNames));
}

TEST(PlantNameTables, Subsystem) {
  expect_round_trip(kSubsystemNames, subsystem_from_string);
  EXPECT_EQ(subsystem_names(), core::names_of(kSubsystemNames));
}

TEST(PlantNameTables, LinearizationMethod) {
  expect_round_trip(kLinearizationMethodNames, linearization_method_from_string);
  EXPECT_EQ(linearization_method_names(), core::names_of(kLinearizationMethodNames));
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
