// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The drive-quality figures of a trace (sim/drive_quality.h) as JSON, as `hevctl
// drive-quality --json` prints them at the top level and `simulate` puts them in its metrics.

#include <string>

#include <nlohmann/json.hpp>

#include "hevctl/sim/drive_quality.h"

namespace hevctl::report {

/// {"er_pct", "dr_pct", "eer_pct", "ascr_pct", "iwr_pct", "rmsse_mps"}: the SAE J2951 ratings;
/// null where a rating does not exist (its reference is zero).
nlohmann::json drive_quality_json(const sim::DriveQualityRatings& ratings);

/// {"violations", "violation_time_s", "short_excursions"}: EPA's speed-trace tolerance.
nlohmann::json trace_tolerance_json(const sim::TraceTolerance& tolerance);

/// {"tractive_j_per_km", "closed_throttle_j_per_km"}; null for a trace that covers no distance.
nlohmann::json trace_energy_json(const sim::TraceEnergy& energy);

/// {"drive_quality", "trace_tolerance", "energy"}: the three objects above, for a document's top
/// level or a "metrics" object.
nlohmann::json drive_quality_result_json(const sim::DriveQualityResult& result);

/// `hevctl drive-quality --json` (and --out DIR/drive-quality.json): drive_quality_result_json
/// with "road_load" {"f0_n", "f1_n_per_mps", "f2_n_per_mps2", "test_mass_kg", "source"} (where
/// the road load came from, `road_load_source`) and "span_s" [start, end].
nlohmann::json drive_quality_document_json(const sim::DriveQualityResult& result,
                                           const sim::RoadLoad& road_load,
                                           const std::string& road_load_source);

}  // namespace hevctl::report
