// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.simulate, hevctl.analyze, hevctl.robust.montecarlo and hevctl.reproduce: the CLI's
// scenario (study::Scenario, the TOML keys of --config) and its documents (report::*_json).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include "hevctl/core/fields.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/python/bindings.h"
#include "hevctl/report/json_util.h"
#include "hevctl/report/loop_analysis_output.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/reproduce_output.h"
#include "hevctl/report/reproduce_report.h"
#include "hevctl/report/simulation_output.h"
#include "hevctl/sim/trajectory.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/monte_carlo_scenario.h"
#include "hevctl/study/reproduce.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/simulation.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::python {

namespace {

// Python keyword arguments (t_final or t-final) set through the scenario's field table
// (study::scenario_fields(), the one list behind `hevctl simulate`'s flags and --config): the
// same names and messages. A number goes to a number field, a str to any other field, and
// objects where they have a type: controller=TransferFunction (used as given, labelled by its
// text), params=dict (nominal with the entries replaced). `where` names the caller in messages.
void apply_options(study::Scenario& s, const py::dict& options, const std::string& where) {
  const core::FieldTable<study::Scenario>& table = study::scenario_fields();
  for (const auto& [key, value] : options) {
    const std::string name = core::canonical_key(key.cast<std::string>());
    const core::Field<study::Scenario>* field = table.find(name);
    if (field == nullptr) {
      std::string known;
      for (const auto& f : table.fields())
        known += (known.empty() ? "" : ", ") + std::string(f.key);
      throw std::invalid_argument(where + ": unknown option '" + name +
                                  "' (the scenario's options: " + known + ")");
    }
    const bool number = !py::isinstance<py::bool_>(value) &&
                        (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value));
    const bool controller_object = field->key == std::string_view("controller") &&
                                   py::isinstance<lti::TransferFunction>(value);
    const bool params_object =
        field->key == std::string_view("params") && py::isinstance<py::dict>(value);
    if (!number && !py::isinstance<py::str>(value) && !py::isinstance<py::bool_>(value) &&
        !controller_object && !params_object) {
      std::string message = where;
      message += ": option '" + name + "' must be a string or a number, not ";
      message += py::str(py::type::of(value).attr("__name__")).cast<std::string>();
      throw std::invalid_argument(message);
    }
    if (field->type == core::FieldType::kNumber) {
      if (!number) {
        throw std::invalid_argument(where + ": '" + name + "' must be a number");
      }
      field->assign(s, value.cast<double>());
    } else if (py::isinstance<py::str>(value)) {
      field->parse(s, value.cast<std::string>());
    } else if (controller_object) {
      const auto tf = value.cast<lti::TransferFunction>();
      s.controller = study::lti_controller_spec(tf, tf.to_string());
    } else if (params_object) {
      s.params = study::ParameterChoice::given(parameters_of(value));
    } else {
      throw std::invalid_argument(where + ": '" + name + "' must be a string");
    }
  }
}

// A TOML config file (as --config), then the keyword arguments, which win.
study::Scenario scenario_of(const py::object& scenario, const py::dict& options,
                            const std::string& where) {
  study::Scenario s;
  if (py::isinstance<py::dict>(scenario)) {
    apply_options(s, scenario.cast<py::dict>(), where);
  } else if (!scenario.is_none()) {
    const std::string path = py::str(scenario).cast<std::string>();
    std::ifstream in(path);
    if (!in) throw std::invalid_argument("--config '" + path + "': cannot read the file");
    std::stringstream text;
    text << in.rdbuf();
    const std::vector<std::string> unknown = study::apply_scenario_toml(s, text.str(), path, {});
    if (!unknown.empty()) {
      throw std::invalid_argument("--config " + path + ": unknown key '" + unknown.front() + "'");
    }
  }
  apply_options(s, options, where);
  return s;
}

