// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The result of `hevctl linearize` as its JSON document (--json, and --out DIR/linearize.json).

#include <string>

#include <nlohmann/json.hpp>

#include "hevctl/plant/linearize.h"
#include "hevctl/plant/vehicle_model.h"

namespace hevctl::report {

/// {"tf": {"num", "den"}, "ss": {"a", "b", "c", "d"}, "point": {"label", "x", "e_a_V",
/// "beta_rad"}, "method", "subsystem", "states", "input", "output", "params", "engine_map",
/// and for linmod a "note"}; `params` is the parameter set as given (nominal, FILE.toml, ...).
nlohmann::json linearization_json(const plant::Linearization& lin, const std::string& params,
                                  plant::EngineMap engine_map);

}  // namespace hevctl::report
