// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The results of `hevctl hinf` as data: controller.json (the problem, the trace, the
// controller, its certificate, the paper's eq (56) check) and iterations.csv. Wall times are
// not in either: `hevctl hinf --json` adds them to stdout and --out writes timings.json.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/study/hinf_design.h"

namespace hevctl::report {

/// controller.json; z_names are the augmented plant's performance channels (robust::augw).
nlohmann::json hinf_json(const study::HinfProblem& problem, const study::HinfDesign& design,
                         const std::vector<std::string>& z_names,
                         const study::PaperHinfCheck& paper);

/// iterations.csv: `iteration,vartheta,gamma,feasible,verdict` (hinfopt) or
/// `iteration,gamma,feasible,verdict` (bisection), numbers to 17 significant digits.
std::string hinf_iterations_csv(const study::HinfProblem& problem, const study::HinfDesign& design);

}  // namespace hevctl::report
