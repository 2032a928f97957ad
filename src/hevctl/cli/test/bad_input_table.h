// SPDX-License-Identifier: GPL-3.0-or-later
// A command's table of bad input (test_support::BadInput rows): every row exits 2 with one line
// on stderr that quotes its needle, and nothing on stdout (expect_usage_error). A CLI test
// includes this header and instantiates the suite with its command's rows:
//   INSTANTIATE_TEST_SUITE_P(Analyze, CommandBadInput, ::testing::Values(BadInput{...}, ...),
//                            test_support::ParamName<&BadInput::args>());
// (bad_input_test's table checks every subcommand's --out besides.)
#pragma once

#include <gtest/gtest.h>

#include "hevctl/test_support/bad_input.h"
#include "hevctl/test_support/test_name.h"

#include "cli_runner.h"

namespace hevctl::cli::testing {

using test_support::BadInput;

class CommandBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CommandBadInput, ExitsTwoWithOneLineNamingTheValue) {
  expect_usage_error(run(GetParam().args), GetParam().needle);
}

}  // namespace hevctl::cli::testing