// One simulate() run: the result (study::SimulationResult) and its document
// (report::simulation_json of it).
struct Simulation {
  study::SimulationResult result;
  py::object document;
  const study::ScenarioRun& run() const { return result.run; }
};

// A read-only numpy view of one trajectory column; `owner` (the Simulation) stays alive.
py::array column_view(const std::vector<double>& column, const py::object& owner) {
  py::array_t<double> a({column.size()}, {sizeof(double)}, column.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

const std::vector<std::pair<const char*, std::vector<double> sim::Trajectory::*>>& columns() {
  static const std::vector<std::pair<const char*, std::vector<double> sim::Trajectory::*>>
      kColumns = {{"t", &sim::Trajectory::t},         {"v_ref", &sim::Trajectory::v_ref},
                  {"v", &sim::Trajectory::v},         {"theta_ref", &sim::Trajectory::theta_ref},
                  {"theta", &sim::Trajectory::theta}, {"i_a", &sim::Trajectory::i_a},
                  {"e_a", &sim::Trajectory::e_a},     {"F_e", &sim::Trajectory::F_e},
                  {"beta", &sim::Trajectory::beta}};
  return kColumns;
}

void register_simulation(py::module_& m) {
  py::class_<Simulation> cls(m, "Simulation", R"doc(
One nonlinear closed-loop run (simulate). The trajectory columns t (s), v_ref, v (m/s),
theta_ref, theta (rad), i_a (A), e_a (V), F_e (N), beta (rad) are read-only float64 views of
the C++ trajectory (no copy; each keeps the Simulation alive); `trajectory` is a dict of them.
`metrics` and `assumptions` are the dicts of `hevctl simulate --json`, `json` the whole
document (solver.elapsed_s included).)doc");
  for (const auto& [name, member] : columns()) {
    const auto ptr = member;
    cls.def_property_readonly(
        name,
        [ptr](const py::object& self) {
          return column_view(self.cast<const Simulation&>().run().result.trajectory.*ptr, self);
        },
        (std::string("trajectory column ") + name + " (read-only view, no copy)").c_str());
  }
  cls.def_property_readonly(
         "trajectory",
         [](const py::object& self) {
           py::dict d;
           const Simulation& s = self.cast<const Simulation&>();
           for (const auto& [name, member] : columns()) {
             d[name] = column_view(s.run().result.trajectory.*member, self);
           }
           return d;
         },
         "{column: read-only float64 view}, in trajectory.csv's column order")
      .def_property_readonly(
          "metrics", [](const Simulation& s) { return s.document["metrics"]; },
          "IAE (m), ISE (m^2/s), ITAE, the first step's figures, drive quality, ... as a dict")
      .def_property_readonly(
          "assumptions", [](const Simulation& s) { return s.document["assumptions"]; },
          "how the run was set up (controller, loop, solver, ...), as a dict")
      .def_property_readonly(
          "status",
          [](const Simulation& s) { return std::string(sim::to_string(s.run().result.status)); },
          "ok | infeasible_start | solver_failure | diverged")
      .def_readonly("json", &Simulation::document, "the hevctl simulate --json document")
      .def_property_readonly(
          "iae", [](const Simulation& s) { return s.run().result.integral.iae; },
          "IAE = int |v_ref - v| dt, m")
      .def_property_readonly(
          "ise", [](const Simulation& s) { return s.run().result.integral.ise; },
          "ISE = int (v_ref - v)^2 dt, m^2/s")
      .def_property_readonly(
          "itae", [](const Simulation& s) { return s.run().result.integral.itae; },
          "ITAE = int t |v_ref - v| dt, m s")
      .def_property_readonly(
          "final_error", [](const Simulation& s) { return s.run().result.final_error; },
          "v_ref - v at t_final, m/s")
      .def_property_readonly(
          "overshoot_pct", [](const Simulation& s) { return s.run().result.step.overshoot_pct; },
          "the first step's overshoot, % (nan when it has none to measure)")
      .def_property_readonly(
          "rise_time_s", [](const Simulation& s) { return s.run().result.step.rise_time; },
          "the first step's 10-90 % rise time, s")
      .def_property_readonly(
          "settling_time_s", [](const Simulation& s) { return s.run().result.step.settling_time; },
          "the first step's 2 % settling time, s")
      .def_property_readonly(
          "controller", [](const Simulation& s) { return s.result.assumptions.controller_name; },
          "the controller as named")
      .def_property_readonly(
          "loop",
          [](const Simulation& s) {
            return std::string(sim::to_string(s.result.assumptions.loop));
          },
          "cascade | single | throttle-only")
      .def_property_readonly(
          "solver", [](const Simulation& s) { return s.result.solver.name; },
          "the integrator that ran (exponential, dopri5, bs32, cvode, rk4)")
      .def_property_readonly(
          "steps", [](const Simulation& s) { return s.result.solver.counters.steps; },
          "integrator steps")
      .def_property_readonly(
          "elapsed_s", [](const Simulation& s) { return s.run().result.elapsed_s; },
          "the integration's wall time, s (solver.elapsed_s)")
      .def(
          "to_csv", [](const Simulation& s) { return sim::to_csv(s.run().result.trajectory); },
          "the trajectory as the CSV text simulate --out writes (trajectory.csv)")
      .def("__len__", [](const Simulation& s) { return s.run().result.trajectory.size(); });

  m.def(
      "simulate",
      [](const py::object& scenario, const py::kwargs& options) {
        const study::Scenario sc = scenario_of(scenario, options, "simulate()");
        Simulation out;
        nlohmann::json j;
        {
          const py::gil_scoped_release release;
          out.result = study::simulate(study::PreparedScenario(sc));
          j = report::simulation_json(out.result);
        }
        j["solver"]["elapsed_s"] = out.run().result.elapsed_s;
        out.document = to_python(j);
        const sim::RunStatus status = out.run().result.status;
        const std::string message = out.run().result.message;
        py::object result = py::cast(std::move(out));
        if (status != sim::RunStatus::kOk) {
          raise_numerical_error(sim::to_string(status), message, result);
        }
        return result;
      },
      py::arg("scenario") = py::none(),
      "One nonlinear closed-loop run (hevctl simulate). `scenario`: None, a TOML config file "
      "(the keys of --config) or a dict; keyword arguments with the CLI's option names "
      "(controller='paper:C_hinf', profile='cycle:wltc3b', grade='none', t_final=20.0 [s], "
      "sample_period=1e-3 [s], solver='bs32', rtol=1e-3, ...; '_' or '-') win over it. "
      "Returns a Simulation. ValueError for bad input, with the CLI's message; NumericalError "
      "with the Simulation attached when the run cannot start or fails (status "
      "infeasible_start, solver_failure, diverged), or 'setup_failed'.");
}

py::dict lti_samples(const study::LtiMonteCarloResult& r) {
  const std::size_t n = r.samples.size();
  const std::size_t d = r.box.dimension();
  py::array_t<std::uint64_t> index(n);
  py::array_t<double> x({n, d});
  py::array_t<bool> stable(n);
  std::vector<std::pair<const char*, double study::LoopFigures::*>> figures = {
      {"spectral_abscissa", &study::LoopFigures::spectral_abscissa},
      {"overshoot_pct", &study::LoopFigures::overshoot_pct},
      {"rise_time_s", &study::LoopFigures::rise_time_s},
      {"settling_time_s", &study::LoopFigures::settling_time_s},
      {"gain_margin_db", &study::LoopFigures::gain_margin_db},
      {"phase_margin_deg", &study::LoopFigures::phase_margin_deg}};
  py::dict out;
  auto xi = x.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    index.mutable_at(i) = r.samples[i].index;
    stable.mutable_at(i) = r.samples[i].figures.stable;
    for (std::size_t k = 0; k < d; ++k) xi(i, k) = r.samples[i].x[k];
  }
  for (const auto& [name, member] : figures) {
    py::array_t<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col.mutable_at(i) = r.samples[i].figures.*member;
    out[name] = col;
  }
  out["index"] = index;
  out["x"] = x;
  out["names"] = r.box.names();
  out["stable"] = stable;
  return out;
}

py::dict nonlinear_samples(const study::NonlinearMonteCarloResult& r) {
  const std::size_t n = r.samples.size();
  const std::size_t d = r.box.dimension();
  py::array_t<std::uint64_t> index(n);
  py::array_t<double> x({n, d});
  py::array_t<bool> ok(n);
  py::list status;
  std::vector<std::pair<const char*, double study::NonlinearSample::*>> figures = {
      {"iae", &study::NonlinearSample::iae},
      {"ise", &study::NonlinearSample::ise},
      {"overshoot_pct", &study::NonlinearSample::overshoot_pct},
      {"rise_time_s", &study::NonlinearSample::rise_time_s},
      {"settling_time_s", &study::NonlinearSample::settling_time_s},
      {"rmsse_mps", &study::NonlinearSample::rmsse_mps}};
  auto xi = x.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    index.mutable_at(i) = r.samples[i].index;
    ok.mutable_at(i) = r.samples[i].ok;
    status.append(r.samples[i].status);
    for (std::size_t k = 0; k < d; ++k) xi(i, k) = r.samples[i].x[k];
  }
  py::dict out;
  for (const auto& [name, member] : figures) {
    py::array_t<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col.mutable_at(i) = r.samples[i].*member;
    out[name] = col;
  }
  out["index"] = index;
  out["x"] = x;
  out["names"] = r.box.names();
  out["ok"] = ok;
  out["status"] = status;
  return out;
}

