// SPDX-License-Identifier: GPL-3.0-or-later
// The extension hevctl._core: NumericalError, the translation of hevctl's exceptions, and the
// submodules lti, robust, plant (hevctl/__init__.py re-exports them as hevctl.lti, ...), and the
// command-level functions and their result classes.
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

#include "hevctl/python/bindings.h"
#include "hevctl/report/reproduce_output.h"
#include "hevctl/study/scenario.h"

namespace hevctl::python {

namespace {

PyObject* numerical_error = nullptr;  // owned by the module (a new reference kept for good)

}  // namespace

py::handle numerical_error_type() { return numerical_error; }

void set_numerical_error(std::string_view status, const std::string& message,
                         const py::object& result) {
  py::object exc = py::handle(numerical_error)(message);
  exc.attr("status") = std::string(status);
  exc.attr("result") = result;
  PyErr_SetObject(numerical_error, exc.ptr());
}

void init_numerical_error(py::module_& m) {
  numerical_error = PyErr_NewExceptionWithDoc(
      "hevctl.NumericalError",
      "A numerical outcome, not bad input: an unstable closed loop, a step response that does "
      "not settle, a solver failure, no H-inf controller in the gamma range, a simulation that "
      "cannot start or diverges. `status` names it (as the CLI's JSON does: 'unstable', "
      "'not_settled', 'solver_failure', 'no_solution', 'infeasible_start', ...); `result`, "
      "when not None, is what was computed anyway. The CLI exits 1 for the same cases.",
      PyExc_RuntimeError, nullptr);
  if (numerical_error == nullptr) throw py::error_already_set();
  m.add_object("NumericalError", py::handle(numerical_error).inc_ref());
}

void raise_numerical_error(std::string_view status, const std::string& message,
                           const py::object& result) {
  set_numerical_error(status, message, result);
  throw py::error_already_set();
}

py::object to_python(const nlohmann::json& document) {
  static const py::object& loads = *new py::object(py::module_::import("json").attr("loads"));
  return loads(document.dump());
}

std::string repr_of(std::string_view name,
                    std::initializer_list<std::pair<const char*, py::object>> fields) {
  std::string out(name);
  out += "(";
  const char* separator = "";
  for (const auto& [key, value] : fields) {
    out += separator;
    out += key;
    out += "=";
    out += py::repr(value).cast<std::string>();
    separator = ", ";
  }
  return out + ")";
}

}  // namespace hevctl::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace hevctl::python;
  m.doc() =
      "hevctl's C++ core: LTI analysis (lti), robust control (robust), the paper's plant "
      "(plant), and the nonlinear closed loop (simulate, montecarlo, reproduce). Import the "
      "package `hevctl`, not this module.";
  m.attr("__version__") = HEVCTL_VERSION;
  init_numerical_error(m);
  // A scenario that cannot be set up numerically (the inner PI cannot be tuned, no trim
  // point): the CLI's exit 1.
  // pybind11's translator type takes the std::exception_ptr by value.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hevctl::study::NumericalSetupError& e) {
      set_numerical_error("setup_failed", e.what());
    } catch (const hevctl::report::ReproduceFailure& e) {
      set_numerical_error("reproduce_failed", e.what());
    }
  });
  py::module_ lti = m.def_submodule("lti", "Linear time-invariant systems (hevctl::lti)");
  register_lti(lti);
  py::module_ robust = m.def_submodule("robust", "Robust control (hevctl::robust)");
  register_robust(robust);
  py::module_ plant = m.def_submodule("plant", "The paper's plant (hevctl::plant)");
  register_plant(plant);
  register_analysis(m);
  register_study(m);
}
