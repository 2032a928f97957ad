// SPDX-License-Identifier: GPL-3.0-or-later
// An independent reference for the searches under test: plain bisection, nothing shared with
// core::find_root.
#pragma once

#include <functional>

namespace hevctl::test_support {

// A root of f in [a, b] (f(a) and f(b) of opposite signs) by 200 halvings: the bracket is then
// below the spacing of doubles.
inline double bisect(const std::function<double(double)>& f, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0) == (f(a) > 0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace hevctl::test_support
