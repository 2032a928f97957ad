// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl linearize`: Jacobian linearization of the nonlinear models (plant::linearize).
#include "hevctl/plant/linearize.h"

#include <iostream>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/report/linearize_output.h"
#include "hevctl/study/operating_point.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

struct LinearizeOptions {
  std::string subsystem = "plant";
  std::string at = "origin";
  std::string method = "linmod";
  std::string params = "nominal";
  std::string engine_map = "idle-as-braking";
  OutputOptions output;
};

int run_linearize(const LinearizeOptions& o) {
  const plant::Subsystem subsystem = plant::subsystem_from_string(o.subsystem);
  const plant::LinearizationMethod method = plant::linearization_method_from_string(o.method);
  const plant::Parameters params = plant::parameters_from_spec(o.params);
  plant::HevOptions options;
  options.vehicle.engine_map = plant::engine_map_from_string(o.engine_map);
  const plant::HevModel model(params, options);
  const plant::OperatingPoint point = study::operating_point_from_spec(model, o.at);
  const plant::Linearization lin = plant::linearize(model, subsystem, point, method);
  const nlohmann::json j = report::linearization_json(lin, o.params, options.vehicle.engine_map);
  write_out_files(o.output.out, {{"linearize.json", j.dump(2) + "\n"}});
  if (o.output.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "subsystem  " << plant::to_string(subsystem) << " (" << lin.input_name << " -> "
              << lin.output_name << ")\n"
              << "point      " << point.label << "\n"
              << "method     " << plant::to_string(method) << "\n"
              << "G(s)     = " << lin.tf.to_string() << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_linearize(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, o] = add_command<LinearizeOptions>(
      app, run, "linearize", "Jacobian linearization of the nonlinear models", run_linearize);
  cmd.add_option("--subsystem", o.subsystem, "throttle|vehicle|plant")->capture_default_str();
  cmd.add_option("--at", o.at, "origin|trim:speed=V,grade=DEG")->capture_default_str();
  cmd.add_option("--method", o.method, "linmod|central|exact")->capture_default_str();
  cmd.add_option("--params", o.params, "nominal|lower|upper|sample:SEED|FILE.toml")
      ->capture_default_str();
  cmd.add_option("--engine-map", o.engine_map, "as-written|idle-as-braking|regenerative")
      ->capture_default_str();
  add_output_options(cmd, o.output, "linearize.json (the --json document)", Figures::kNone);
}

}  // namespace hevctl::cli
