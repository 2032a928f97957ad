// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/drive_quality_output.h"

#include "hevctl/report/json_util.h"

namespace hevctl::report {

nlohmann::json drive_quality_json(const sim::DriveQualityRatings& r) {
  return {{"er_pct", number(r.er_pct)},   {"dr_pct", number(r.dr_pct)},
          {"eer_pct", number(r.eer_pct)}, {"ascr_pct", number(r.ascr_pct)},
          {"iwr_pct", number(r.iwr_pct)}, {"rmsse_mps", number(r.rmsse_mps)}};
}

nlohmann::json trace_tolerance_json(const sim::TraceTolerance& t) {
  return {{"violations", t.violations},
          {"violation_time_s", number(t.violation_time_s)},
          {"short_excursions", t.short_excursions}};
}

nlohmann::json trace_energy_json(const sim::TraceEnergy& e) {
  return {{"tractive_j_per_km", number(e.tractive_j_per_km)},
          {"closed_throttle_j_per_km", number(e.closed_throttle_j_per_km)}};
}

nlohmann::json drive_quality_result_json(const sim::DriveQualityResult& r) {
  return {{"drive_quality", drive_quality_json(r.ratings)},
          {"trace_tolerance", trace_tolerance_json(r.tolerance)},
          {"energy", trace_energy_json(r.energy)}};
}

nlohmann::json drive_quality_document_json(const sim::DriveQualityResult& r,
                                           const sim::RoadLoad& road_load,
                                           const std::string& road_load_source) {
  nlohmann::json j = drive_quality_result_json(r);
  j["road_load"] = {{"f0_n", number(road_load.f0_n)},
                    {"f1_n_per_mps", number(road_load.f1_n_per_mps)},
                    {"f2_n_per_mps2", number(road_load.f2_n_per_mps2)},
                    {"test_mass_kg", number(road_load.test_mass_kg)},
                    {"source", road_load_source}};
  j["span_s"] = {number(r.start_s), number(r.end_s)};
  return j;
}

}  // namespace hevctl::report
