// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string_view>

#include "hevctl/study/controller_spec.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// The scenario each sample of the nonlinear Monte Carlo runs (`hevctl montecarlo --mode
/// nonlinear`, the Python hevctl.robust.montecarlo): `base` with `controller`, and `grade` as
/// --grade spells it there: a Scenario grade (none, const:DEG, random:SEED, FILE.csv), a plain
/// number of degrees (the older spelling, const:DEG), or random:per-sample, which sets
/// `per_sample_grade` (each sample then draws its own random grade; the scenario's grade is
/// none). Throws std::invalid_argument naming --grade for a plain number outside (-90, 90).
Scenario nonlinear_monte_carlo_scenario(Scenario base, std::string_view controller,
                                        std::string_view grade, bool& per_sample_grade);
/// The same with the controller already a spec (Python's TransferFunction object, used as it
/// is: lti_controller_spec).
Scenario nonlinear_monte_carlo_scenario(Scenario base, ControllerSpec controller,
                                        std::string_view grade, bool& per_sample_grade);

}  // namespace hevctl::study
