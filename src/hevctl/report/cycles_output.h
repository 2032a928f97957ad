// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The built-in drive cycles' figures (sim::cycle_infos) as `hevctl cycles` writes them: the
// JSON document (--json, --out DIR/cycles.json) and the table as CSV (--out DIR/cycles.csv).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hevctl/sim/cycles.h"

namespace hevctl::report {

/// {"cycles": [{"name", "duration_s", "distance_m", "max_speed_mps", "mean_speed_mps",
/// "source"}, ...], "conventions"}.
nlohmann::json cycles_json(const std::vector<sim::CycleInfo>& cycles);

/// name,duration_s,distance_m,max_speed_mps,mean_speed_mps,source: one row a cycle, numbers
/// as the shortest text that reads back exactly, the source quoted (RFC 4180).
std::string cycles_csv(const std::vector<sim::CycleInfo>& cycles);

}  // namespace hevctl::report
