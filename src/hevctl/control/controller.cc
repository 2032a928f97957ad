// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/controller.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hevctl/control/continuous_law.h"

namespace hevctl::control {

namespace {

std::string format_value(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

}  // namespace

void check_controller_init(const ControllerInit& init, double u_min, double u_max,
                           std::string_view who) {
  if (!std::isfinite(init.t) || !std::isfinite(init.reference) ||
      !std::isfinite(init.measurement) || !std::isfinite(init.output)) {
    throw std::invalid_argument(std::string(who) +
                                ": non-finite initial value (t = " + format_value(init.t) +
                                ", reference = " + format_value(init.reference) +
                                ", measurement = " + format_value(init.measurement) +
                                ", output = " + format_value(init.output) + ")");
  }
  if (init.bumpless && (init.output < u_min || init.output > u_max)) {
    throw std::invalid_argument(std::string(who) + ": initial output " + format_value(init.output) +
                                " outside the limits [" + format_value(u_min) + ", " +
                                format_value(u_max) + "]");
  }
}

Controller::~Controller() = default;
ContinuousLaw::~ContinuousLaw() = default;

}  // namespace hevctl::control
