// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl drive-quality`: SAE J2951 ratings, EPA's speed-trace tolerance and the energy per km
// of a recorded trace against its cycle (sim/drive_quality.h, docs/drive-quality.md).
#include "hevctl/sim/drive_quality.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <variant>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/report/drive_quality_output.h"
#include "hevctl/sim/cycles.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

struct DriveQualityCliOptions {
  std::string cycle;
  std::string trace;
  std::string f0;  // empty: the vehicle model's (Table 1 nominal)
  std::string f1;
  std::string f2;
  std::string test_mass;
  double max_samples = core::kMaxDriveQualitySamples;
  OutputOptions output;
};

std::optional<double> parse_number(const std::string& text, const char* flag) {
  if (text.empty()) return std::nullopt;
  const std::optional<double> x = study::finite_number(text);
  if (!x) throw std::invalid_argument(std::string(flag) + " '" + text + "': not a finite number");
  return x;
}

sim::SpeedTrace to_trace(const sim::ReferenceProfile& profile) {
  const auto& shape = std::get<sim::PiecewiseLinear>(profile.shape());
  return {shape.x(), shape.y()};
}

// A file when the argument names one (or looks like a path), else a built-in cycle name.
struct Target {
  sim::SpeedTrace trace;
  std::string description;
};
Target resolve_cycle(const std::string& spec) {
  const std::filesystem::path path(spec);
  std::error_code ec;
  if (std::filesystem::exists(path, ec) || spec.find('/') != std::string::npos ||
      path.extension() == ".csv") {
    sim::SpeedKnots k = sim::read_speed_csv(path, "v_ref");  // streamed, moved, not copied
    return {{std::move(k.t), std::move(k.v)}, "file " + spec};
  }
  sim::DriveCycle cycle{};
  try {
    cycle = sim::parse_drive_cycle(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--cycle '" + core::excerpt(spec) + "': not a file, and " +
                                e.what());
  }
  return {to_trace(sim::drive_cycle(cycle)), "cycle " + spec};
}

// A rating to 0.001 %, the digits a J2951 report carries (rounding noise below them prints 0).
std::string pct(double x) {
  if (!std::isfinite(x)) return core::format_number(x);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f %%", std::abs(x) < 5e-4 ? 0.0 : x);
  return buffer;
}

int run_drive_quality(const DriveQualityCliOptions& o) {
  sim::RoadLoad road_load = sim::road_load_from_parameters(plant::nominal_parameters());
  const bool defaults = o.f0.empty() && o.f1.empty() && o.f2.empty() && o.test_mass.empty();
  if (auto x = parse_number(o.f0, "--f0")) road_load.f0_n = *x;
  if (auto x = parse_number(o.f1, "--f1")) road_load.f1_n_per_mps = *x;
  if (auto x = parse_number(o.f2, "--f2")) road_load.f2_n_per_mps2 = *x;
  if (auto x = parse_number(o.test_mass, "--test-mass")) road_load.test_mass_kg = *x;
  sim::validate(road_load);
  const Target target = resolve_cycle(o.cycle);
  const sim::SpeedTrace driven = sim::read_speed_trace_csv(o.trace);
  sim::DriveQualityOptions options;
  options.max_samples = o.max_samples;
  const sim::DriveQualityResult r = sim::drive_quality(target.trace, driven, road_load, options);

  const nlohmann::json j = report::drive_quality_document_json(
      r, road_load, defaults ? "vehicle model, Table 1 nominal" : "given");
  write_out_files(o.output.out, {{"drive-quality.json", j.dump(2) + "\n"}});
  if (o.output.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const sim::DriveQualityOptions dq;
  std::cout << "target     " << target.description << " (" << core::format_number(r.start_s)
            << " to " << core::format_number(r.end_s) << " s)\n"
            << "trace      " << o.trace << " (" << driven.t.size() << " samples)\n"
            << "road load  F0 = " << core::format_number(road_load.f0_n, 6, " N")
            << ", F1 = " << core::format_number(road_load.f1_n_per_mps, 6, " N/(m/s)")
            << ", F2 = " << core::format_number(road_load.f2_n_per_mps2, 6, " N/(m/s)^2")
            << ", test mass " << core::format_number(road_load.test_mass_kg, 6, " kg")
            << (defaults ? " (vehicle model, Table 1 nominal)" : "") << "\n"
            << "SAE J2951  (" << r.samples << " samples at 10 Hz, " << dq.smoothing_samples
            << "-sample centred average, standstill below "
            << core::format_number(dq.standstill_speed_mps, 3, " m/s") << ")\n"
            << "  ER     " << pct(r.ratings.er_pct) << "   energy rating\n"
            << "  DR     " << pct(r.ratings.dr_pct) << "   distance rating\n"
            << "  EER    " << pct(r.ratings.eer_pct) << "   energy economy rating\n"
            << "  ASCR   " << pct(r.ratings.ascr_pct) << "   absolute speed change rating\n"
            << "  IWR    " << pct(r.ratings.iwr_pct) << "   inertial work rating\n"
            << "  RMSSE  " << core::format_number(r.ratings.rmsse_mps, 4, " m/s")
            << "   root-mean-square speed error\n"
            << "EPA trace tolerance (2 mph, +/-1 s): " << r.tolerance.violations
            << " violation(s) of >= 2 s, "
            << core::format_number(r.tolerance.violation_time_s, 6, " s") << " in all; "
            << r.tolerance.short_excursions << " short excursion(s) (< 2 s, allowed)\n"
            << "energy     tractive "
            << core::format_number(r.energy.tractive_j_per_km / 1000.0, 5, " kJ/km")
            << ", closed throttle "
            << core::format_number(r.energy.closed_throttle_j_per_km / 1000.0, 5, " kJ/km") << "\n";
  return kExitOk;
}

}  // namespace

void register_drive_quality(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, o] = add_command<DriveQualityCliOptions>(
      app, run, "drive-quality", "SAE J2951 ratings and EPA trace tolerance of a driven trace",
      run_drive_quality);
  cmd.add_option("--cycle", o.cycle, "the target: a CSV file t,v_ref (s, m/s) or a cycle name")
      ->required();
  cmd.add_option("--trace", o.trace, "the driven trace: a CSV file t,v (s, m/s)")->required();
  cmd.add_option("--f0", o.f0, "road load F0, N (default: mu m g of Table 1 nominal)");
  cmd.add_option("--f1", o.f1, "road load F1, N/(m/s) (default: b_w / r_tire)");
  cmd.add_option("--f2", o.f2, "road load F2, N/(m/s)^2 (default: alpha)");
  cmd.add_option("--test-mass", o.test_mass, "test mass, kg (default: m)");
  cmd.add_option("--max-samples", o.max_samples,
                 "the most grid points the evaluation may take (0.01 s over the traces' span, "
                 "about 24 bytes each; docs/cli.md, Limits)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_output_options(cmd, o.output, "drive-quality.json (the --json document)", Figures::kNone);
}

}  // namespace hevctl::cli