void register_montecarlo(py::module_& robust) {
  robust.def(
      "montecarlo",
      [](const std::string& controller, const std::string& mode, std::size_t samples,
         std::uint64_t seed, const std::string& sampling, unsigned threads,
         const std::string& grade, const py::kwargs& options) {
        if (samples == 0) {
          throw std::invalid_argument(
              "--samples '0': expected a positive integer number of samples");
        }
        study::MonteCarloOptions mc;
        mc.samples = samples;
        mc.seed = seed;
        mc.threads = threads;
        mc.scheme = robust::sampling_scheme_from_string(sampling);
        py::dict out;
        if (mode == "nonlinear") {
          study::Scenario base = scenario_of(py::none(), options, "montecarlo()");
          study::NonlinearOptions nl;
          const study::Scenario sc = study::nonlinear_monte_carlo_scenario(
              base, controller, grade, nl.random_grade_per_sample);
          nlohmann::json j;
          study::NonlinearMonteCarloResult r;
          {
            const py::gil_scoped_release release;
            const study::PreparedScenario p(sc);
            r = study::nonlinear_monte_carlo(p, mc, nl);
            j = report::nonlinear_monte_carlo_json(controller, grade, mc, p, r);
          }
          out["summary"] = to_python(j);
          out["samples"] = nonlinear_samples(r);
          return out;
        }
        if (mode != "lti") {
          throw std::invalid_argument("--mode '" + mode + "': expected lti or nonlinear");
        }
        if (!options.empty()) {
          throw std::invalid_argument(
              "montecarlo(): scenario options (" +
              py::str(py::list(options.attr("keys")())).cast<std::string>() +
              ") apply to mode='nonlinear' only");
        }
        const lti::TransferFunction c = study::controller_transfer_function(
            study::parse_controller_spec(controller, "--controller"), "--controller");
        nlohmann::json j;
        study::LtiMonteCarloResult r;
        {
          const py::gil_scoped_release release;
          r = study::lti_monte_carlo(c, mc);
          j = report::lti_monte_carlo_json(controller, mc, r);
        }
        out["summary"] = to_python(j);
        out["samples"] = lti_samples(r);
        return out;
      },
      py::arg("controller"), py::arg("mode") = "lti", py::arg("samples") = 20, py::arg("seed") = 1,
      py::arg("sampling") = "uniform", py::arg("threads") = 0, py::arg("grade") = "const:10",
      "Monte Carlo over Table 1's box (hevctl montecarlo): mode 'lti' (the loop figures of "
      "each sampled plant under `controller`: Table 7's Uncertain rows) or 'nonlinear' (the "
      "scenario of simulate, keyword options as there, run on each sample; grade as --grade, "
      "'random:per-sample' too). samples, seed and sampling ('uniform', 'lhs') as the CLI; "
      "threads: worker threads (0 = all cores; the results do not depend on it). Returns "
      "{'summary': the montecarlo --json document, 'samples': numpy columns (index, x [n x d] "
      "in 'names' order, the figures)}. The GIL is released while it runs.");
}

