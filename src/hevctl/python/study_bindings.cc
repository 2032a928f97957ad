// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.simulate, hevctl.robust.montecarlo and hevctl.reproduce: the CLI's scenario
// (study::Scenario, the TOML keys of --config), the typed results (Simulation,
// LtiMonteCarloResult, NonlinearMonteCarloResult) and the documents (report::*_json).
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
#include "hevctl/lti/transfer_function.h"
#include "hevctl/python/bindings.h"
#include "hevctl/report/json_util.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/reproduce_output.h"
#include "hevctl/report/reproduce_report.h"
#include "hevctl/report/simulation_output.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/metrics.h"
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
// One option:
void apply_option(study::Scenario& s, const py::handle& key, const py::handle& value,
                  const std::string& where) {
  const core::FieldTable<study::Scenario>& table = study::scenario_fields();
  const std::string name = core::canonical_key(key.cast<std::string>());
  const core::Field<study::Scenario>* field = table.find(name);
  if (field == nullptr) {
    std::string known;
    for (const auto& f : table.fields()) known += (known.empty() ? "" : ", ") + std::string(f.key);
    throw std::invalid_argument(where + ": unknown option '" + name +
                                "' (the scenario's options: " + known + ")");
  }
  const bool number = !py::isinstance<py::bool_>(value) &&
                      (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value));
  const bool controller_object =
      field->key == std::string_view("controller") && py::isinstance<lti::TransferFunction>(value);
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

// and all of them, in order:
void apply_options(study::Scenario& s, const py::dict& options, const std::string& where) {
  for (const auto& [key, value] : options) apply_option(s, key, value, where);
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
      .def(
          "to_csv", [](const Simulation& s) { return sim::to_csv(s.run().result.trajectory); },
          "the trajectory as the CSV text simulate --out writes (trajectory.csv)")
      .def("__len__", [](const Simulation& s) { return s.run().result.trajectory.size(); })
      .def("__repr__", [](const Simulation& s) {
        return repr_of("Simulation", {{"status", py::str(sim::to_string(s.run().result.status))},
                                      {"controller", py::str(s.result.assumptions.controller_name)},
                                      {"iae", py::float_(s.run().result.integral.iae)},
                                      {"samples", py::int_(s.run().result.trajectory.size())}});
      });
  Fields<Simulation, sim::ClosedLoopResult>(
      cls, [](const Simulation& s) -> const sim::ClosedLoopResult& { return s.run().result; })
      .add("final_error", &sim::ClosedLoopResult::final_error, "v_ref - v at t_final, m/s")
      .add("elapsed_s", &sim::ClosedLoopResult::elapsed_s,
           "the integration's wall time, s (solver.elapsed_s)");
  Fields<Simulation, sim::IntegralMetrics>(
      cls,
      [](const Simulation& s) -> const sim::IntegralMetrics& { return s.run().result.integral; })
      .add("iae", &sim::IntegralMetrics::iae, "IAE = int |v_ref - v| dt, m")
      .add("ise", &sim::IntegralMetrics::ise, "ISE = int (v_ref - v)^2 dt, m^2/s")
      .add("itae", &sim::IntegralMetrics::itae, "ITAE = int t |v_ref - v| dt, m s");
  Fields<Simulation, sim::StepMetrics>(
      cls, [](const Simulation& s) -> const sim::StepMetrics& { return s.run().result.step; })
      .add("overshoot_pct", &sim::StepMetrics::overshoot_pct,
           "the first step's overshoot, % (nan when it has none to measure)")
      .add("rise_time_s", &sim::StepMetrics::rise_time, "the first step's 10-90 % rise time, s")
      .add("settling_time_s", &sim::StepMetrics::settling_time,
           "the first step's 2 % settling time, s");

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

// The figures of a Monte Carlo sample that become numpy columns (and the nominal run's dict).
const std::vector<std::pair<const char*, double study::LoopFigures::*>> kLoopFigures = {
    {"spectral_abscissa", &study::LoopFigures::spectral_abscissa},
    {"overshoot_pct", &study::LoopFigures::overshoot_pct},
    {"rise_time_s", &study::LoopFigures::rise_time_s},
    {"settling_time_s", &study::LoopFigures::settling_time_s},
    {"gain_margin_db", &study::LoopFigures::gain_margin_db},
    {"phase_margin_deg", &study::LoopFigures::phase_margin_deg}};
const std::vector<std::pair<const char*, double study::NonlinearSample::*>> kNonlinearFigures = {
    {"iae", &study::NonlinearSample::iae},
    {"ise", &study::NonlinearSample::ise},
    {"overshoot_pct", &study::NonlinearSample::overshoot_pct},
    {"rise_time_s", &study::NonlinearSample::rise_time_s},
    {"settling_time_s", &study::NonlinearSample::settling_time_s},
    {"rmsse_mps", &study::NonlinearSample::rmsse_mps}};

const study::LoopFigures& loop_figures_of(const study::LtiSample& s) { return s.figures; }
const study::NonlinearSample& itself(const study::NonlinearSample& s) { return s; }

// The samples as numpy columns: one float64 column a figure (figures_of(sample).*member),
// index (uint64), x (n x d, in `names` order) and names, then `flag` (bool) named flag_name.
template <typename Sample, typename Figures>
py::dict sample_columns(const std::vector<Sample>& samples, const robust::ParameterBox& box,
                        const std::vector<std::pair<const char*, double Figures::*>>& figures,
                        const Figures& (*figures_of)(const Sample&), const char* flag_name,
                        bool Figures::*flag) {
  const std::size_t n = samples.size();
  const std::size_t d = box.dimension();
  py::dict out;
  for (const auto& [name, member] : figures) {
    py::array_t<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col.mutable_at(i) = figures_of(samples[i]).*member;
    out[name] = col;
  }
  py::array_t<std::uint64_t> index(n);
  py::array_t<double> x({n, d});
  py::array_t<bool> flags(n);
  auto xi = x.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    index.mutable_at(i) = samples[i].index;
    flags.mutable_at(i) = figures_of(samples[i]).*flag;
    for (std::size_t k = 0; k < d; ++k) xi(i, k) = samples[i].x[k];
  }
  out["index"] = index;
  out["x"] = x;
  out["names"] = box.names();
  out[flag_name] = flags;
  return out;
}

