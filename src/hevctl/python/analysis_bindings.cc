// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.analyze and hevctl.reduce: the loop analysis of `hevctl analyze` (lti::analyze_loop)
// and the reduction study of `hevctl reduce` (study::reduction_study) as typed, read-only
// objects built from those structs, each with the command's --json document (report::
// loop_analysis_json, report::reduce_json) as `json` and as a Mapping.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/norms.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/python/bindings.h"
#include "hevctl/report/loop_analysis_output.h"
#include "hevctl/report/reduce_output.h"
#include "hevctl/study/reduction_study.h"

namespace hevctl::python {

namespace {

using LoopAnalysis = Documented<lti::LoopAnalysis>;

LoopAnalysis loop_analysis(lti::LoopAnalysis a) {
  nlohmann::json j = report::loop_analysis_json(a);
  return {std::move(a), to_python(j)};
}

// The outcome of reduce: the study, its document, and the two loops it verified, each a
// LoopAnalysis (with the document `hevctl analyze` prints for that loop).
struct Reduction {
  study::ReductionStudy study;
  py::object document;
  py::object loop;
  py::object full_loop;
};

void register_loop_analysis(py::module_& m) {
  py::class_<LoopAnalysis> cls(m, "LoopAnalysis", R"doc(
The unity-feedback loop of a plant P under a controller C (analyze): L = C P, S = 1/(1 + L),
T = L/(1 + L). Typed, read-only figures (frequencies in rad/s, times in s, phases in degrees)
from the same lti::LoopAnalysis the CLI prints; `json` is the `hevctl analyze --json` document
(null numbers are None), which the object also reads as (obj["loop"]["stable"], keys(), ==).)doc");
  Fields<LoopAnalysis, lti::LoopAnalysis>(cls, &study_of<lti::LoopAnalysis>)
      .add("stable", &lti::LoopAnalysis::stable, "the verdict: every closed-loop pole has Re < 0")
      .add("plant", &lti::LoopAnalysis::plant, "P, a TransferFunction")
      .add("controller", &lti::LoopAnalysis::controller, "C, a TransferFunction")
      .add("loop", &lti::LoopAnalysis::loop, "L = C P (no cancellation), a TransferFunction")
      .add("closed_loop", &lti::LoopAnalysis::closed_loop,
           "T = L/(1 + L), reference to output, a TransferFunction")
      .add("plant_dcgain", &lti::LoopAnalysis::plant_dcgain, "P(0), output units per input")
      .add("margins", &lti::LoopAnalysis::margins,
           "a StabilityMargins of L: gain margin (factor, dB) at the phase crossover (rad/s), "
           "phase margin (deg) at the gain crossover (rad/s); inf where there is none")
      .add("max_stable_gain", &lti::LoopAnalysis::max_stable_gain,
           "the largest K with K P stable for every gain in (0, K) (the root-locus gain)")
      .add("max_gain_multiplier", &lti::LoopAnalysis::max_gain_multiplier,
           "the largest k with k C P stable for every k in (0, k)");
  Fields<LoopAnalysis, lti::StepInfo>(cls, &study_part<&lti::LoopAnalysis::step>)
      .add("rise_time_s", &lti::StepInfo::rise_time, "T's 10-90 % rise time, s (nan: unstable)")
      .add("settling_time_s", &lti::StepInfo::settling_time, "T's 2 % settling time, s")
      .add("overshoot_pct", &lti::StepInfo::overshoot, "T's step overshoot, %")
      .add("peak", &lti::StepInfo::peak, "T's step peak, output units")
      .add("peak_time_s", &lti::StepInfo::peak_time, "s (inf: a monotone step)")
      .add("final_value", &lti::StepInfo::final_value, "T(0), the step's final value");
  Fields<LoopAnalysis, lti::HinfNorm>(cls, &study_part<&lti::LoopAnalysis::hinf_s>)
      .add("s_norm", &lti::HinfNorm::value, "||S||inf (SLICOT AB13DD)")
      .add("s_peak_rad_s", &lti::HinfNorm::peak_frequency, "where |S(jw)| peaks, rad/s");
  Fields<LoopAnalysis, lti::HinfNorm>(cls, &study_part<&lti::LoopAnalysis::hinf_t>)
      .add("t_norm", &lti::HinfNorm::value, "||T||inf (SLICOT AB13DD)")
      .add("t_peak_rad_s", &lti::HinfNorm::peak_frequency, "where |T(jw)| peaks, rad/s");
  cls.def_property_readonly(
         "step_status",
         [](const LoopAnalysis& a) { return std::string(lti::to_string(a.study.step.status)); },
         "ok | unstable | not_settled | ...: whether the step figures exist")
      .def_property_readonly(
          "plant_poles",
          [](const LoopAnalysis& a) {
            return complex_array(report::sorted_poles(a.study.plant_poles));
          },
          "P's poles, rad/s (complex128; real part descending, as the document)")
      .def_property_readonly(
          "closed_loop_poles",
          [](const LoopAnalysis& a) {
            return complex_array(report::sorted_poles(a.study.closed_loop_poles));
          },
          "roots of den(L) + num(L), rad/s (complex128; real part descending)")
      .def_property_readonly(
          "disk_margin",
          [](const LoopAnalysis& a) { return disk_margin_dict(a.study.disk_margin); },
          "the disk margin of L at the requested skew, as lti.disk_margin's dict (alpha, "
          "frequency_rad_s, gain_min, gain_max, phase_margin_deg, ...)")
      .def_readonly("json", &LoopAnalysis::document, "the hevctl analyze --json document")
      .def("__repr__", [](const LoopAnalysis& a) {
        const lti::LoopAnalysis& s = a.study;
        return repr_of("LoopAnalysis",
                       {{"stable", py::bool_(s.stable)},
                        {"gain_margin_db", py::float_(s.margins.gain_margin_db)},
                        {"phase_margin_deg", py::float_(s.margins.phase_margin_deg)},
                        {"s_norm", py::float_(s.hinf_s.value)},
                        {"t_norm", py::float_(s.hinf_t.value)}});
      });
  def_mapping(cls, &LoopAnalysis::document);

  m.def(
      "analyze",
      [](const py::object& plant, const py::object& controller, double skew) {
        const lti::TransferFunction p = transfer_function_of(plant, "--plant");
        const lti::TransferFunction c = controller_transfer_function_of(controller, "--controller");
        lti::LoopAnalysis a;
        {
          const py::gil_scoped_release release;
          a = lti::analyze_loop(p, c, skew);
        }
        return loop_analysis(std::move(a));
      },
      py::arg("plant"), py::arg("controller") = "gain:1", py::arg("skew") = 0.0,
      "The unity-feedback loop C P as hevctl analyze: poles, margins, step characteristics, "
      "H-inf norms of S and T, disk margin (skew sigma), largest stable gain. plant and "
      "controller as TransferFunctions (StateSpaces, numbers) or the CLI's specs. Returns a "
      "LoopAnalysis; an unstable loop is a verdict (stable False), not an error. ValueError "
      "for bad input, with the CLI's message.");
}

void register_reduction(py::module_& m) {
  py::class_<Reduction> cls(m, "Reduction", R"doc(
A controller reduced and re-verified (reduce): C of order n to C_r of the order asked by the
Routh table, the Hutton-Friedland Routh approximation or balanced truncation, both in unity
feedback with the plant (`loop`, `full_loop`: LoopAnalysis objects) and C_r on the paper's
interval plant (eq 61). From the same study::ReductionStudy the CLI prints; `json` is the
`hevctl reduce --json` document, which the object also reads as (obj["num"], keys(), ==).)doc");
  Fields<Reduction, study::ReductionQuery>(
      cls, [](const Reduction& r) -> const study::ReductionQuery& { return r.study.query; })
      .add("controller", &study::ReductionQuery::controller, "C, the full controller")
      .add("plant", &study::ReductionQuery::plant, "P, the plant of the closed-loop check")
      .add("order", &study::ReductionQuery::order, "the order asked, 0 <= order < n");
  Fields<Reduction, study::ReductionStudy>(
      cls, [](const Reduction& r) -> const study::ReductionStudy& { return r.study; })
      .add("controller_order", &study::ReductionStudy::controller_order, "n, C's order")
      .add("reduced", &study::ReductionStudy::reduced,
           "C_r, a TransferFunction (routh: as read off the arrays; the others normalized)")
      .add("realization", &study::ReductionStudy::realization,
           "C_r's StateSpace (`form` says which one)")
      .add("form", &study::ReductionStudy::form,
           "as-synthesized (balanced truncation's own) | balanced (balanced_realization)")
      .add("balanced", &study::ReductionStudy::balanced,
           "the BalancedTruncation (Hankel singular values, error bound) of method "
           "'balanced', else None");
  cls.def_property_readonly(
         "method", [](const Reduction& r) { return std::string(to_string(r.study.query.method)); },
         "routh | hutton-friedland | balanced")
      .def_readonly("loop", &Reduction::loop, "C_r P in unity feedback, a LoopAnalysis")
      .def_readonly("full_loop", &Reduction::full_loop, "C P in unity feedback, a LoopAnalysis")
      .def_property_readonly(
          "robustly_stable", [](const Reduction& r) { return r.study.kharitonov.robustly_stable; },
          "C_r stabilizes every plant of eq (61)'s interval family (generalized Kharitonov)")
      .def_property_readonly(
          "paper_reduced",
          [](const Reduction& r) -> std::optional<lti::TransferFunction> {
            if (!r.study.paper) return std::nullopt;
            return r.study.paper->reduced;
          },
          "the Appendix's reduced eq (56) of that order (controller 'paper:C_hinf' by the "
          "Routh table, orders 0-2), else None")
      .def_readonly("json", &Reduction::document, "the hevctl reduce --json document")
      .def("__repr__", [](const Reduction& r) {
        return repr_of("Reduction", {{"method", py::str(to_string(r.study.query.method))},
                                     {"order", py::int_(r.study.query.order)},
                                     {"reduced", py::str(r.study.reduced.to_string())},
                                     {"stable", py::bool_(r.study.loop.stable)}});
      });
  def_mapping(cls, &Reduction::document);

  m.def(
      "reduce",
      [](const py::object& controller, int order, const std::string& method,
         const py::object& plant) {
        study::ReductionQuery q;
        try {
          q.method = study::reduction_method_from_string(method);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument("--method: " + std::string(e.what()));  // as the CLI
        }
        q.controller_spec = label_of(controller);
        q.plant_spec = label_of(plant);
        q.controller = controller_transfer_function_of(controller, "--controller");
        q.plant = transfer_function_of(plant, "--plant");
        if (q.controller.den().degree() < 1) {
          throw std::invalid_argument("--controller '" + q.controller_spec +
                                      "': a static gain has no order to reduce");
        }
        q.order = order;
        // As the CLI: the Appendix is compared for the paper's controller named so.
        q.paper_controller =
            py::isinstance<py::str>(controller) && controller.cast<std::string>() == "paper:C_hinf";
        Reduction out;
        {
          const py::gil_scoped_release release;
          out.study = study::reduction_study(q);
        }
        out.document = to_python(report::reduce_json(out.study));
        out.loop = py::cast(loop_analysis(out.study.loop));
        out.full_loop = py::cast(loop_analysis(out.study.full_loop));
        return out;
      },
      py::arg("controller") = "paper:C_hinf", py::kw_only(), py::arg("order"),
      py::arg("method") = "routh", py::arg("plant") = "paper:G_N",
      "Controller order reduction and its closed-loop re-verification (hevctl reduce): "
      "controller (the CLI's spec or a TransferFunction) to `order` (0 <= order < n) by method "
      "'routh' (the paper's Appendix), 'hutton-friedland' or 'balanced', verified with `plant` "
      "(spec or TransferFunction). Returns a Reduction; a reduced loop that is unstable is a "
      "verdict (loop.stable False), not an error. ValueError for bad input.");
}

}  // namespace

void register_analysis(py::module_& m) {
  register_loop_analysis(m);
  register_reduction(m);
}

}  // namespace hevctl::python
