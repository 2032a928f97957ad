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

TEST(ControlNameTables, AntiWindup) { expect_round_trip(kAntiWindupNames, parse_anti_windup); }

TEST(ControlNameTables, Discretization) {
  expect_round_trip(kDiscretizationNames, parse_discretization);
}

TEST(ControlNameTables, DerivativeOn) {
  expect_round_trip(kDerivativeOnNames, parse_derivative_on);
}

TEST(ControlNameTables, LtiAntiWindup) {
  expect_round_trip(kLtiAntiWindupNames, parse_lti_anti_windup);
}

TEST(ControlNameTables, SwitchingFunction) {
  expect_round_trip(kSwitchingFunctionNames, parse_switching_function);
}

TEST(ControlNameTables, F1Terms) { expect_round_trip(kF1TermsNames, parse_f1_terms); }

TEST(ControlNameTables, ReferenceHold) {
  expect_round_trip(kReferenceHoldNames, parse_reference_hold);
}

TEST(ControlNameTables, FuzzySurfaceEvaluation) {
  expect_round_trip(kFuzzySurfaceEvaluationNames, parse_fuzzy_surface_evaluation);
}

TEST(ControlNameTables, PiTuningRule) {
  expect_round_trip(kPiTuningRuleNames, parse_pi_tuning_rule);
}

}  // namespace
}  // namespace hevctl::control