// One run's figures as a dict {figure: value}, with the flag.
template <typename Figures>
py::dict figures_dict(const Figures& f,
                      const std::vector<std::pair<const char*, double Figures::*>>& figures,
                      const char* flag_name, bool Figures::*flag) {
  py::dict out;
  for (const auto& [name, member] : figures) out[name] = f.*member;
  out[flag_name] = f.*flag;
  return out;
}

// A Monte Carlo's outcome: the study result the CLI prints from, its --json document, the
// samples as numpy columns, and the dict montecarlo returned before it returned objects
// ({"summary": document, "samples": columns}), which the object reads as (a Mapping).
template <typename Result>
struct MonteCarlo {
  Result result;
  py::object document;
  py::object samples;
  py::object mapping;
};
using LtiMonteCarlo = MonteCarlo<study::LtiMonteCarloResult>;
using NonlinearMonteCarlo = MonteCarlo<study::NonlinearMonteCarloResult>;

template <typename Result>
MonteCarlo<Result> monte_carlo(Result r, const nlohmann::json& j, py::dict samples) {
  MonteCarlo<Result> out{std::move(r), to_python(j), std::move(samples), py::dict()};
  out.mapping["summary"] = out.document;
  out.mapping["samples"] = out.samples;
  return out;
}

template <typename Result>
const Result& result_of(const MonteCarlo<Result>& m) {
  return m.result;
}

// What both modes' classes have: json, samples, worst_index, the Mapping.
template <typename Result>
py::class_<MonteCarlo<Result>> monte_carlo_class(py::module_& m, const char* name,
                                                 const char* doc) {
  using Class = MonteCarlo<Result>;
  py::class_<Class> cls(m, name, doc);
  cls.def_readonly("json", &Class::document, "the hevctl montecarlo --json document")
      .def_readonly("samples", &Class::samples,
                    "numpy columns: index, x [n x d] in `names` order, names, one float64 "
                    "column a figure, and the per-sample verdict")
      .def_property_readonly(
          "worst_index", [](const Class& c) { return c.result.worst_index; },
          "the index of the worst sample (largest spectral abscissa; nonlinear: largest IAE)");
  def_mapping(cls, &Class::mapping);
  return cls;
}

