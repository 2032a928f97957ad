// SPDX-License-Identifier: GPL-3.0-or-later
// The exit-code contract of main (cli/exit_codes.h): bad input 2, numerical failure 1, a bug 3,
// each with its one line. The classes are the C++ standard's; the codes are DESIGN.md's.
#include "hevctl/cli/exit_codes.h"

#include <new>
#include <sstream>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/cli/commands.h"
#include "hevctl/report/atomic_file.h"

namespace hevctl::cli {
namespace {

template <typename E>
std::pair<int, std::string> code_of(const E& e) {
  std::ostringstream err;
  const int code = exit_code_for(std::make_exception_ptr(e), err);
  return {code, err.str()};
}

TEST(ExitCodes, BadInputIsTwo) {
  const auto [code, line] = code_of(std::invalid_argument("--rtol 2: expected 0 < rtol < 1"));
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_EQ(line, "hevctl: --rtol 2: expected 0 < rtol < 1\n");
}

TEST(ExitCodes, AnyErrorLineIsAtMostAThousandBytes) {
  // Issue 28: a 100 MB header line came back as a 100 MB stderr line. The readers quote at
  // most 100 characters; first_line cuts whatever else at 1000 bytes, on a UTF-8 boundary
  // (the 2-byte 'é' below straddles byte 1000 and is dropped whole).
  const std::string huge = std::string(999, 'x') + "\xc3\xa9" + std::string(100000, 'y');
  const auto [code, line] = code_of(std::invalid_argument(huge));
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_EQ(line, "hevctl: " + std::string(999, 'x') + "... (101001 bytes)\n");
}

TEST(ExitCodes, NumericalFailuresAreOne) {
  EXPECT_EQ(code_of(NumericalFailure("the closed loop is unstable")).first, kExitNumericalFailure);
  EXPECT_EQ(code_of(std::domain_error("no solution")).first, kExitNumericalFailure);
  const auto [code, line] = code_of(std::runtime_error("CVODE: too much work\nat t = 3"));
  EXPECT_EQ(code, kExitNumericalFailure);
  EXPECT_EQ(line, "hevctl: numerical failure: CVODE: too much work\n");  // one line
}

TEST(ExitCodes, AFullDiskIsOneAndABadDestinationTwo) {
  // Issue 28 item 11: ENOSPC is not the user's input (report/atomic_file.h sorts the errnos).
  const auto [code, line] =
      code_of(report::OutputIoError("cannot write 'o/c_vectors.csv': No space left on device"));
  EXPECT_EQ(code, kExitNumericalFailure);
  EXPECT_EQ(line, "hevctl: I/O failure: cannot write 'o/c_vectors.csv': No space left on device\n");
  EXPECT_EQ(code_of(report::OutputError("cannot write 'o/a.csv': Permission denied")).first,
            kExitBadInput);
}

// What main keeps after a command's error: the outputs before a numerical outcome only.
TEST(ExitCodes, NumericalOutcomesAreTellableFromTheRest) {
  const auto outcome = [](const auto& e) {
    return is_numerical_outcome(std::make_exception_ptr(e));
  };
  EXPECT_TRUE(outcome(NumericalFailure("the closed loop is unstable")));
  EXPECT_TRUE(outcome(std::domain_error("no solution")));
  EXPECT_TRUE(outcome(std::runtime_error("CVODE: too much work")));
  EXPECT_FALSE(outcome(report::OutputIoError("cannot write 'o/a.csv': No space left on device")));
  EXPECT_FALSE(outcome(report::OutputError("cannot write 'o/a.csv': Permission denied")));
  EXPECT_FALSE(outcome(std::invalid_argument("--rtol 2")));
  EXPECT_FALSE(outcome(std::out_of_range("vector::_M_range_check")));
  EXPECT_FALSE(outcome(std::bad_alloc()));
  EXPECT_FALSE(outcome(42));
}

TEST(ExitCodes, BugsAreThreeAndSaySo) {
  for (const auto& [code, line] :
       {code_of(std::out_of_range("vector::_M_range_check")), code_of(std::logic_error("x")),
        code_of(std::length_error("basic_string")), code_of(std::bad_alloc())}) {
    EXPECT_EQ(code, kExitInternalError) << line;
    EXPECT_THAT(line, ::testing::StartsWith("hevctl: internal error (please report it): "));
  }
  EXPECT_EQ(code_of(42).first, kExitInternalError);  // not even a std::exception
}

}  // namespace
}  // namespace hevctl::cli
