// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.plant: Table 1's parameter sets as dicts, linearize (linmod-compatible or at a trim
// point, as `hevctl linearize`) and trim.
#include <cmath>
#include <numbers>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/linearize.h"
#include "hevctl/plant/parameter_sets.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/plant/trim.h"
#include "hevctl/python/bindings.h"
#include "hevctl/study/operating_point.h"

namespace hevctl::python {

plant::Parameters parameters_of(const py::handle& params) {
  if (py::isinstance<py::str>(params))
    return plant::parameters_from_spec(params.cast<std::string>());
  // A dict: nominal parameters with the given entries replaced (plant::set validates names).
  plant::Parameters p = plant::nominal_parameters();
  for (const auto& [key, value] : params.cast<py::dict>()) {
    plant::set(p, key.cast<std::string>(), value.cast<double>());
  }
  plant::validate(p);
  return p;
}

namespace {

plant::HevModel model_of(const py::handle& params, const std::string& engine_map) {
  plant::HevOptions options;
  options.vehicle.engine_map = plant::engine_map_from_string(engine_map);
  return plant::HevModel(parameters_of(params), options);
}

py::dict parameters_dict(const plant::Parameters& p) {
  py::dict d;
  for (const std::string& name : plant::parameter_names()) d[name.c_str()] = plant::get(p, name);
  return d;
}

py::dict point_dict(const plant::OperatingPoint& point) {
  py::dict x;
  const auto& names = plant::HevModel::state_names();
  for (std::size_t i = 0; i < names.size(); ++i) x[names[i].c_str()] = point.x[i];
  py::dict d;
  d["label"] = point.label;
  d["x"] = x;
  d["e_a_V"] = point.u.e_a;
  d["beta_rad"] = point.u.beta;
  return d;
}

}  // namespace

void register_plant(py::module_& m) {
  m.def(
      "parameters", [](const py::object& which) { return parameters_dict(parameters_of(which)); },
      py::arg("which") = "nominal",
      "A parameter set as a dict {name: value} in SI units (Table 1; the names of "
      "parameter_table()): 'nominal', 'lower', 'upper', 'sample:SEED' or a TOML file, as "
      "--params; or a dict of overrides of the nominal set. ValueError for an unknown name or "
      "an out-of-range value.");
  m.def(
      "parameter_table",
      [] {
        py::list rows;
        for (const plant::Parameter& p : plant::parameter_table()) {
          py::dict row;
          row["symbol"] = p.symbol;
          row["description"] = p.description;
          row["unit"] = p.unit;
          row["nominal"] = p.nominal;
          row["interval"] = p.interval ? py::object(py::make_tuple(p.interval->lo, p.interval->hi))
                                       : py::object(py::none());
          row["derived"] = p.derived;
          rows.append(row);
        }
        return rows;
      },
      "Table 1: dicts with symbol, description, unit, nominal and interval (lo, hi) or None.");

  py::class_<plant::Linearization>(m, "Linearization", "A Jacobian linearization.")
      .def_readonly("ss", &plant::Linearization::ss, "the StateSpace")
      .def_readonly("tf", &plant::Linearization::tf, "its TransferFunction")
      .def_readonly("states", &plant::Linearization::state_names, "state names with units")
      .def_readonly("input", &plant::Linearization::input_name, "e.g. 'e_a [V]'")
      .def_readonly("output", &plant::Linearization::output_name, "e.g. 'V [m/s]'")
      .def_property_readonly(
          "point", [](const plant::Linearization& l) { return point_dict(l.point); },
          "the operating point: label, x (state values), e_a_V, beta_rad")
      .def_property_readonly(
          "method", [](const plant::Linearization& l) { return plant::to_string(l.method); },
          "linmod | central | exact")
      .def_property_readonly(
          "subsystem", [](const plant::Linearization& l) { return plant::to_string(l.subsystem); },
          "throttle | vehicle | plant");

  m.def(
      "linearize",
      [](const std::string& subsystem, const std::string& at, const std::string& method,
         const py::object& params, const std::string& engine_map) {
        const plant::Subsystem s = plant::subsystem_from_string(subsystem);
        const plant::LinearizationMethod lm = plant::linearization_method_from_string(method);
        const plant::HevModel model = model_of(params, engine_map);
        const plant::OperatingPoint point = study::operating_point_from_spec(model, at);
        return plant::linearize(model, s, point, lm);
      },
      py::arg("subsystem") = "plant", py::arg("at") = "origin", py::arg("method") = "linmod",
      py::arg("params") = "nominal", py::arg("engine_map") = "idle-as-braking",
      "Jacobian linearization (hevctl linearize): subsystem throttle (e_a [V] -> theta [rad]), "
      "vehicle (theta [rad] -> V [m/s]) or plant (e_a -> V); at 'origin' or "
      "'trim:speed=V,grade=DEG' (m/s, degrees); method linmod (Simulink's one-sided "
      "perturbation: eq 27 at the origin), central or exact. Returns a Linearization. "
      "NumericalError('setup_failed') when there is no trim point.");
  m.def(
      "trim",
      [](double speed, double grade_deg, const py::object& params, const std::string& engine_map) {
        const plant::HevModel model = model_of(params, engine_map);
        const plant::TrimResult t = plant::trim(model, speed, grade_deg * std::numbers::pi / 180.0);
        py::dict d;
        d["status"] = plant::to_string(t.status);
        d["message"] = t.message;
        d["speed_mps"] = t.speed;
        d["grade_rad"] = t.grade;
        d["required_force_N"] = t.required_force;
        d["min_force_N"] = t.min_force;
        d["max_force_N"] = t.max_force;
        d["feasible_grades_rad"] = t.grades.empty
                                       ? py::object(py::none())
                                       : py::object(py::make_tuple(t.grades.lo, t.grades.hi));
        plant::OperatingPoint point = plant::origin_point();
        if (t.feasible()) point = plant::trim_point(t);
        d["point"] = point_dict(point);
        if (!t.feasible()) raise_numerical_error(d["status"].cast<std::string>(), t.message, d);
        return d;
      },
      py::arg("speed"), py::arg("grade") = 0.0, py::arg("params") = "nominal",
      py::arg("engine_map") = "idle-as-braking",
      "The steady state at speed V (m/s) on the grade (degrees): a dict with the forces (N), "
      "the feasible grades (rad) and the operating point (states, e_a in V). Raises "
      "NumericalError ('closed_throttle_too_strong', 'wide_open_too_weak') with the dict "
      "attached when no throttle angle holds the speed.");
}

}  // namespace hevctl::python
