// SPDX-License-Identifier: GPL-3.0-or-later
// Every name table of control: each entry round-trips through to_string() and its parse
// function, and an unknown name's error lists every valid name.
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/lti_controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/reference_model.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/control/tuning.h"
#include "hevctl/core/test/name_table_checks.h"

namespace hevctl::control {
namespace {

using core::testing::expect_round_trip;

TEST(ControlNameTables, AntiWindup) {
  expect_round_trip(
      kAntiWindupNames, [](AntiWindup v) { return to_string(v); },
      [](std::string_view s) { return parse_anti_windup(s); });
}

TEST(ControlNameTables, Discretization) {
  expect_round_trip(
      kDiscretizationNames, [](Discretization v) { return to_string(v); },
      [](std::string_view s) { return parse_discretization(s); });
}

TEST(ControlNameTables, DerivativeOn) {
  expect_round_trip(
      kDerivativeOnNames, [](DerivativeOn v) { return to_string(v); },
      [](std::string_view s) { return parse_derivative_on(s); });
}

TEST(ControlNameTables, LtiAntiWindup) {
  expect_round_trip(
      kLtiAntiWindupNames, [](LtiAntiWindup v) { return to_string(v); },
      [](std::string_view s) { return parse_lti_anti_windup(s); });
}

TEST(ControlNameTables, SwitchingFunction) {
  expect_round_trip(
      kSwitchingFunctionNames, [](SwitchingFunction v) { return to_string(v); },
      [](std::string_view s) { return parse_switching_function(s); });
}

TEST(ControlNameTables, F1Terms) {
  expect_round_trip(
      kF1TermsNames, [](F1Terms v) { return to_string(v); },
      [](std::string_view s) { return parse_f1_terms(s); });
}

TEST(ControlNameTables, ReferenceHold) {
  expect_round_trip(
      kReferenceHoldNames, [](ReferenceHold v) { return to_string(v); },
      [](std::string_view s) { return parse_reference_hold(s); });
}

TEST(ControlNameTables, FuzzySurfaceEvaluation) {
  expect_round_trip(
      kFuzzySurfaceEvaluationNames, [](FuzzySurfaceEvaluation v) { return to_string(v); },
      [](std::string_view s) { return parse_fuzzy_surface_evaluation(s); });
}

TEST(ControlNameTables, PiTuningRule) {
  expect_round_trip(
      kPiTuningRuleNames, [](PiTuningRule v) { return to_string(v); },
      [](std::string_view s) { return parse_pi_tuning_rule(s); });
}

}  // namespace
}  // namespace hevctl::control