void register_montecarlo_results(py::module_& robust) {
  auto lti = monte_carlo_class<study::LtiMonteCarloResult>(robust, "LtiMonteCarloResult", R"doc(
The LTI Monte Carlo over Table 1's box (montecarlo, mode 'lti'; Table 7's Uncertain rows): the
loop figures of each sampled plant under the controller. Statistics over the stable samples
(spectral_abscissa over all) as robust.Statistics. Read as a Mapping it is the dict
{'summary': json, 'samples': samples}.)doc");
  Fields<LtiMonteCarlo, study::LtiMonteCarloResult>(lti, &result_of<study::LtiMonteCarloResult>)
      .add("stable_count", &study::LtiMonteCarloResult::stable_count, "stable samples")
      .add("stable_fraction", &study::LtiMonteCarloResult::stable_fraction, "stable / samples")
      .add("overshoot_pct", &study::LtiMonteCarloResult::overshoot_pct, "step overshoot, %")
      .add("rise_time_s", &study::LtiMonteCarloResult::rise_time_s, "10-90 % rise time, s")
      .add("settling_time_s", &study::LtiMonteCarloResult::settling_time_s, "2 % settling time, s")
      .add("gain_margin_db", &study::LtiMonteCarloResult::gain_margin_db,
           "gain margin, dB (inf without a phase crossover: counted in non_finite)")
      .add("phase_margin_deg", &study::LtiMonteCarloResult::phase_margin_deg,
           "phase margin, degrees")
      .add("spectral_abscissa", &study::LtiMonteCarloResult::spectral_abscissa,
           "max Re of the closed-loop poles, 1/s, over all samples");
  lti.def_property_readonly(
         "nominal",
         [](const LtiMonteCarlo& c) {
           return figures_dict(c.result.nominal, kLoopFigures, "stable",
                               &study::LoopFigures::stable);
         },
         "the nominal parameters' loop figures (spectral_abscissa 1/s, overshoot_pct %, "
         "rise_time_s, settling_time_s s, gain_margin_db dB, phase_margin_deg deg, stable)")
      .def("__repr__", [](const LtiMonteCarlo& c) {
        return repr_of("LtiMonteCarloResult",
                       {{"samples", py::int_(c.result.samples.size())},
                        {"stable_count", py::int_(c.result.stable_count)},
                        {"gain_margin_db_min", py::float_(c.result.gain_margin_db.min)},
                        {"phase_margin_deg_min", py::float_(c.result.phase_margin_deg.min)}});
      });

  auto nl = monte_carlo_class<study::NonlinearMonteCarloResult>(robust, "NonlinearMonteCarloResult",
                                                                R"doc(
The nonlinear Monte Carlo (montecarlo, mode 'nonlinear'): simulate's scenario run on each
sampled plant, the controllers designed on the nominal one. Statistics over the runs that
finished ok as robust.Statistics. Read as a Mapping it is the dict {'summary': json,
'samples': samples}.)doc");
  Fields<NonlinearMonteCarlo, study::NonlinearMonteCarloResult>(
      nl, &result_of<study::NonlinearMonteCarloResult>)
      .add("ok_count", &study::NonlinearMonteCarloResult::ok_count, "runs that finished ok")
      .add("ok_fraction", &study::NonlinearMonteCarloResult::ok_fraction, "ok / samples")
      .add("iae", &study::NonlinearMonteCarloResult::iae, "IAE = int |v_ref - v| dt, m")
      .add("ise", &study::NonlinearMonteCarloResult::ise, "ISE = int (v_ref - v)^2 dt, m^2/s")
      .add("rmsse", &study::NonlinearMonteCarloResult::rmsse, "SAE J2951 RMSSE, m/s")
      .add("dr", &study::NonlinearMonteCarloResult::dr, "SAE J2951 DR, %")
      .add("ascr", &study::NonlinearMonteCarloResult::ascr, "SAE J2951 ASCR, %")
      .add("trace_violations", &study::NonlinearMonteCarloResult::trace_violations,
           "EPA trace violations (excursions of 2 s or more)");
  nl.def_property_readonly(
        "nominal",
        [](const NonlinearMonteCarlo& c) {
          py::dict d =
              figures_dict(c.result.nominal, kNonlinearFigures, "ok", &study::NonlinearSample::ok);
          d["status"] = c.result.nominal.status;
          return d;
        },
        "the nominal plant's run: iae (m), ise (m^2/s), overshoot_pct (%), rise_time_s, "
        "settling_time_s (s), rmsse_mps (m/s), ok, status")
      .def("__repr__", [](const NonlinearMonteCarlo& c) {
        return repr_of("NonlinearMonteCarloResult",
                       {{"samples", py::int_(c.result.samples.size())},
                        {"ok_count", py::int_(c.result.ok_count)},
                        {"iae_median", py::float_(c.result.iae.median)},
                        {"iae_max", py::float_(c.result.iae.max)}});
      });
}

