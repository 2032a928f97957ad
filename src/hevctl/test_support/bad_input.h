// SPDX-License-Identifier: GPL-3.0-or-later
// A row of a CLI test's table of bad input: the arguments, and what the one error line must
// quote. GoogleTest prints it as the command line (ctest -N, failure messages).
#pragma once

#include <ostream>

namespace hevctl::test_support {

struct BadInput {
  const char* args;    // after "hevctl "
  const char* needle;  // must appear in the one error line
};

// What GoogleTest prints for the parameter instead of its bytes: "hevctl <args>".
inline void PrintTo(const BadInput& c, std::ostream* os) { *os << "hevctl " << c.args; }

}  // namespace hevctl::test_support
