// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/linearize_output.h"

#include "hevctl/plant/hev_model.h"
#include "hevctl/report/json_util.h"

namespace hevctl::report {

nlohmann::json linearization_json(const plant::Linearization& lin, const std::string& params,
                                  plant::EngineMap engine_map) {
  const plant::OperatingPoint& point = lin.point;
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
  j["method"] = plant::to_string(lin.method);
  j["subsystem"] = plant::to_string(lin.subsystem);
  j["states"] = lin.state_names;
  j["input"] = lin.input_name;
  j["output"] = lin.output_name;
  j["params"] = params;
  j["engine_map"] = plant::to_string(engine_map);
  if (lin.method == plant::LinearizationMethod::kLinmod) {
    j["note"] =
        "linmod: Simulink's default one-sided perturbation 1e-5*(1+|x|); at the origin "
        "d(gamma*sqrt(theta))/dtheta is infinite and the finite difference gives the "
        "paper's eq (27)";
  }
  return j;
}

}  // namespace hevctl::report
