// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl cycles`: the built-in drive cycles with their figures (docs/cycles.md), computed from
// the cycles' points by sim::cycle_info.
#include "hevctl/sim/cycles.h"

#include <cstdio>
#include <iostream>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/report/cycles_output.h"

namespace hevctl::cli {
namespace {

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string padded(std::string text, std::size_t width, bool right) {
  if (text.size() >= width) return text;
  const std::string pad(width - text.size(), ' ');
  return right ? pad + text : text + pad;
}

int run_cycles(const OutputOptions& o) {
  const std::vector<sim::CycleInfo> cycles = sim::cycle_infos();
  write_out_files(o.out, {{"cycles.json", report::cycles_json(cycles).dump(2) + "\n"},
                          {"cycles.csv", report::cycles_csv(cycles)}});
  if (o.json) {
    std::cout << report::cycles_json(cycles).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << padded("name", 8, false) << padded("duration s", 12, true)
            << padded("distance km", 13, true) << padded("max km/h", 10, true)
            << padded("mean km/h", 11, true) << "  source\n";
  for (const sim::CycleInfo& c : cycles) {
    std::cout << padded(c.name, 8, false) << padded(fixed(c.duration_s, 0), 12, true)
              << padded(fixed(c.distance_m / 1000.0, 3), 13, true)
              << padded(fixed(c.max_speed_mps * 3.6, 1), 10, true)
              << padded(fixed(c.mean_speed_mps * 3.6, 2), 11, true) << "  " << c.source << "\n";
  }
  std::cout << "(--profile cycle:NAME runs one; distance: the integral of the speed, linear "
               "between the points; mean: distance / duration)\n";
  return kExitOk;
}

}  // namespace

void register_cycles(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, options] = add_command<OutputOptions>(
      app, run, "cycles",
      "the built-in drive cycles (nedc, ftp75, udds, hwfet, us06, wltc3b) with their duration, "
      "distance, maximum and mean speed and regulatory source",
      run_cycles);
  add_output_options(cmd, options, "cycles.json (the --json document) and cycles.csv (the table)",
                     Figures::kNone);
}

}  // namespace hevctl::cli
