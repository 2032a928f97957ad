// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl linearize`: Jacobian linearization of the nonlinear models (plant::linearize).
#include "hevctl/plant/linearize.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/operating_point.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

using report::matrix_json;
using report::number;

namespace {

struct LinearizeOptions {
  std::string subsystem = "plant";
  std::string at = "origin";
  std::string method = "linmod";
  std::string params = "nominal";
  std::string engine_map = "idle-as-braking";
  bool json = false;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(number(m(i, k)));
    rows.push_back(row);
  }
  return rows;
}

int run_linearize(const LinearizeOptions& o) {
  const plant::Subsystem subsystem = plant::subsystem_from_string(o.subsystem);
  const plant::LinearizationMethod method = plant::linearization_method_from_string(o.method);
  const plant::Parameters params = plant::parameters_from_spec(o.params);
  plant::HevOptions options;
  options.vehicle.engine_map = plant::engine_map_from_string(o.engine_map);
  const plant::HevModel model(params, options);
  plant::OperatingPoint point;
  try {
    point = study::operating_point_from_spec(model, o.at);
  } catch (const study::NumericalSetupError& e) {
    throw NumericalFailure(e.what());
  }
  const plant::Linearization lin = plant::linearize(model, subsystem, point, method);
  nlohmann::json j;
  j["tf"] = {{"num", lin.tf.num().coefficients()}, {"den", lin.tf.den().coefficients()}};
  j["ss"] = {{"a", matrix_json(lin.ss.a())},
             {"b", matrix_json(lin.ss.b())},
             {"c", matrix_json(lin.ss.c())},
             {"d", matrix_json(lin.ss.d())}};
  nlohmann::json x = nlohmann::json::object();
  const auto& names = plant::HevModel::state_names();
  for (std::size_t i = 0; i < names.size(); ++i) x[names[i]] = number(point.x[i]);
  j["point"] = {{"label", point.label},
                {"x", x},
                {"e_a_V", number(point.u.e_a)},
                {"beta_rad", number(point.u.beta)}};
  j["method"] = plant::to_string(method);
  j["subsystem"] = plant::to_string(subsystem);
  j["states"] = lin.state_names;
  j["input"] = lin.input_name;
  j["output"] = lin.output_name;
  j["params"] = o.params;
  j["engine_map"] = o.engine_map;
  if (method == plant::LinearizationMethod::kLinmod) {
    j["note"] =
        "linmod: Simulink's default one-sided perturbation 1e-5*(1+|x|); at the origin "
        "d(gamma*sqrt(theta))/dtheta is infinite and the finite difference gives the "
        "paper's eq (27)";
  }
  if (o.json) {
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
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand("linearize", "Jacobian linearization of the nonlinear models");
  cmd->add_option("--subsystem", o->subsystem, "throttle|vehicle|plant")->capture_default_str();
  cmd->add_option("--at", o->at, "origin|trim:speed=V,grade=DEG")->capture_default_str();
  cmd->add_option("--method", o->method, "linmod|central|exact")->capture_default_str();
  cmd->add_option("--params", o->params, "nominal|lower|upper|sample:SEED|FILE.toml")
      ->capture_default_str();
  cmd->add_option("--engine-map", o->engine_map, "as-written|idle-as-braking|regenerative")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "machine-readable JSON on stdout");
  cmd->callback([o, &run] { run = [o] { return run_linearize(*o); }; });
}

}  // namespace hevctl::cli
