// SPDX-License-Identifier: GPL-3.0-or-later
// What the binding sources of the Python module hevctl share: the NumericalError exception,
// JSON documents as Python objects, systems and controllers from Python arguments, numpy
// arrays from vectors, the typed result objects' plumbing (read-only fields of a study struct,
// the Mapping over the --json document, __repr__), and the registration functions of each
// submodule.
#pragma once

#include <complex>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "hevctl/lti/disk_margin.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/study/controller_spec.h"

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

/// A system argument: a TransferFunction, a StateSpace (SISO), a number (a static gain) or a
/// string (the CLI's grammar: paper:NAME, gain:K, a transfer function; study::resolve_system,
/// whose messages name `what`). py::type_error for anything else.
lti::TransferFunction transfer_function_of(const py::handle& sys, const char* what = "sys");
/// A StateSpace as it is, else ss(transfer_function_of(sys, what)).
lti::StateSpace state_space_of(const py::handle& sys, const char* what = "sys");

/// A controller argument: a string in the CLI's controller grammar (study::parse_controller_spec:
/// a controller file, pid, ... too), or a system (transfer_function_of) used as it is and
/// labelled by its text (study::lti_controller_spec).
study::ControllerSpec controller_spec_of(const py::handle& controller, const char* what);
/// The transfer function of controller_spec_of (study::controller_transfer_function).
lti::TransferFunction controller_transfer_function_of(const py::handle& controller,
                                                      const char* what);
/// How a system or controller argument is named in a document: the string as given, else
/// the system's text (transfer_function_of(sys).to_string()).
std::string label_of(const py::handle& sys);

/// A vector as a new 1-D numpy array that owns its data (moved in, not copied again).
template <typename T>
py::array_t<T> to_numpy(std::vector<T> v) {
  auto* owner = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({owner->size()}, {sizeof(T)}, owner->data(), free_when_done);
}

/// Poles and zeros (rad/s) as a complex128 array.
py::array_t<std::complex<double>> complex_array(std::vector<std::complex<double>> v);

/// lti.disk_margin's dict: alpha, frequency_rad_s, gain_min, gain_max, phase_margin_deg, skew,
/// closed_loop_stable, message.
py::dict disk_margin_dict(const lti::DiskMargin& d);

/// "Name(key=repr(value), ...)": the __repr__ of a result object.
std::string repr_of(std::string_view name,
                    std::initializer_list<std::pair<const char*, py::object>> fields);

/// A command's result as Python holds it: the study struct the CLI prints from, and the
/// command's --json document as Python objects (to_python).
template <typename Study>
struct Documented {
  Study study;
  py::object document;
};

template <typename Study>
const Study& study_of(const Documented<Study>& r) {
  return r.study;
}

template <typename T>
struct MemberOf;
template <typename Class, typename T>
struct MemberOf<T Class::*> {
  using Owner = Class;
  using Type = T;
};

/// The projection of a Documented<Study> on one member of its study, for Fields and
/// OptionalFields: &study_part<&Study::member>.
template <auto Member>
const typename MemberOf<decltype(Member)>::Type& study_part(
    const Documented<typename MemberOf<decltype(Member)>::Owner>& r) {
  return r.study.*Member;
}

/// Read-only properties of a result class that are members of one part of it (`part`
/// projects the result on it: the study struct, or a struct inside it):
/// Fields<R, HinfDesign>(cls, part).add("gamma", &HinfDesign::gamma, "doc") exposes
/// part(r).gamma. Values convert as pybind11 converts them (std::optional: None); bound
/// classes (TransferFunction, StateSpace, Statistics, ...) are views that keep the result alive.
template <typename Result, typename Part>
class Fields {
 public:
  using Projection = const Part& (*)(const Result&);
  Fields(py::class_<Result>& cls, Projection part) : cls_(cls), part_(part) {}

  template <typename T>
  Fields& add(const char* name, T Part::*field, const char* doc) {
    cls_.def_property_readonly(
        name, [part = part_, field](const Result& r) -> const T& { return part(r).*field; }, doc);
    return *this;
  }

 private:
  py::class_<Result>& cls_;
  Projection part_;
};

/// Fields of a part a result may lack (std::optional): each property is None when the part is
/// absent.
template <typename Result, typename Part>
class OptionalFields {
 public:
  using Projection = const std::optional<Part>& (*)(const Result&);
  OptionalFields(py::class_<Result>& cls, Projection part) : cls_(cls), part_(part) {}

  template <typename T>
  OptionalFields& add(const char* name, T Part::*field, const char* doc) {
    cls_.def_property_readonly(
        name,
        [part = part_, field](const Result& r) -> py::object {
          const std::optional<Part>& p = part(r);
          if (!p) return py::none();
          return py::cast((*p).*field);
        },
        doc);
    return *this;
  }

 private:
  py::class_<Result>& cls_;
  Projection part_;
};

/// A result object read as the dict its command returned: obj["key"], `in`, iter, len, keys(),
/// items(), values(), get() and == delegate to the Python dict Result::*mapping (the --json
/// document, or what the function returned before it returned objects). hevctl/__init__.py
/// registers such classes as collections.abc.Mapping.
template <typename Result>
void def_mapping(py::class_<Result>& cls, py::object Result::*mapping) {
  auto doc = [mapping](const Result& r) -> const py::object& { return r.*mapping; };
  cls.def("__getitem__",
          [doc](const Result& r, const py::object& key) -> py::object { return doc(r)[key]; })
      .def("__contains__",
           [doc](const Result& r, const py::object& key) { return doc(r).contains(key); })
      .def("__iter__", [doc](const Result& r) { return py::iter(doc(r)); })
      .def("__len__", [doc](const Result& r) { return py::len(doc(r)); })
      .def(
          "keys", [doc](const Result& r) { return doc(r).attr("keys")(); },
          "the document's keys (a dict view)")
      .def(
          "items", [doc](const Result& r) { return doc(r).attr("items")(); },
          "the document's (key, value) pairs (a dict view)")
      .def(
          "values", [doc](const Result& r) { return doc(r).attr("values")(); },
          "the document's values (a dict view)")
      .def(
          "get",
          [doc](const Result& r, const py::object& key, const py::object& fallback) {
            return doc(r).attr("get")(key, fallback);
          },
          py::arg("key"), py::arg("default") = py::none(),
          "the document's value at key, or default")
      .def("__eq__", [doc](const Result& r, const py::object& other) {
        if (py::isinstance<Result>(other)) return doc(r).equal(doc(other.cast<const Result&>()));
        return doc(r).equal(other);
      });
}

void register_lti(py::module_& m);
void register_robust(py::module_& m);
void register_plant(py::module_& m);
void register_analysis(py::module_& m);
void register_study(py::module_& m);

}  // namespace hevctl::python
