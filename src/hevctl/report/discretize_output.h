// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The result of `hevctl discretize` as its JSON document (--json, and --out DIR/discretize.json).

#include <nlohmann/json.hpp>

#include "hevctl/study/controller_discretization.h"

namespace hevctl::report {

/// {"controller": {"spec", "num", "den", "realization"}, "ss": {"a", "b", "c", "d"}, "nstates",
/// "sample_period", "method", "prewarp_rad_s" (null without), "dcgain", "continuous_dcgain",
/// "poles", "stable", "conventions"}.
nlohmann::json discretize_json(const study::ControllerDiscretization& r);

}  // namespace hevctl::report
