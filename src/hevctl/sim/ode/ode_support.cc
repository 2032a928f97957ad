// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/ode_support.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hevctl/core/format.h"
#include "hevctl/sim/ode/ode_core.h"

namespace hevctl::sim::detail {

std::string format_state(std::span<const double> x) {
  std::string out = "[";
  for (std::size_t i = 0; i < x.size(); ++i) out += (i ? ", " : "") + core::format_value(x[i]);
  return out + "]";
}

std::string number(double v) { return core::format_value(v); }

void check_state(std::string_view who, int n, std::span<const double> x) {
  if (n < 1) {
    throw std::invalid_argument(std::string(who) + ": the number of states must be >= 1, got " +
                                std::to_string(n));
  }
  if (x.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument(std::string(who) + ": the state has " + std::to_string(x.size()) +
                                " entries, expected n = " + std::to_string(n));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(who) + ": state entry x[" + std::to_string(i) +
                                  "] = " + number(x[i]) + " is not finite");
    }
  }
}

void check_time(std::string_view who, double t) {
  if (!std::isfinite(t)) {
    throw std::invalid_argument(std::string(who) + ": time " + number(t) + " is not finite");
  }
}

void check_forward(std::string_view who, double t_now, double t_out) {
  check_time(who, t_out);
  if (t_out < t_now) {
    throw std::invalid_argument(std::string(who) + ": t_out = " + number(t_out) +
                                " is before the current time " + number(t_now) +
                                " (integration runs forward only)");
  }
}

// First index whose entry is non-finite or beyond the limit; -1 if none.
int first_bad_entry(std::span<const double> x, double limit) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::abs(x[i]) <= limit)) return static_cast<int>(i);  // NaN fails the comparison
  }
  return -1;
}

}  // namespace hevctl::sim::detail

namespace hevctl::sim {

std::string_view to_string(OdeStatus status) { return core::name_of(kOdeStatusNames, status); }

}  // namespace hevctl::sim
