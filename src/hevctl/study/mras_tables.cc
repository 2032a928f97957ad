// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/mras_tables.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/control/reference_model.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/study/comparison.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {
namespace {

std::string as_printed(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

std::string agreement(double paper, double exact, double textbook) {
  const bool e = compare_to_printed(as_printed(paper), exact) == ComparisonStatus::kReproduced;
  const bool t = compare_to_printed(as_printed(paper), textbook) == ComparisonStatus::kReproduced;
  if (e && t) return "both";
  if (e) return "exact";
  if (t) return "textbook";
  return "neither";
}

constexpr plant::TableColumn kColumns[] = {plant::TableColumn::kLower, plant::TableColumn::kNominal,
                                           plant::TableColumn::kUpper};
constexpr const char* kModels[] = {"rm1", "rm2"};

}  // namespace

std::vector<Table3Row> table3_reference_models() {
  std::vector<Table3Row> rows;
  for (const char* name : kModels) {
    const control::ReferenceModelSpec spec = control::paper_reference_model(name);
    const std::string key =
        std::string("table3.") + std::string(control::paper_reference_model_names(spec.name).key);
    const double z = spec.zeta;
    const double w = spec.omega_n;
    const lti::TransferFunction g = control::reference_model_transfer_function(spec);
    const lti::StepInfo info = lti::step_info(g);
    const double os_textbook =
        z < 1.0 ? 100.0 * std::exp(-std::numbers::pi * z / std::sqrt(1.0 - z * z)) : 0.0;
    const double st_textbook = 4.0 / (z * w);
    const double rt_textbook = (1.0 - 0.4167 * z + 2.917 * z * z) / w;
    const double ramp = 2.0 * z / w;
    const double st_paper = plant::paper_value(key + ".ST");
    const double os_paper = plant::paper_value(key + ".OS");
    const double ramp_paper = plant::paper_value(key + ".E_ss_ramp");
    const double step_paper = plant::paper_value(key + ".E_ss_step");
    rows.push_back({spec.name, "ST", "s", st_paper, info.settling_time, st_textbook,
                    agreement(st_paper, info.settling_time, st_textbook),
                    "2 % settling; textbook 4/(zeta omega_n)"});
    rows.push_back({spec.name, "OS", "%", os_paper, info.overshoot, os_textbook,
                    agreement(os_paper, info.overshoot, os_textbook),
                    "textbook exp(-pi zeta/sqrt(1-zeta^2)) is exact for this model"});
    rows.push_back({spec.name, "RT", "s", ramp_paper, info.rise_time, rt_textbook,
                    agreement(ramp_paper, info.rise_time, rt_textbook),
                    "the value printed in Table 3's last column equals 2 zeta/omega_n (" +
                        as_printed(ramp) + "), the ramp error, not a 10-90 % rise time"});
    rows.push_back({spec.name, "E_ss_step", "1", step_paper, 1.0 - g.dcgain(), 0.0,
                    agreement(step_paper, 1.0 - g.dcgain(), 0.0), "1 - G_m(0)"});
    rows.push_back({spec.name, "E_ss_ramp", "s", ramp_paper, ramp, ramp,
                    agreement(ramp_paper, ramp, ramp),
                    "unity-feedback loop L = G_m/(1 - G_m) = omega_n^2/(s(s + 2 zeta omega_n)),"
                    " e_ss = 1/K_v = 2 zeta/omega_n"});
  }
  return rows;
}

MrasRun run_sm_mras(const plant::Parameters& parameters, const control::SmMrasOptions& controller,
                    const MrasScenario& scenario) {
  if (scenario.series_every < 1) {
    throw std::invalid_argument("series_every must be >= 1, got " +
                                std::to_string(scenario.series_every));
  }
  Scenario sc;
  sc.start = scenario.start;
  sc.sample_period = scenario.sample_period;
  sc.t_final = scenario.t_final;
  sc.rtol = scenario.rtol;
  ControllerSpec spec = parse_controller_spec("sm-mras");
  spec.sm_mras = controller;
  ScenarioOverrides overrides;
  overrides.profile = scenario.profile;
  overrides.grade = scenario.grade;
  overrides.log_every = scenario.log_every;
  const PreparedScenario prepared(std::move(sc), std::move(spec), std::move(overrides));

  MrasRun run;
  control::AdaptationErrorIntegrals integrals;
  long samples = 0;
  long saturated = 0;
  long switches = 0;
  double last_switch = 0.0;
  const double h = scenario.sample_period;
  const double t_last = static_cast<double>(std::lround(scenario.t_final / h)) * h;
  MrasSeries& series = run.series;
  const SampleObserver observer = [&](double t, std::span<const double> x,
                                      const control::Controller* c) {
    if (c == nullptr) return;
    const control::Diagnostics d = c->diagnostics();
    integrals.add(t, d.adaptation_error);
    if (d.saturated) ++saturated;
    const double sw = d.switching_control;
    if (sw != 0.0) {
      if (last_switch != 0.0 && (sw > 0.0) != (last_switch > 0.0)) ++switches;
      last_switch = sw;
    }
    if (samples % scenario.series_every == 0 || t >= t_last - 0.5 * h) {
      const double v = x[plant::HevModel::kSpeed];
      series.t.push_back(t);
      series.reference.push_back(d.error + v);
      series.model_output.push_back(d.model_output);
      series.speed.push_back(v);
      series.adaptation_error.push_back(d.adaptation_error);
      series.sliding_variable.push_back(d.sliding_variable);
      series.equivalent_control.push_back(d.equivalent_control);
      series.switching_control.push_back(d.switching_control);
      series.theta_ref.push_back(d.output);
      series.theta.push_back(x[plant::HevModel::kAngle]);
    }
    ++samples;
  };
  run.loop = prepared.run(parameters, nullptr, observer).result;
  // β at the series instants from the profile (a grade by distance would need the position,
  // which the loop's trajectory has at its own log instants).
  for (std::size_t i = 0; i < series.t.size(); ++i) {
    double beta = scenario.grade.beta(series.t[i], 0.0);
    if (scenario.grade.domain() == sim::GradeDomain::kDistance) {
      beta = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t j = 0; j < run.loop.trajectory.t.size(); ++j) {
        if (std::abs(run.loop.trajectory.t[j] - series.t[i]) < 0.5 * h) {
          beta = run.loop.trajectory.beta[j];
          break;
        }
      }
    }
    series.grade.push_back(beta);
  }
  run.iaae = integrals.iaae();
  run.isae = integrals.isae();
  run.max_abs_error = integrals.max_abs();
  const double duration = run.loop.t_end > 0.0 ? run.loop.t_end : 1.0;
  run.saturated_fraction =
      samples > 0 ? static_cast<double>(saturated) / static_cast<double>(samples) : 0.0;
  run.switching_rate = static_cast<double>(switches) / duration;
  return run;
}

