// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/fuzzy_tables.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include "hevctl/plant/paper_data.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kLogEvery = 10;

// The runner of every run here: `controller` (pid or stf-pid with scenario.fuzzy) in the
// cascade of FuzzyScenario, through the one loop builder (PreparedScenario).
PreparedScenario prepared(const FuzzyScenario& s, const char* controller) {
  Scenario sc;
  sc.grade.kind = GradeSpec::Kind::kConstant;
  sc.grade.degrees = s.grade_deg;
  sc.start = s.start;
  sc.sample_period = s.sample_period;
  sc.t_final = s.t_final;
  sc.rtol = s.rtol;
  ControllerSpec spec = parse_controller_spec(controller);
  if (spec.family == ControllerFamily::kStfPid) spec.fuzzy_pid = s.fuzzy;
  ScenarioOverrides overrides;
  overrides.log_every = kLogEvery;
  return {std::move(sc), std::move(spec), std::move(overrides)};
}

FuzzyRun run(const PreparedScenario& prepared, const plant::Parameters& parameters, double gain_min,
             double gain_span) {
  const Scenario& scenario = prepared.scenario();
  FuzzyRun out;
  const auto samples = static_cast<std::size_t>(scenario.t_final / scenario.sample_period) + 2;
  for (std::vector<double>* v : {&out.t, &out.kp, &out.ki, &out.kd, &out.kp_normalized,
                                 &out.ki_normalized, &out.kd_normalized}) {
    v->reserve(samples / kLogEvery + 2);
  }
  long count = 0;
  const SampleObserver observer = [&](double t, std::span<const double> /*x*/,
                                      const control::Controller* controller) {
    if (controller == nullptr || count++ % kLogEvery != 0) return;
    const control::Diagnostics d = controller->diagnostics();
    out.t.push_back(t);
    out.kp.push_back(d.kp);
    out.ki.push_back(d.ki);
    out.kd.push_back(d.kd);
    out.kp_normalized.push_back((d.kp - gain_min) / gain_span);
    out.ki_normalized.push_back((d.ki - gain_min) / gain_span);
    out.kd_normalized.push_back((d.kd - gain_min) / gain_span);
  };
  out.result = prepared.run(parameters, nullptr, observer).result;
  return out;
}

FuzzyRun run_pid(const PreparedScenario& pid, const plant::Parameters& parameters,
                 const FuzzyScenario& scenario) {
  return run(pid, parameters, scenario.fuzzy.gain_min,
             scenario.fuzzy.gain_max - scenario.fuzzy.gain_min);
}

FuzzyRun run_stf_pid(const PreparedScenario& stf_pid, const plant::Parameters& parameters) {
  const auto& law = static_cast<const control::FuzzyPidController&>(*stf_pid.speed_law());
  const control::FuzzyPidOptions& o = law.options();
  return run(stf_pid, parameters, o.gain_min, o.gain_max - o.gain_min);
}

std::string printed(double paper) {
  std::ostringstream s;
  s << paper;  // the paper's digits (data/paper.toml stores them as printed)
  return s.str();
}

FuzzyTableRow row(std::string table, std::string controller, std::string index,
                  std::string parameters, std::string unit, double paper, double ours,
                  std::string note) {
  FuzzyTableRow r;
  r.table = std::move(table);
  r.controller = std::move(controller);
  r.index = std::move(index);
  r.parameters = std::move(parameters);
  r.unit = std::move(unit);
  r.paper = paper;
  r.ours = ours;
  r.status = compare_to_printed(printed(paper), ours);
  r.note = std::move(note);
  return r;
}

std::string run_note(const sim::ClosedLoopResult& r) {
  return r.status == sim::RunStatus::kOk ? std::string()
                                         : std::string(sim::to_string(r.status)) + ": " + r.message;
}

double ok_or_nan(const sim::ClosedLoopResult& r, double value) {
  return r.status == sim::RunStatus::kOk ? value : kNaN;
}

constexpr const char* kColumnNames[] = {"lower", "nominal", "upper"};

plant::TableColumn column_of(std::size_t i) {
  return i == 0 ? plant::TableColumn::kLower
                : (i == 1 ? plant::TableColumn::kNominal : plant::TableColumn::kUpper);
}

void table5_rows(std::vector<FuzzyTableRow>& rows, const char* controller, const std::string& key,
                 const sim::ClosedLoopResult& r) {
  const std::string note = run_note(r);
  const std::string step_note =
      r.step.status == sim::StepMetricsStatus::kOk
          ? std::string()
          : std::string(sim::to_string(r.step.status)) + ": " + r.step.message;
  const struct {
    const char* index;
    const char* unit;
    double value;
    bool step;
  } cells[] = {{"IAE", "m", r.integral.iae, false},
               {"ISE", "m^2/s", r.integral.ise, false},
               {"OS", "%", r.step.overshoot_pct, true},
               {"RT", "s", r.step.rise_time, true},
               {"ST", "s", r.step.settling_time, true}};
  for (const auto& c : cells) {
    rows.push_back(row("Table 5", controller, c.index, "nominal", c.unit,
                       plant::paper_value(key + "." + c.index), ok_or_nan(r, c.value),
                       c.step && note.empty() ? step_note : note));
  }
}

}  // namespace

FuzzyRun run_pid(const plant::Parameters& parameters, const FuzzyScenario& scenario) {
  return run_pid(prepared(scenario, "pid"), parameters, scenario);
}

