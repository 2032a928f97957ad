// SPDX-License-Identifier: GPL-3.0-or-later
// Readable names for value-parameterized tests (the 4th argument of INSTANTIATE_TEST_SUITE_P),
// so that `ctest -N` lists `Table/BadInput.ExitsTwo/kharitonov_case_paper_4` instead of
// `Table/BadInput.ExitsTwo/3` or a dump of the parameter's bytes.
#pragma once

#include <string>
#include <string_view>

#include <gtest/gtest.h>

namespace hevctl::test_support {

// `text` as a GoogleTest parameter name: every run of characters outside [A-Za-z0-9] becomes
// one '_', with none at either end; "" becomes "empty": "--rtol 1e-6" -> "rtol_1e_6",
// "G_N*6.82e-5" -> "G_N_6_82e_5" ('_' is a separator too, so G_N stays G_N).
// GoogleTest rejects duplicate names at registration, so a collision cannot pass unnoticed.
std::string test_name(std::string_view text);

// A name generator for INSTANTIATE_TEST_SUITE_P over a parameter type with a `const char*`
// (or std::string) member naming the case: ParamName<&BadInput::args>.
template <auto Member>
struct ParamName {
  template <class Param>
  std::string operator()(const ::testing::TestParamInfo<Param>& info) const {
    return test_name(info.param.*Member);
  }
};

}  // namespace hevctl::test_support
