// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl simulate`: one nonlinear closed-loop run (study::Scenario): the paper's cascade
// (Fig. 3) or the single loop of Table 7, with any controller.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/config_file.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/scenario_options.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/json_util.h"
#include "hevctl/report/simulation_output.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/study/scenario.h"

namespace hevctl::cli {

namespace {

struct SimulateOptions {
  study::Scenario scenario;
  std::string config;
  int repeat = 1;
  OutputOptions output;
};

// Applies a TOML config (the scenario's keys, plus out and json; '-' or '_'): values given on
// the command line win. Unknown keys, wrong types and unreadable files are bad input.
void apply_config(SimulateOptions& o, const CLI::App& cmd) {
  const std::string text = core::read_text_file(o.config, "--config");
  const std::set<std::string> given = given_flags(cmd);
  const std::vector<std::string> others =
      apply_config_text(study::scenario_fields(), o.scenario, text, o.config, given);
  if (others.empty()) return;
  // out and json are the command's own keys; anything else is unknown.
  const toml::table doc = toml::parse(text, o.config);
  for (const std::string& key : others) {
    const toml::node* node = doc.get(key);
    if (node == nullptr) {
      std::string underscored = key;
      for (char& c : underscored) c = c == '-' ? '_' : c;
      node = doc.get(underscored);
    }
    if (key == "out" && node != nullptr && !given.contains("out")) {
      const std::optional<std::string> v = node->value<std::string>();
      if (!v) throw std::invalid_argument("--config " + o.config + ": 'out' must be a string");
      o.output.out = *v;
    } else if (key == "json" && node != nullptr && !given.contains("json")) {
      const std::optional<bool> v = node->value<bool>();
      if (!v || !node->is_boolean()) {
        throw std::invalid_argument("--config " + o.config + ": 'json' must be true or false");
      }
      o.output.json = *v;
    } else if (key != "out" && key != "json") {
      throw std::invalid_argument("--config " + o.config + ": unknown key '" + core::excerpt(key) +
                                  "'");
    }
  }
}

// The summary printed without --json, from the result's structs.
void print_summary(const study::SimulationResult& res) {
  const sim::ClosedLoopResult& r = res.run.result;
  const study::RunAssumptions& a = res.assumptions;
  std::cout << "status            " << sim::to_string(r.status) << "\n"
            << "controller        " << a.controller_name << " (" << sim::to_string(a.loop)
            << " loop, " << core::name_of(study::kRealizationNames, a.realization) << ")\n"
            << "IAE               " << core::format_number(r.integral.iae) << " m\n"
            << "ISE               " << core::format_number(r.integral.ise) << " m^2/s\n"
            << "ITAE              " << core::format_number(r.integral.itae) << " m s\n"
            << "final error       " << core::format_number(r.final_error) << " m/s\n";
  // A run that could not start has no step to describe.
  if (r.status != sim::RunStatus::kInfeasibleStart) {
    std::cout << "first step        ";
    if (r.step.status == sim::StepMetricsStatus::kOk) {
      std::cout << "overshoot " << core::format_number(r.step.overshoot_pct) << " %, rise "
                << core::format_number(r.step.rise_time) << " s, settling "
                << core::format_number(r.step.settling_time) << " s\n";
    } else {
      std::cout << sim::to_string(r.step.status)
                << (r.step.message.empty() ? "" : ": " + r.step.message) << "\n";
    }
  }
  if (res.drive) {
    const sim::DriveQualityRatings& dq = res.drive->quality.ratings;
    const sim::TraceTolerance& tt = res.drive->quality.tolerance;
    auto num = [](double x) { return core::format_number(x, 4); };
    std::cout << "J2951             ER " << num(dq.er_pct) << " %, DR " << num(dq.dr_pct)
              << " %, EER " << num(dq.eer_pct) << " %, ASCR " << num(dq.ascr_pct) << " %, IWR "
              << num(dq.iwr_pct) << " %, RMSSE " << num(dq.rmsse_mps) << " m/s\n"
              << "trace tolerance   " << tt.violations << " violations ("
              << num(tt.violation_time_s) << " s), " << tt.short_excursions
              << " excursions under 2 s\n"
              << "closed throttle   reference decelerates beyond it for "
              << num(res.drive->closed_throttle.unreachable_time_s) << " s"
              << (res.brake ? " (the friction brake's work)\n"
                            : " (no friction brake in this run)\n");
  }
  if (res.brake) {
    std::cout << "brake             applied for " << core::format_number(r.braking_time_s, 4)
              << " s, " << r.brake_holds << " standstill holds\n";
  }
  std::cout << "solver            " << res.solver.name;
  if (res.solver.fallback) {
    std::cout << " (" << r.exponential_steps << " samples; " << sim::to_string(*res.solver.fallback)
              << " for the rest)";
  }
  std::cout << ", " << r.counters.steps << " steps, " << r.counters.rhs_evals
            << " rhs evaluations, " << core::format_number(r.elapsed_s) << " s\n";
}

int run_simulate(const SimulateOptions& options) {
  const study::Scenario& sc = options.scenario;
  const OutputOptions& o = options.output;
  const study::PreparedScenario p(sc);
  // --repeat runs the whole scenario N times: the steps of all of them are bounded together.
  const double steps = p.scenario().t_final / p.scenario().sample_period * options.repeat;
  if (steps > sc.max_steps) {
    throw std::invalid_argument("--repeat " + std::to_string(options.repeat) + ": " +
                                core::format_value(std::ceil(steps)) +
                                " samples in all, beyond the limit of " +
                                core::format_value(sc.max_steps) + " (--max-steps N lifts it)");
  }
  // Every option is valid by now (and gnuplot there when it draws): only then does --out come
  // into existence.
  const bool draw = figures_wanted(o.out, o.no_figures);
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  // --repeat: the same run again (identical results); the median of the integration times.
  const study::SimulationResult result = study::simulate(p, options.repeat);
  const sim::ClosedLoopResult& r = result.run.result;

  nlohmann::json j = report::simulation_json(result);
  if (!o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    batch.add(dir / "trajectory.csv", sim::to_csv(r.trajectory));
    batch.add(dir / "metrics.json", j.dump(2) + "\n");
    // Wall time only in timings.json: every other file is a function of the inputs alone.
    batch.add(dir / "timings.json", report::timings_json({{"integration", r.elapsed_s}}));
    if (draw) write_figures(study::simulation_figures(p, r), o.out, "hevctl simulate");
    batch.commit();
  }
  if (o.json) {
    j["solver"]["elapsed_s"] = r.elapsed_s;
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(result);
  }
  // The step metrics' status is reported, not failed on: the paper's own scenario does not
  // settle in the 2 % band within its first step's window (6-12 s) with any of the controllers.
  if (r.status != sim::RunStatus::kOk) throw NumericalFailure(r.message);
  return kExitOk;
}

}  // namespace

void register_simulate(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, o] = add_command<SimulateOptions>(
      app, run, "simulate",
      "One nonlinear closed-loop run (cascade or single loop) of any controller",
      [](SimulateOptions& options, const CLI::App& c) {
        if (!options.config.empty()) apply_config(options, c);
        return run_simulate(options);
      });
  add_config_option(cmd, o.config);
  add_scenario_options(cmd, o.scenario);
  cmd.add_option("--repeat", o.repeat,
                 "timing studies: run N times and report the median integration time as "
                 "solver.elapsed_s (the results are identical)")
      ->check(CLI::Range(1, 1000));
  add_output_options(cmd, o.output,
                     "trajectory.csv, metrics.json, timings.json and the figures (fig-*, "
                     "figures.html)",
                     Figures::kUnlessNoFigures);
}

}  // namespace hevctl::cli