void register_top_level(py::module_& m) {
  m.def(
      "analyze",
      [](const py::object& plant, const py::object& controller, double skew) {
        auto as_tf = [](const py::object& sys, const char* what) {
          if (py::isinstance<py::str>(sys)) {
            const std::string spec = sys.cast<std::string>();
            if (std::string_view(what) == "--controller") {
              return study::controller_transfer_function(study::parse_controller_spec(spec, what),
                                                         what);
            }
            return study::resolve_system(spec, what);
          }
          return sys.cast<lti::TransferFunction>();
        };
        const lti::TransferFunction p = as_tf(plant, "--plant");
        const lti::TransferFunction c = as_tf(controller, "--controller");
        nlohmann::json j;
        {
          const py::gil_scoped_release release;
          j = report::loop_analysis_json(lti::analyze_loop(p, c, skew));
        }
        return to_python(j);
      },
      py::arg("plant"), py::arg("controller") = "gain:1", py::arg("skew") = 0.0,
      "The unity-feedback loop C P as hevctl analyze: poles, margins, step characteristics, "
      "H-inf norms of S and T, disk margin, largest stable gain. plant and controller as "
      "TransferFunctions or the CLI's specs. Returns the analyze --json document (a dict; "
      "loop.stable is the verdict, null numbers are None).");

  m.def(
      "reproduce",
      [](const std::string& out_dir, const std::string& only, unsigned threads, bool figures,
         double cycle_seconds, bool full) {
        study::ReproduceOptions options;
        options.only = only;
        options.threads = threads;
        options.figures = figures;
        options.cycle_seconds = cycle_seconds;
        if (full) {
          options.large_monte_carlo_samples = 10000;
          options.nonlinear_monte_carlo_samples = 1000;
        }
        nlohmann::json j;
        {
          const py::gil_scoped_release release;
          j = report::reproduce_results_json(
              report::write_reproduce_output(out_dir, options, HEVCTL_VERSION).result,
              HEVCTL_VERSION);
        }
        return to_python(j);
      },
      py::arg("out_dir") = "hevctl-out", py::kw_only(), py::arg("only") = "",
      py::arg("threads") = 0, py::arg("figures") = true, py::arg("cycle_seconds") = 0.0,
      py::arg("full") = false,
      "Every table and figure of the paper (hevctl reproduce): writes results.json, report.md, "
      "report.html, tables/ and (figures=True, needs gnuplot) figures/ under out_dir, as the "
      "CLI does, and returns results.json as a dict. only: an id prefix (e.g. 'table7'); "
      "threads: worker threads (0 = all cores); cycle_seconds > 0 runs only the first seconds "
      "of each drive cycle (a quick check; 0 = whole cycles, as the CLI). The GIL is "
      "released while it runs.");
}

}  // namespace

void register_study(py::module_& m) {
  register_simulation(m);
  register_top_level(m);
  py::module_ robust = m.attr("robust").cast<py::module_>();
  register_montecarlo(robust);
}

}  // namespace hevctl::python
