// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string_view>

#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/linearize.h"

namespace hevctl::study {

/// `--at` of `hevctl linearize` (and `at=` of the Python hevctl.plant.linearize): "origin", or
/// "trim:speed=V,grade=DEG" (V in m/s, the grade in degrees, default 0) for the trim point of
/// `model` there. Throws std::invalid_argument naming --at and quoting the spec for bad text,
/// and NumericalSetupError (study/scenario.h) when the model has no trim point there.
plant::OperatingPoint operating_point_from_spec(const plant::HevModel& model,
                                                std::string_view spec);

}  // namespace hevctl::study
