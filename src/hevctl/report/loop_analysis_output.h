// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The results of `hevctl analyze` as data: the JSON document of a loop analysis and the CSV
// files of its closed-loop step and open-loop Bode response.

#include <complex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/lti/loop_analysis.h"
#include "hevctl/study/loop_query.h"

namespace hevctl::report {

/// Poles in a fixed order: real part descending, then imaginary part descending.
std::vector<std::complex<double>> sorted_poles(std::vector<std::complex<double>> poles);

/// The JSON document of `hevctl analyze --json` (plant, controller, loop: margins, step,
/// H-inf norms, disk margin, gain limits, and the conventions).
nlohmann::json loop_analysis_json(const lti::LoopAnalysis& a);

/// `t_s,y`: the closed-loop unit-step response (study::loop_responses); only the header for an
/// unstable loop (no step).
std::string loop_step_csv(const study::LoopResponses& r);

/// `omega_rad_s,magnitude_db,phase_deg` of the loop L = C P (study::loop_responses).
std::string loop_bode_csv(const study::LoopResponses& r);

}  // namespace hevctl::report