FuzzyRun run_stf_pid(const plant::Parameters& parameters, const FuzzyScenario& scenario) {
  return run_stf_pid(prepared(scenario, "stf-pid"), parameters);
}

std::vector<FuzzyTableRow> fuzzy_table4(const FuzzyScenario& scenario) {
  return fuzzy_table4(fuzzy_column_runs(scenario, 1));
}

std::vector<FuzzyTableRow> fuzzy_table5(const FuzzyScenario& scenario) {
  std::vector<FuzzyTableRow> rows;
  const plant::Parameters nominal = plant::nominal_parameters();
  for (const char* controller : {"PID", "STF-PID"}) {
    const bool pid = controller[0] == 'P';
    const std::string key = std::string("table5.") + (pid ? "PID" : "STF_PID");
    const FuzzyRun f = pid ? run_pid(nominal, scenario) : run_stf_pid(nominal, scenario);
    table5_rows(rows, controller, key, f.result);
  }
  return rows;
}

FuzzyFigures fuzzy_figures(const FuzzyScenario& scenario) {
  FuzzyFigures out;
  out.pid = run_pid(plant::nominal_parameters(), scenario);
  out.stf_pid = run_stf_pid(plant::nominal_parameters(), scenario);
  return out;
}

std::vector<ScalingSensitivityRow> fuzzy_scaling_sensitivity(const FuzzyScenario& scenario,
                                                             std::span<const double> factors) {
  const PreparedScenario stf_pid = prepared(scenario, "stf-pid");
  const auto& prototype = static_cast<const control::FuzzyPidController&>(*stf_pid.speed_law());
  const double ke = prototype.options().error_scale;
  const double kde = prototype.options().error_rate_scale;
  std::vector<ScalingSensitivityRow> rows;
  for (const double fe : factors) {
    for (const double fde : factors) {
      control::FuzzyPidController c = prototype;
      c.set_input_scales(fe * ke, fde * kde);
      const std::unique_ptr<control::Controller> inner = stf_pid.throttle_law()->clone();
      long clamped = 0;
      long samples = 0;
      const SampleObserver observer = [&](double, std::span<const double>,
                                          const control::Controller*) {
        const std::array<double, 2> x = c.scaled_inputs();
        ++samples;
        if (std::abs(x[0]) >= 0.1 || std::abs(x[1]) >= 0.1) ++clamped;
      };
      const sim::ClosedLoopResult r =
          stf_pid.run_with(sim::LoopLaws{&c, inner.get()}, observer).result;
      ScalingSensitivityRow s;
      s.error_scale = fe * ke;
      s.error_rate_scale = fde * kde;
      s.status = r.status;
      s.iae = ok_or_nan(r, r.integral.iae);
      s.ise = ok_or_nan(r, r.integral.ise);
      s.overshoot_pct = ok_or_nan(r, r.step.overshoot_pct);
      s.clamped_fraction =
          samples > 0 ? static_cast<double>(clamped) / static_cast<double>(samples) : kNaN;
      rows.push_back(s);
    }
  }
  return rows;
}

FuzzyColumnRuns fuzzy_column_runs(const FuzzyScenario& scenario, unsigned threads) {
  // The laws are designed here, on the calling thread (the STF-PID's surface once); each
  // worker runs on its own clones (PreparedScenario::run is const and thread-safe).
  const PreparedScenario pid = prepared(scenario, "pid");
  const PreparedScenario stf_pid = prepared(scenario, "stf-pid");
  FuzzyColumnRuns out;
  out.pid.resize(3);
  out.stf_pid.resize(3);
  robust::parallel_for(6, threads, [&](std::size_t k) {
    const std::size_t column = k % 3;
    const plant::Parameters p = plant::table1_parameters(column_of(column));
    if (k < 3) {
      out.pid[column] = run_pid(pid, p, scenario);
    } else {
      out.stf_pid[column] = run_stf_pid(stf_pid, p);
    }
  });
  return out;
}

std::vector<FuzzyTableRow> fuzzy_table4(const FuzzyColumnRuns& runs) {
  std::vector<FuzzyTableRow> rows;
  for (const char* controller : {"PID", "STF-PID"}) {
    const std::string key = std::string("table4.") + (controller[0] == 'P' ? "PID" : "STF_PID");
    const std::vector<FuzzyRun>& column_runs = controller[0] == 'P' ? runs.pid : runs.stf_pid;
    for (const char* index : {"IAE", "ISE"}) {
      for (std::size_t c = 0; c < column_runs.size(); ++c) {
        const char* column = kColumnNames[c];
        const sim::ClosedLoopResult& r = column_runs[c].result;
        const double ours = ok_or_nan(r, index[1] == 'A' ? r.integral.iae : r.integral.ise);
        rows.push_back(row("Table 4", controller, index, column, index[1] == 'A' ? "m" : "m^2/s",
                           plant::paper_value(key + "." + index + "." + column), ours,
                           run_note(r)));
      }
    }
  }
  return rows;
}

std::vector<FuzzyTableRow> fuzzy_table5(const FuzzyColumnRuns& runs) {
  std::vector<FuzzyTableRow> rows;
  for (const char* controller : {"PID", "STF-PID"}) {
    const bool pid = controller[0] == 'P';
    const std::string key = std::string("table5.") + (pid ? "PID" : "STF_PID");
    table5_rows(rows, controller, key, (pid ? runs.pid : runs.stf_pid).at(1).result);
  }
  return rows;
}

}  // namespace hevctl::study