void register_montecarlo(py::module_& robust) {
  register_montecarlo_results(robust);
  robust.def(
      "montecarlo",
      [](const py::object& controller, const std::string& mode, std::size_t samples,
         std::uint64_t seed, const std::string& sampling, unsigned threads,
         const std::string& grade, const py::kwargs& options) -> py::object {
        if (samples == 0) {
          throw std::invalid_argument(
              "--samples '0': expected a positive integer number of samples");
        }
        study::MonteCarloOptions mc;
        mc.samples = samples;
        mc.seed = seed;
        mc.threads = threads;
        mc.scheme = robust::sampling_scheme_from_string(sampling);
        const std::string label = label_of(controller);
        if (mode == "nonlinear") {
          study::Scenario base = scenario_of(py::none(), options, "montecarlo()");
          study::NonlinearOptions nl;
          const study::Scenario sc = study::nonlinear_monte_carlo_scenario(
              base, controller_spec_of(controller, "--controller"), grade,
              nl.random_grade_per_sample);
          nlohmann::json j;
          study::NonlinearMonteCarloResult r;
          {
            const py::gil_scoped_release release;
            const study::PreparedScenario p(sc);
            r = study::nonlinear_monte_carlo(p, mc, nl);
            j = report::nonlinear_monte_carlo_json(label, grade, mc, p, r);
          }
          py::dict columns = sample_columns(r.samples, r.box, kNonlinearFigures, &itself, "ok",
                                            &study::NonlinearSample::ok);
          py::list status;
          for (const study::NonlinearSample& s : r.samples) status.append(s.status);
          columns["status"] = status;
          return py::cast(monte_carlo(std::move(r), j, std::move(columns)));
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
        const lti::TransferFunction c = controller_transfer_function_of(controller, "--controller");
        nlohmann::json j;
        study::LtiMonteCarloResult r;
        {
          const py::gil_scoped_release release;
          r = study::lti_monte_carlo(c, mc);
          j = report::lti_monte_carlo_json(label, mc, r);
        }
        py::dict columns = sample_columns(r.samples, r.box, kLoopFigures, &loop_figures_of,
                                          "stable", &study::LoopFigures::stable);
        return py::cast(monte_carlo(std::move(r), j, std::move(columns)));
      },
      py::arg("controller"), py::arg("mode") = "lti", py::arg("samples") = 20, py::arg("seed") = 1,
      py::arg("sampling") = "uniform", py::arg("threads") = 0, py::arg("grade") = "const:10",
      "Monte Carlo over Table 1's box (hevctl montecarlo): mode 'lti' (the loop figures of "
      "each sampled plant under `controller`: Table 7's Uncertain rows) or 'nonlinear' (the "
      "scenario of simulate, keyword options as there, run on each sample; grade as --grade, "
      "'random:per-sample' too). controller: the CLI's spec or a TransferFunction. samples, "
      "seed and sampling ('uniform', 'lhs') as the CLI; threads: worker threads (0 = all "
      "cores; the results do not depend on it). Returns an LtiMonteCarloResult or a "
      "NonlinearMonteCarloResult (typed statistics, `json` the montecarlo --json document, "
      "`samples` numpy columns; as a Mapping {'summary': json, 'samples': samples}). The GIL "
      "is released while it runs.");
}

void register_top_level(py::module_& m) {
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
