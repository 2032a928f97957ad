// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/cycles_output.h"

#include "hevctl/core/format.h"
#include "hevctl/report/json_util.h"

namespace hevctl::report {

nlohmann::json cycles_json(const std::vector<sim::CycleInfo>& cycles) {
  nlohmann::json list = nlohmann::json::array();
  for (const sim::CycleInfo& c : cycles) {
    list.push_back({{"name", c.name},
                    {"duration_s", number(c.duration_s)},
                    {"distance_m", number(c.distance_m)},
                    {"max_speed_mps", number(c.max_speed_mps)},
                    {"mean_speed_mps", number(c.mean_speed_mps)},
                    {"source", c.source}});
  }
  nlohmann::json j;
  j["cycles"] = std::move(list);
  j["conventions"] =
      "SI units; the speed is linear between the points (1 Hz; NEDC's segment ends); "
      "distance_m = the integral of the speed over [0, duration_s] (the trapezoidal rule on "
      "the 1-Hz points); mean_speed_mps = distance_m / duration_s, stops included";
  return j;
}

std::string cycles_csv(const std::vector<sim::CycleInfo>& cycles) {
  std::string out = "name,duration_s,distance_m,max_speed_mps,mean_speed_mps,source\n";
  for (const sim::CycleInfo& c : cycles) {
    std::string source;
    for (char ch : c.source) source += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    out += c.name + "," + core::format_value(c.duration_s) + "," +
           core::format_value(c.distance_m) + "," + core::format_value(c.max_speed_mps) + "," +
           core::format_value(c.mean_speed_mps) + ",\"" + source + "\"\n";
  }
  return out;
}

}  // namespace hevctl::report
