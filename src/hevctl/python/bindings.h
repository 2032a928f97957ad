// SPDX-License-Identifier: GPL-3.0-or-later
// What the binding sources of the Python module hevctl share: the NumericalError exception,
// JSON documents as Python objects, and the registration functions of each submodule.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "hevctl/plant/parameters.h"

namespace hevctl::python {

namespace py = pybind11;

/// hevctl.NumericalError (a RuntimeError): a numerical outcome (an unstable loop, a solver
/// failure, no H-inf controller, a run that cannot start), with the attribute `status`.
/// Created by the module's initialization.
py::handle numerical_error_type();
void init_numerical_error(py::module_& m);

/// Sets hevctl.NumericalError(message) with .status and .result as the pending Python error.
void set_numerical_error(std::string_view status, const std::string& message,
                         const py::object& result = py::none());

/// Raises hevctl.NumericalError(message) with .status = status and, when given, .result.
[[noreturn]] void raise_numerical_error(std::string_view status, const std::string& message,
                                        const py::object& result = py::none());

/// A JSON document as Python objects (dict, list, str, float, int, bool, None), through the
/// standard json module: the same values the CLI's --json prints.
py::object to_python(const nlohmann::json& document);

/// Parameters from Python: a spec string (nominal, lower, upper, sample:SEED, FILE.toml) or a
/// dict of Table 1 names (nominal values with the entries replaced, validated).
plant::Parameters parameters_of(const py::handle& params);

void register_lti(py::module_& m);
void register_robust(py::module_& m);
void register_plant(py::module_& m);
void register_study(py::module_& m);

}  // namespace hevctl::python
