// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The results of `hevctl simulate` as data: the metrics.json document of one closed-loop run
// (status, metrics, solver counters, assumptions), without wall time, so that the same inputs
// always give the same bytes.

#include <nlohmann/json.hpp>

#include "hevctl/sim/closed_loop.h"
#include "hevctl/study/drive_metrics.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/simulation.h"

namespace hevctl::report {

/// The metrics of a run: IAE/ISE/ITAE, step figures and their status, control effort.
nlohmann::json run_metrics_json(const sim::ClosedLoopResult& r);

/// Adds drive_quality, trace_tolerance, energy and closed_throttle_limit to a metrics object.
void add_drive_metrics(nlohmann::json& metrics, const study::DriveMetrics& d);

/// The assumptions (study::Assumptions) as a JSON object; numbers null when not finite.
nlohmann::json assumptions_json(const study::Assumptions& assumptions);

/// metrics.json of `hevctl simulate --out` (and its --json output before the wall time is
/// added): {"status", "message"?, "metrics", "solver", "assumptions"}, serialized from the
/// result alone.
nlohmann::json simulation_json(const study::SimulationResult& result);

}  // namespace hevctl::report