std::vector<Table6Row> table6_sm_mras(const MrasScenario& scenario,
                                      void (*configure)(control::SmMrasOptions&)) {
  std::vector<Table6Row> rows;
  for (const char* name : kModels) {
    control::SmMrasOptions options = control::paper_sm_mras_options(name, scenario.sample_period);
    if (configure != nullptr) configure(options);
    const std::string key =
        std::string("table6.") + std::string(control::paper_reference_model_names(name).key);
    for (plant::TableColumn column : kColumns) {
      const std::string col = std::string(plant::to_string(column));
      const MrasRun run = run_sm_mras(plant::table1_parameters(column), options, scenario);
      Table6Row row;
      row.model = name;
      row.column = col;
      row.iaae_paper = plant::paper_value(std::string(key).append(".IAAE.").append(col));
      row.isae_paper = plant::paper_value(std::string(key).append(".ISAE.").append(col));
      row.iaae = run.iaae;
      row.isae = run.isae;
      row.status = run.loop.status;
      row.message = run.loop.message;
      row.saturated_fraction = run.saturated_fraction;
      row.switching_rate = run.switching_rate;
      rows.push_back(row);
    }
  }
  return rows;
}

std::vector<MrasFigureRun> fig11_12_sm_mras(const MrasScenario& scenario) {
  std::vector<MrasFigureRun> runs;
  for (const char* name : kModels) {
    const control::SmMrasOptions options =
        control::paper_sm_mras_options(name, scenario.sample_period);
    for (plant::TableColumn column : kColumns) {
      runs.push_back({name, std::string(plant::to_string(column)),
                      run_sm_mras(plant::table1_parameters(column), options, scenario)});
    }
  }
  return runs;
}

std::vector<MrasFigureRun> sm_mras_column_runs(const MrasScenario& scenario, unsigned threads) {
  std::vector<MrasFigureRun> runs(6);
  robust::parallel_for(6, threads, [&](std::size_t k) {
    const char* model = k < 3 ? "rm1" : "rm2";
    const std::size_t column = k % 3;
    const control::SmMrasOptions options =
        control::paper_sm_mras_options(model, scenario.sample_period);
    runs[k] = {model, std::string(plant::to_string(kColumns[column])),
               run_sm_mras(plant::table1_parameters(kColumns[column]), options, scenario)};
  });
  return runs;
}

std::vector<Table6Row> table6_sm_mras(const std::vector<MrasFigureRun>& runs) {
  std::vector<Table6Row> rows;
  for (const MrasFigureRun& r : runs) {
    const std::string key =
        std::string("table6.") + std::string(control::paper_reference_model_names(r.model).key);
    Table6Row row;
    row.model = r.model;
    row.column = r.column;
    row.iaae_paper = plant::paper_value(key + ".IAAE." + r.column);
    row.isae_paper = plant::paper_value(key + ".ISAE." + r.column);
    row.iaae = r.run.iaae;
    row.isae = r.run.isae;
    row.status = r.run.loop.status;
    row.message = r.run.loop.message;
    row.saturated_fraction = r.run.saturated_fraction;
    row.switching_rate = r.run.switching_rate;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace hevctl::study
