// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.robust: mixed-sensitivity H-inf synthesis (mixsyn with the hinfopt trace, hinfsyn,
// augw), Kharitonov and interval plants, and the Statistics of a Monte Carlo. mixsyn and
// kharitonov return typed objects built from the study structs the CLI prints from
// (study::HinfDesign, study::KharitonovStudy), with the CLI's documents (report::hinf_json,
// report::kharitonov_documents) as `json`.
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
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
#include "hevctl/robust/lambda_margin.h"
#include "hevctl/robust/sampling.h"
#include "hevctl/study/hinf_design.h"
#include "hevctl/study/kharitonov_study.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::python {

namespace {

// A system given as a spec string (the CLI's grammar), an object (a TransferFunction, a
// StateSpace, a number: used as it is, labelled by its text, never printed and parsed back) or
// None (a weight left out).
study::SystemChoice system_of(const py::handle& sys) {
  if (sys.is_none()) return {"none", std::nullopt};
  if (py::isinstance<py::str>(sys)) return {sys.cast<std::string>(), std::nullopt};
  const lti::TransferFunction g = transfer_function_of(sys);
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

// The outcome of mixsyn: the design, its trace, the plant it was designed for and the CLI's
// document.
struct MixsynResult {
  study::HinfDesign design;
  std::vector<std::string> z_names;
  lti::TransferFunction plant;
  py::object document;
};

const study::HinfDesign& design_of(const MixsynResult& r) { return r.design; }

void register_hinf(py::module_& m) {
  py::class_<MixsynResult> mixsyn(m, "MixsynResult", R"doc(
A mixed-sensitivity design (mixsyn): the controller K (a StateSpace), gamma, the scaling
vartheta = 1/gamma (hinfopt), the iteration trace (hinfopt's bisection on vartheta, or the
bisection on gamma), the independent certificate, and `json`, the document `hevctl hinf
--json` prints (without its wall times), which the object also reads as (a Mapping).)doc");
  Fields<MixsynResult, study::HinfDesign>(mixsyn, &design_of)
      .add("K", &study::HinfDesign::controller,
           "the controller, a StateSpace (speed error -> armature voltage for the paper's loop)")
      .add("gamma", &study::HinfDesign::gamma, "the achieved bound on ||[W1 S; W2 K S; W3 T]||inf")
      .add("vartheta", &study::HinfDesign::scaling, "1/gamma (the hinfopt scaling of eq 54)")
      .add("best_iteration", &study::HinfDesign::best_iteration,
           "1-based index of the best feasible trace row")
      .add("message", &study::HinfDesign::message, "why, if not ok")
      .add("elapsed_s", &study::HinfDesign::elapsed_s, "wall time of the synthesis, s");
  mixsyn
      .def_property_readonly(
          "status", [](const MixsynResult& r) { return std::string(to_string(r.design.status)); },
          "ok | assumption_failed | no_solution")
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
          "bound_holds", [](const MixsynResult& r) { return r.design.bound_holds(); },
          "the certificate's verdict: a stable closed loop with ||M||inf <= gamma (1 + 1e-5)")
      .def_property_readonly(
          "closed_loop_poles",
          [](const MixsynResult& r) {
            if (r.design.status != robust::HinfStatus::kOk) return complex_array({});
            return complex_array(lti::feedback(r.design.controller, lti::ss(r.plant)).poles());
          },
          "the poles of K and G in unity negative feedback, rad/s (complex128; empty without "
          "a controller)")
      .def_property_readonly(
          "z_names", [](const MixsynResult& r) { return r.z_names; }, "the weighted outputs")
      .def_readonly("json", &MixsynResult::document, "the hevctl hinf --json document")
      .def("__repr__", [](const MixsynResult& r) {
        return repr_of("MixsynResult", {{"status", py::str(to_string(r.design.status))},
                                        {"gamma", py::float_(r.design.gamma)},
                                        {"order", py::int_(r.design.controller.nstates())},
                                        {"bound_holds", py::bool_(r.design.bound_holds())}});
      });
  def_mapping(mixsyn, &MixsynResult::document);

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
          out.plant = p.g;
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

using KharitonovResult = Documented<study::KharitonovStudy>;

py::dict max_robust_gain_dict(const robust::MaxRobustGain& r) {
  py::dict d;
  d["status"] = std::string(robust::to_string(r.status));
  d["gain"] = r.gain;
  d["bracket"] = py::make_tuple(r.bracket_lo, r.bracket_hi);
  d["limiting_polynomial"] = r.limiting_polynomial;
  d["crossing_frequency_rad_s"] = r.crossing_frequency;
  d["methods_agree"] = r.methods_agree;
  return d;
}

// A plant argument of kharitonov: text (the CLI's --plant), an IntervalPlant, or a system
// (a fixed plant, a degenerate interval plant).
study::KharitonovPlant kharitonov_plant_of(const py::handle& plant) {
  if (py::isinstance<py::str>(plant))
    return study::parse_kharitonov_plant(plant.cast<std::string>());
  if (py::isinstance<robust::IntervalPlant>(plant)) {
    return {plant.cast<robust::IntervalPlant>(), false};
  }
  const lti::TransferFunction g = transfer_function_of(plant, "--plant");
  return {robust::IntervalPlant(robust::IntervalPolynomial::point(g.num()),
                                robust::IntervalPolynomial::point(g.den())),
          false};
}

// An optional figure as Python: None when absent.
template <typename T, typename F>
py::object optional_of(const std::optional<T>& x, const F& value) {
  if (!x) return py::none();
  if constexpr (std::is_base_of_v<py::handle, decltype(value(*x))>) {
    return value(*x);
  } else {
    return py::cast(value(*x));
  }
}

void register_kharitonov_result(py::module_& m) {
  py::class_<KharitonovResult> cls(m, "KharitonovResult", R"doc(
Interval-polynomial robust stability (kharitonov): the verdict, the four Kharitonov
polynomials of the characteristic interval polynomial (eq 58) and their Hurwitz tests, the
fifth-order lambda margin (eqs 59-60), the 16-vertex/32-segment test of a dynamic controller
and the largest robust gain, each None where the problem has none. From the same
study::KharitonovStudy the CLI prints; `json` is the `hevctl kharitonov --json` document,
which the object also reads as (obj["robustly_stable"], keys(), ==).)doc");
  Fields<KharitonovResult, study::KharitonovStudy>(cls, &study_of<study::KharitonovStudy>)
      .add("robustly_stable", &study::KharitonovStudy::robustly_stable,
           "the verdict: every member of the family is Hurwitz (the closed loop is stable)")
      .add("failing", &study::KharitonovStudy::failing,
           "the polynomials that fail the test ('p1, p3', 'D1_N2', ...), '' when none");
  Fields<KharitonovResult, study::KharitonovProblem>(cls,
                                                     &study_part<&study::KharitonovStudy::problem>)
      .add("source", &study::KharitonovProblem::source, "'paper:2', 'intervals' or 'plant'")
      .add("equation", &study::KharitonovProblem::equation,
           "the paper's equation of the characteristic polynomial ('65'), '' when none")
      .add("gain", &study::KharitonovProblem::gain, "the proportional controller K, or None")
      .add("controller", &study::KharitonovProblem::controller,
           "the controller, a TransferFunction, or None");
  OptionalFields<KharitonovResult, robust::LambdaMargin>(
      cls, &study_part<&study::KharitonovStudy::lambda_corrected>)
      .add("lambda_margin", &robust::LambdaMargin::margin,
           "eq (60)'s lambda margin min(lambda1, lambda2, lambda3), rad^2/s^2, with "
           "lambda_r3,4 divided by 2 beta_4 (corrected); None unless fifth order");
  OptionalFields<KharitonovResult, robust::LambdaMargin>(
      cls, &study_part<&study::KharitonovStudy::lambda_printed>)
      .add("lambda_margin_printed", &robust::LambdaMargin::margin,
           "the same with lambda_r3,4 as printed (divided by 2 alpha_4), rad^2/s^2, or None");
  OptionalFields<KharitonovResult, robust::GeneralizedKharitonovAnalysis>(
      cls, &study_part<&study::KharitonovStudy::generalized>)
      .add("vertices_stable", &robust::GeneralizedKharitonovAnalysis::vertices_stable,
           "a dynamic controller on an interval plant: the 16 vertex polynomials are Hurwitz "
           "(necessary only), or None")
      .add("segments_stable", &robust::GeneralizedKharitonovAnalysis::segments_stable,
           "the 32 generalized Kharitonov segments are Hurwitz (the verdict), or None");
  cls.def_property_readonly(
         "interval",
         [](const KharitonovResult& r) {
           return optional_of(r.study.problem.characteristic,
                              [](const robust::IntervalPolynomial& p) {
                                return py::make_tuple(p.lower(), p.upper());
                              });
         },
         "the characteristic interval polynomial as (lower, upper) coefficients a_n..a_0, or "
         "None (a dynamic controller: see vertices_stable)")
      .def_property_readonly(
          "polynomials",
          [](const KharitonovResult& r) {
            return optional_of(r.study.analysis, [](const robust::KharitonovAnalysis& a) {
              py::list polys;
              for (const lti::Polynomial& p : a.polynomials) {
                polys.append(to_numpy(p.coefficients()));
              }
              return polys;
            });
          },
          "the Kharitonov polynomials p1..p4 of eq (58) (float64 arrays, highest power "
          "first), or None")
      .def_property_readonly(
          "hurwitz",
          [](const KharitonovResult& r) {
            return optional_of(r.study.analysis, [](const robust::KharitonovAnalysis& a) {
              return std::vector<bool>(a.hurwitz.begin(), a.hurwitz.end());
            });
          },
          "the exact Routh test of p1..p4 (4 bools), or None")
      .def_property_readonly(
          "max_gain",
          [](const KharitonovResult& r) {
            return optional_of(r.study.max_gain, &max_robust_gain_dict);
          },
          "max_gain=True: IntervalPlant.max_robust_gain's dict (status, gain, bracket, ...), "
          "else None")
      .def_readonly("json", &KharitonovResult::document, "the hevctl kharitonov --json document")
      .def("__repr__", [](const KharitonovResult& r) {
        return repr_of("KharitonovResult", {{"source", py::str(r.study.problem.source)},
                                            {"robustly_stable", py::bool_(r.study.robustly_stable)},
                                            {"failing", py::str(r.study.failing)}});
      });
  def_mapping(cls, &KharitonovResult::document);
}

void register_kharitonov(py::module_& m) {
  register_kharitonov_result(m);
  m.def(
      "kharitonov",
      [](const std::string& paper_case, const std::vector<double>& lower,
         const std::vector<double>& upper, const py::object& plant, const py::object& controller,
         bool max_gain, int sweep_points) {
        study::KharitonovQuery q;
        if (!paper_case.empty()) q.paper_case = study::parse_kharitonov_case(paper_case);
        if (!lower.empty()) q.lower = lower;
        if (!upper.empty()) q.upper = upper;
        // A plant or controller as text (the CLI's grammar; "" leaves it out) or as an object.
        const auto given = [](const py::object& x) {
          return !x.is_none() && !(py::isinstance<py::str>(x) && x.cast<std::string>().empty());
        };
        if (given(plant)) q.plant = kharitonov_plant_of(plant);
        if (given(controller)) q.controller = controller_spec_of(controller, "--controller");
        q.max_gain = max_gain;
        q.sweep_points = sweep_points;
        KharitonovResult out;
        nlohmann::json j;
        {
          const py::gil_scoped_release release;
          out.study = study::kharitonov_study(q);
          j = report::kharitonov_documents(out.study).json;
        }
        out.document = to_python(j);
        return out;
      },
      py::kw_only(), py::arg("case") = "", py::arg("lower") = std::vector<double>{},
      py::arg("upper") = std::vector<double>{}, py::arg("plant") = py::none(),
      py::arg("controller") = py::none(), py::arg("max_gain") = false,
      py::arg("sweep_points") = 101,
      "Interval-polynomial robust stability (hevctl kharitonov): exactly one of case "
      "('paper:1', 'paper:2', 'paper:3': the paper's Sec. 5.3), lower/upper (coefficient "
      "bounds a_n..a_0), or plant ('paper:G_interval', an IntervalPlant, or a fixed plant as "
      "text or a TransferFunction) with a controller ('gain:K', 'paper:C_hinf', a transfer "
      "function as text or an object). Returns a KharitonovResult (robustly_stable is the "
      "verdict, as data). ValueError for bad input, with the CLI's message.");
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
            return max_robust_gain_dict(robust::max_robust_gain(g));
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

void register_statistics(py::module_& m) {
  py::class_<robust::Statistics>(m, "Statistics", R"doc(
Statistics of one figure over the samples of a Monte Carlo, in the figure's unit: the finite
values' count, min, max, mean, median, p05 and p95 (numpy-linear percentiles, Hyndman-Fan
type 7), and how many were left out as NaN or inf (non_finite); NaN when none is finite.)doc")
      .def_readonly("count", &robust::Statistics::count, "finite values summarized")
      .def_readonly("non_finite", &robust::Statistics::non_finite,
                    "NaN / inf values left out (e.g. an infinite gain margin)")
      .def_readonly("min", &robust::Statistics::min, "smallest finite value")
      .def_readonly("max", &robust::Statistics::max, "largest finite value")
      .def_readonly("mean", &robust::Statistics::mean, "mean of the finite values")
      .def_readonly("median", &robust::Statistics::median, "the 50 % percentile")
      .def_readonly("p05", &robust::Statistics::p05, "the 5 % percentile")
      .def_readonly("p95", &robust::Statistics::p95, "the 95 % percentile")
      .def("__repr__", [](const robust::Statistics& st) {
        return repr_of("Statistics", {{"count", py::int_(st.count)},
                                      {"min", py::float_(st.min)},
                                      {"median", py::float_(st.median)},
                                      {"max", py::float_(st.max)},
                                      {"non_finite", py::int_(st.non_finite)}});
      });
}

void register_robust(py::module_& m) {
  register_statistics(m);
  register_hinf(m);
  register_kharitonov(m);
}

}  // namespace hevctl::python
