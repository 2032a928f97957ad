// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.robust: mixed-sensitivity H-inf synthesis (mixsyn with the hinfopt trace, hinfsyn,
// augw), Kharitonov and interval plants. The documents are the CLI's (report::hinf_json,
// report::kharitonov_documents).
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hevctl/lti/polynomial.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/python/bindings.h"
#include "hevctl/report/hinf_output.h"
#include "hevctl/report/kharitonov_output.h"
#include "hevctl/robust/hinf.h"
#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/interval_polynomial.h"
#include "hevctl/study/hinf_design.h"
#include "hevctl/study/kharitonov_study.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::python {

namespace {

// A system given as a spec string (the CLI's grammar), a TransferFunction (used as it is,
// labelled by its text: never printed and parsed back) or None (a weight left out).
study::SystemChoice system_of(const py::handle& sys) {
  if (sys.is_none()) return {"none", std::nullopt};
  if (py::isinstance<py::str>(sys)) return {sys.cast<std::string>(), std::nullopt};
  const auto g = sys.cast<lti::TransferFunction>();
  return {g.to_string(), g};
}

std::optional<double> optional_number(const py::handle& x) {
  if (x.is_none()) return std::nullopt;
  return x.cast<double>();
}

py::dict certificate_dict(const robust::HinfCertificate& c) {
  py::dict d;
  d["closed_loop_stable"] = c.closed_loop_stable;
  d["spectral_abscissa"] = c.spectral_abscissa;
  d["closed_loop_norm"] = c.closed_loop_norm;
  d["channel_norms"] = c.channel_norms;
  return d;
}

// The outcome of mixsyn: the design, its trace and the CLI's document.
struct MixsynResult {
  study::HinfDesign design;
  std::vector<std::string> z_names;
  py::object document;
};

void register_hinf(py::module_& m) {
  py::class_<MixsynResult>(m, "MixsynResult", R"doc(
A mixed-sensitivity design (mixsyn): the controller K (a StateSpace), gamma, the scaling
vartheta = 1/gamma (hinfopt), the iteration trace (hinfopt's bisection on vartheta, or the
bisection on gamma), the independent certificate, and `json`, the document `hevctl hinf
--json` prints (without its wall times).)doc")
      .def_property_readonly(
          "K", [](const MixsynResult& r) { return r.design.controller; },
          "the controller, a StateSpace (speed error -> armature voltage for the paper's loop)")
      .def_property_readonly(
          "gamma", [](const MixsynResult& r) { return r.design.gamma; },
          "the achieved bound on ||[W1 S; W2 K S; W3 T]||inf")
      .def_property_readonly(
          "vartheta", [](const MixsynResult& r) { return r.design.scaling; },
          "1/gamma (the hinfopt scaling of eq 54)")
      .def_property_readonly(
          "best_iteration", [](const MixsynResult& r) { return r.design.best_iteration; },
          "1-based index of the best feasible trace row")
      .def_property_readonly(
          "status", [](const MixsynResult& r) { return std::string(to_string(r.design.status)); },
          "ok | assumption_failed | no_solution")
      .def_property_readonly(
          "message", [](const MixsynResult& r) { return r.design.message; }, "why, if not ok")
      .def_property_readonly(
          "trace",
          [](const MixsynResult& r) {
            py::list rows;
            for (const study::HinfTraceRow& t : r.design.trace) {
              py::dict row;
              row["iteration"] = t.iteration;
              row["value"] = t.value;
              row["feasible"] = t.feasible;
              row["info"] = std::string(robust::to_string(t.info));
              rows.append(row);
            }
            return rows;
          },
          "the iterations: dicts with iteration, value (vartheta for hinfopt, gamma for "
          "bisection), feasible, info")
      .def_property_readonly(
          "certificate",
          [](const MixsynResult& r) { return certificate_dict(r.design.certificate); },
          "closed_loop_stable, spectral_abscissa (1/s), closed_loop_norm, channel_norms")
      .def_property_readonly(
          "z_names", [](const MixsynResult& r) { return r.z_names; }, "the weighted outputs")
      .def_readonly("json", &MixsynResult::document, "the hevctl hinf --json document")
      .def_property_readonly(
          "elapsed_s", [](const MixsynResult& r) { return r.design.elapsed_s; },
          "wall time of the synthesis, s");

  m.def(
      "mixsyn",
      [](const py::object& g, const py::object& w1, const py::object& w2, const py::object& w3,
         const std::string& method, const py::object& tol, const py::object& gamma_min,
         const py::object& gamma_max) {
        study::HinfQuery q;
        q.plant = system_of(g);
        q.w1 = system_of(w1);
        q.w2 = system_of(w2);
        q.w3 = system_of(w3);
        q.method = study::hinf_method_from_string(method);
        q.tol = optional_number(tol);
        q.gamma_min = optional_number(gamma_min);
        q.gamma_max = optional_number(gamma_max);
        const study::HinfProblem p = study::hinf_problem(q);
        MixsynResult out;
        study::PaperHinfCheck paper;
        {
          const py::gil_scoped_release release;
          out.z_names = robust::augw(p.g, p.weights).z_names;
          out.design = study::synthesize(p);
          paper = study::paper_hinf_check();
        }
        out.document = to_python(report::hinf_json(p, out.design, out.z_names, paper));
        if (out.design.status != robust::HinfStatus::kOk) {
          const std::string status(robust::to_string(out.design.status));
          const std::string message = out.design.message;
          raise_numerical_error(status, message, py::cast(std::move(out)));
        }
        return out;
      },
      py::arg("G") = "paper:G_N", py::arg("w1") = "paper:W1", py::arg("w2") = "paper:W2",
      py::arg("w3") = "paper:W3", py::arg("method") = "hinfopt", py::arg("tol") = py::none(),
      py::arg("gamma_min") = py::none(), py::arg("gamma_max") = py::none(),
      "Mixed-sensitivity H-inf synthesis min ||[W1 S; W2 K S; W3 T]||inf (hevctl hinf): G and "
      "the weights as TransferFunctions or the CLI's specs (paper:G_N, paper:W1, ...; None or "
      "'none' drops a weight). method 'hinfopt' (the legacy MATLAB bisection on vartheta = "
      "1/gamma, as the paper; tol 0.01) or 'bisection' (on gamma; tol 1e-3). Returns a "
      "MixsynResult; raises NumericalError ('no_solution', 'assumption_failed') with the "
      "result attached, ValueError for bad input (the CLI's message).");

  py::class_<robust::HinfResult>(m, "HinfsynResult", R"doc(
The result of hinfsyn: K, gamma, every gamma trial and the certificate.)doc")
      .def_readonly("K", &robust::HinfResult::controller, "the controller (a StateSpace)")
      .def_readonly("gamma", &robust::HinfResult::gamma, "best feasible gamma")
      .def_property_readonly(
          "status", [](const robust::HinfResult& r) { return std::string(to_string(r.status)); },
          "ok | assumption_failed | no_solution")
      .def_readonly("message", &robust::HinfResult::message, "why, if not ok")
      .def_property_readonly(
          "iterations",
          [](const robust::HinfResult& r) {
            py::list rows;
            for (const robust::GammaTrial& t : r.iterations) {
              py::dict row;
              row["gamma"] = t.gamma;
              row["feasible"] = t.feasible;
              row["info"] = std::string(robust::to_string(t.info));
              rows.append(row);
            }
            return rows;
          },
          "every SB10FD trial: dicts with gamma, feasible, info")
      .def_property_readonly(
          "certificate",
          [](const robust::HinfResult& r) { return certificate_dict(r.certificate); },
          "closed_loop_stable, spectral_abscissa (1/s), closed_loop_norm, channel_norms")
      .def_readonly("elapsed_s", &robust::HinfResult::elapsed_s, "wall time, s");

  m.def(
      "hinfsyn",
      [](const lti::StateSpace& p, int nmeas, int ncon, double gamma_min, double gamma_max,
         double tol) {
        robust::HinfOptions o;
        o.gamma_min = gamma_min;
        o.gamma_max = gamma_max;
        o.tol = tol;
        robust::HinfResult r;
        {
          const py::gil_scoped_release release;
          r = robust::hinfsyn(p, ncon, nmeas, o);
        }
        if (r.status != robust::HinfStatus::kOk) {
          const std::string status(robust::to_string(r.status));
          const std::string message = r.message;
          raise_numerical_error(status, message, py::cast(std::move(r)));
        }
        return r;
      },
      py::arg("P"), py::arg("nmeas"), py::arg("ncon"), py::arg("gamma_min") = 0.0,
      py::arg("gamma_max") = std::numeric_limits<double>::infinity(), py::arg("tol") = 1e-3,
      "H-inf synthesis on a generalized plant P (python-control's argument order: nmeas "
      "measurements, ncon controls, the last of P's outputs and inputs), gamma bisection with "
      "SLICOT SB10FD. Returns an HinfsynResult; raises NumericalError when no gamma works.");

  m.def(
      "augw",
      [](const py::object& g, const py::object& w1, const py::object& w2, const py::object& w3) {
        robust::MixsynWeights w;
        if (!w1.is_none()) w.w1 = w1.cast<lti::TransferFunction>();
        if (!w2.is_none()) w.w2 = w2.cast<lti::TransferFunction>();
        if (!w3.is_none()) w.w3 = w3.cast<lti::TransferFunction>();
        const robust::AugmentedPlant a = robust::augw(g.cast<lti::TransferFunction>(), w);
        return py::make_tuple(a.p, a.nz, a.z_names);
      },
      py::arg("G"), py::arg("w1") = py::none(), py::arg("w2") = py::none(),
      py::arg("w3") = py::none(),
      "The augmented plant of mixed sensitivity (MATLAB/python-control augw): (P, nz, z_names) "
      "with one measurement and one control, for hinfsyn(P, 1, 1).");
}

void register_kharitonov(py::module_& m) {
  m.def(
      "kharitonov",
      [](const std::string& paper_case, const std::vector<double>& lower,
         const std::vector<double>& upper, const py::object& plant, const py::object& controller,
         bool max_gain, int sweep_points) {
        study::KharitonovQuery q;
        if (!paper_case.empty()) q.paper_case = study::parse_kharitonov_case(paper_case);
        if (!lower.empty()) q.lower = lower;
        if (!upper.empty()) q.upper = upper;
        // A plant or controller as text (the CLI's grammar) or as a TransferFunction object.
        if (py::isinstance<py::str>(plant)) {
          if (!plant.cast<std::string>().empty()) {
            q.plant = study::parse_kharitonov_plant(plant.cast<std::string>());
          }
        } else if (!plant.is_none()) {
          const auto g = plant.cast<lti::TransferFunction>();
          q.plant = study::KharitonovPlant{
              robust::IntervalPlant(robust::IntervalPolynomial::point(g.num()),
                                    robust::IntervalPolynomial::point(g.den())),
              false};
        }
        if (py::isinstance<py::str>(controller)) {
          if (!controller.cast<std::string>().empty()) {
            q.controller = study::parse_controller_spec(controller.cast<std::string>());
          }
        } else if (!controller.is_none()) {
          const auto c = controller.cast<lti::TransferFunction>();
          q.controller = study::lti_controller_spec(c, c.to_string());
        }
        q.max_gain = max_gain;
        q.sweep_points = sweep_points;
        nlohmann::json j;
        {
          const py::gil_scoped_release release;
          j = report::kharitonov_documents(study::kharitonov_study(q)).json;
        }
        return to_python(j);
      },
      py::kw_only(), py::arg("case") = "", py::arg("lower") = std::vector<double>{},
      py::arg("upper") = std::vector<double>{}, py::arg("plant") = py::none(),
      py::arg("controller") = py::none(), py::arg("max_gain") = false,
      py::arg("sweep_points") = 101,
      "Interval-polynomial robust stability (hevctl kharitonov): exactly one of case "
      "('paper:1', 'paper:2', 'paper:3': the paper's Sec. 5.3), lower/upper (coefficient "
      "bounds a_n..a_0), or plant ('paper:G_interval' or a fixed plant) with a controller "
      "('gain:K', 'paper:C_hinf', a transfer function). Returns the document `hevctl "
      "kharitonov --json` prints (a dict; robustly_stable is the verdict). ValueError for "
      "bad input, with the CLI's message.");
  m.def(
      "kharitonov_polynomials",
      [](const std::vector<double>& lower, const std::vector<double>& upper) {
        const robust::KharitonovAnalysis a =
            robust::kharitonov_analysis(robust::IntervalPolynomial(lower, upper));
        py::list polys;
        for (const lti::Polynomial& p : a.polynomials) polys.append(p.coefficients());
        return py::make_tuple(polys, std::vector<bool>(a.hurwitz.begin(), a.hurwitz.end()),
                              a.robustly_stable);
      },
      py::arg("lower"), py::arg("upper"),
      "The four Kharitonov polynomials of the interval polynomial [lower, upper] (coefficients "
      "highest power first): (polynomials, hurwitz flags, robustly_stable).");

  py::class_<robust::IntervalPlant>(m, "IntervalPlant", R"doc(
An interval plant N(s)/D(s) with independent coefficient intervals (numerator and denominator
bounds highest power first).)doc")
      .def(py::init([](const std::vector<double>& num_lower, const std::vector<double>& num_upper,
                       const std::vector<double>& den_lower, const std::vector<double>& den_upper) {
             return robust::IntervalPlant(robust::IntervalPolynomial(num_lower, num_upper),
                                          robust::IntervalPolynomial(den_lower, den_upper));
           }),
           py::arg("num_lower"), py::arg("num_upper"), py::arg("den_lower"), py::arg("den_upper"),
           "Raises ValueError when a lower bound exceeds its upper one.")
      .def(
          "max_robust_gain",
          [](const robust::IntervalPlant& g) {
            const robust::MaxRobustGain r = robust::max_robust_gain(g);
            py::dict d;
            d["status"] = std::string(robust::to_string(r.status));
            d["gain"] = r.gain;
            d["bracket"] = py::make_tuple(r.bracket_lo, r.bracket_hi);
            d["limiting_polynomial"] = r.limiting_polynomial;
            d["crossing_frequency_rad_s"] = r.crossing_frequency;
            d["methods_agree"] = r.methods_agree;
            return d;
          },
          "The largest K with K N/D robustly stable under unity feedback for every member (a "
          "dict: status ok | unstable_at_zero | unbounded, gain, bracket, ...).")
      .def(
          "is_robustly_stable",
          [](const robust::IntervalPlant& g, const lti::TransferFunction& c, int sweep_points) {
            robust::GeneralizedKharitonovAnalysis a;
            {
              const py::gil_scoped_release release;
              a = robust::generalized_kharitonov(g, c.num(), c.den(), sweep_points);
            }
            return a.robustly_stable;
          },
          py::arg("controller"), py::arg("sweep_points") = 101,
          "The generalized Kharitonov test (16 vertex plants, 32 segments) of the controller "
          "on the family.");
}

}  // namespace

void register_robust(py::module_& m) {
  register_hinf(m);
  register_kharitonov(m);
}

}  // namespace hevctl::python
