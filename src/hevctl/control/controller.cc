// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/controller.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/control/continuous_law.h"
#include "hevctl/core/format.h"

namespace hevctl::control {

namespace {

using core::format_ten_digits;

}  // namespace

void check_controller_init(const ControllerInit& init, double u_min, double u_max,
                           std::string_view who) {
  if (!std::isfinite(init.t) || !std::isfinite(init.reference) ||
      !std::isfinite(init.measurement) || !std::isfinite(init.output)) {
    throw std::invalid_argument(std::string(who) +
                                ": non-finite initial value (t = " + format_ten_digits(init.t) +
                                ", reference = " + format_ten_digits(init.reference) +
                                ", measurement = " + format_ten_digits(init.measurement) +
                                ", output = " + format_ten_digits(init.output) + ")");
  }
  if (init.bumpless && (init.output < u_min || init.output > u_max)) {
    throw std::invalid_argument(std::string(who) + ": initial output " +
                                format_ten_digits(init.output) + " outside the limits [" +
                                format_ten_digits(u_min) + ", " + format_ten_digits(u_max) + "]");
  }
}

void reject_controller_input(const ControllerInput& input, std::string_view who) {
  throw std::invalid_argument(std::string(who) + ": at t = " + format_ten_digits(input.t) +
                              " s, reference = " + format_ten_digits(input.reference) +
                              ", measurement = " + format_ten_digits(input.measurement) +
                              "; both must be finite");
}

Controller::~Controller() = default;
ContinuousLaw::~ContinuousLaw() = default;

}  // namespace hevctl::control
