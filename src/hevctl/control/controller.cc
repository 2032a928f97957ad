// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/controller.h"

#include "hevctl/control/continuous_law.h"

namespace hevctl::control {

Controller::~Controller() = default;
ContinuousLaw::~ContinuousLaw() = default;

}  // namespace hevctl::control
