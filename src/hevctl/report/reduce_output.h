// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The result of `hevctl reduce` as data: the --json document and the controller file of
// --out DIR/controller.json (the document with the reduced controller's "realization").

#include <nlohmann/json.hpp>

#include "hevctl/study/reduction_study.h"

namespace hevctl::report {

/// {"controller": {"spec", "num", "den", "order", "dcgain"}, "method", "order", "num", "den",
/// "dcgain", the method's working (routh: "routh_table"; hutton-friedland: "alpha", "beta",
/// "feedthrough"; balanced: "hankel_singular_values", "error_bound", "unstable_states",
/// "stable_order", "message"), "plant", "closed_loop", "closed_loop_full_controller",
/// "kharitonov", "paper" (eq 56 by the Routh table), "conventions"}.
nlohmann::json reduce_json(const study::ReductionStudy& study);

/// reduce_json with the top-level "realization" (report::realization_json).
nlohmann::json reduce_controller_file_json(const study::ReductionStudy& study);

}  // namespace hevctl::report
