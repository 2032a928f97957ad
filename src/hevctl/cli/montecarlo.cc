// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl montecarlo`: Table 7's "Uncertain" rows by sampling Table 1's box (LTI mode), the
// IAE/ISE of the nonlinear closed loop over the same samples (nonlinear mode), and the
// physical-box worst case (--worst-case). Parsing and printing only; the work is in
// study/monte_carlo.h and study/physical_box.h. See docs/montecarlo.md.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/scenario_options.h"
#include "hevctl/core/format.h"
#include "hevctl/core/name_table.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/sim/ode.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// The nonlinear mode's scenario defaults are simulate's: Dormand-Prince at rtol 1e-6
// (docs/simulator.md has the work-precision study).
study::Scenario montecarlo_scenario_defaults() { return study::Scenario{}; }

struct MonteCarloCliOptions {
  std::string controller;
  std::string mode = "lti";
  study::Scenario scenario = montecarlo_scenario_defaults();
  std::string grade = "const:10";
  std::string samples = "20";
  std::string seed = "1";
  unsigned threads = 0;
  std::string sampling = "uniform";
  std::string integrator;  // the legacy spelling of --solver
  bool worst_case = false;
  std::string box = "derived";
  std::string box_samples = "4096";
  bool progress = false;
  bool json = false;
  std::string out;
};

std::size_t positive_count(const std::string& text, const char* what) {
  const std::optional<std::uint64_t> n = study::unsigned_number(text);
  if (!n || *n == 0) {
    throw std::invalid_argument(std::string(what) + " '" + text +
                                "': expected a positive integer number of samples");
  }
  return static_cast<std::size_t>(*n);
}

/// Progress on stderr, at most every 0.5 s, thread-safe (called from the workers).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  std::function<void(std::size_t, std::size_t)> callback() {
    if (!enabled_) return {};
    return [this](std::size_t done, std::size_t total) {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto now = std::chrono::steady_clock::now();
      if (done != total && now - last_ < std::chrono::milliseconds(500)) return;
      last_ = now;
      std::cerr << "montecarlo: " << done << "/" << total << " samples\n";
    };
  }

 private:
  bool enabled_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void print_stats(std::ostream& os, const char* name, const robust::Statistics& s) {
  char line[200];
  std::snprintf(line, sizeof line, "  %-18s %10s %10s %10s %10s %10s  (n = %zu)\n", name,
                core::format_number(s.min, 4).c_str(), core::format_number(s.p05, 4).c_str(),
                core::format_number(s.median, 4).c_str(), core::format_number(s.p95, 4).c_str(),
                core::format_number(s.max, 4).c_str(), s.count);
  os << line;
}

int run_lti(const MonteCarloCliOptions& o, const lti::TransferFunction& controller,
            const study::MonteCarloOptions& mc) {
  const study::LtiMonteCarloResult r = study::lti_monte_carlo(controller, mc);
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "samples.csv", report::lti_samples_csv(r));
    batch.commit();
  }
  const study::LtiSample& worst = r.samples[r.worst_index];
  if (o.json) {
    std::cout << report::lti_monte_carlo_json(o.controller, mc, r).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "montecarlo (lti): controller " << o.controller << ", " << r.samples.size()
            << " samples (" << robust::to_string(mc.scheme) << ", seed " << mc.seed << ")\n"
            << "stable " << r.stable_count << "/" << r.samples.size() << " ("
            << core::format_number(100.0 * r.stable_fraction, 4) << " %)\n"
            << "  figure                    min        p05     median        p95        max\n";
  print_stats(std::cout, "overshoot %", r.overshoot_pct);
  print_stats(std::cout, "rise time s", r.rise_time_s);
  print_stats(std::cout, "settling time s", r.settling_time_s);
  print_stats(std::cout, "gain margin dB", r.gain_margin_db);
  print_stats(std::cout, "phase margin deg", r.phase_margin_deg);
  std::cout << "least stable sample #" << r.worst_index << ": spectral abscissa "
            << core::format_number(worst.figures.spectral_abscissa, 4) << " 1/s\n"
            << "nominal: GM " << core::format_number(r.nominal.gain_margin_db, 4) << " dB, PM "
            << core::format_number(r.nominal.phase_margin_deg, 4) << " deg, RT "
            << core::format_number(r.nominal.rise_time_s, 4) << " s, ST "
            << core::format_number(r.nominal.settling_time_s, 4) << " s, OS "
            << core::format_number(r.nominal.overshoot_pct, 4) << " %\n";
  return kExitOk;
}

// The nonlinear mode's scenario: every simulate option, --grade also as a plain number of
// degrees (the older spelling) or random:per-sample (a random grade per sample).
study::Scenario nonlinear_scenario(const MonteCarloCliOptions& o, bool& per_sample_grade) {
  study::Scenario s = o.scenario;
  s.controller = o.controller;
  per_sample_grade = o.grade == "random:per-sample";
  if (per_sample_grade) {
    s.grade = "none";  // replaced sample by sample
  } else if (const std::optional<double> deg = study::finite_number(o.grade)) {
    s.grade = "const:" + o.grade;
    if (!(std::abs(*deg) < 90.0)) {
      throw std::invalid_argument("--grade " + o.grade +
                                  ": a grade must lie strictly between -90 and 90 degrees");
    }
  } else {
    s.grade = o.grade;
  }
  if (!o.integrator.empty()) {
    if (!core::is_name(sim::kIntegratorMethodNames, o.integrator)) {
      throw std::invalid_argument("--integrator '" + o.integrator + "': expected " +
                                  core::joined_names(sim::kIntegratorMethodNames));
    }
    s.solver = o.integrator;
  }
  return s;
}

int run_nonlinear(const MonteCarloCliOptions& o, const study::MonteCarloOptions& mc,
                  const study::PreparedScenario& scenario, const study::NonlinearOptions& nl) {
  const study::NonlinearMonteCarloResult r = study::nonlinear_monte_carlo(scenario, mc, nl);
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "samples.csv", report::nonlinear_samples_csv(r));
    batch.commit();
  }
  if (o.json) {
    std::cout << report::nonlinear_monte_carlo_json(o.controller, o.grade, mc, scenario, r).dump(2)
              << "\n";
    return kExitOk;
  }
  std::cout << "montecarlo (nonlinear): " << r.samples.size() << " samples ("
            << robust::to_string(mc.scheme) << ", seed " << mc.seed << "), controller "
            << o.controller << " (" << sim::to_string(scenario.topology()) << " loop, "
            << scenario.scenario().realization << "), grade " << o.grade << ", "
            << scenario.scenario().solver << "\n"
            << "finished ok " << r.ok_count << "/" << r.samples.size() << "\n"
            << "  figure                    min        p05     median        p95        max\n";
  print_stats(std::cout, "IAE m", r.iae);
  print_stats(std::cout, "ISE m^2/s", r.ise);
  std::cout << "nominal: IAE " << core::format_number(r.nominal.iae, 4) << " m, ISE "
            << core::format_number(r.nominal.ise, 4) << " m^2/s\n";
  return kExitOk;
}

int run_worst_case(const MonteCarloCliOptions& o, const lti::TransferFunction& controller) {
  study::PhysicalBoxOptions po;
  po.mode = study::lumped_mode_from_string(o.box);
  po.search.samples = positive_count(o.box_samples, "--box-samples");
  po.search.threads = o.threads;
  const std::optional<std::uint64_t> seed = study::unsigned_number(o.seed);
  po.search.seed = *seed;
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const study::PhysicalBoxResult r = study::physical_box_search(controller, o.controller, po);
  const study::IntervalPlantVerdict kharitonov = study::verdict_on_paper_interval_plant(controller);
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "worst_case.csv", report::worst_case_csv(r));
    batch.commit();
  }
  if (o.json) {
    std::cout << report::worst_case_json(r, kharitonov, po.search.scheme).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "worst case over the physical box (" << study::to_string(r.mode) << " J/B, "
            << r.box.dimension() << " parameters), controller " << o.controller << "\n"
            << "spectral abscissa " << core::format_number(r.worst_spectral_abscissa, 4)
            << " 1/s (nominal " << core::format_number(r.nominal_spectral_abscissa, 4)
            << "), found by " << to_string(r.search.stage) << "; "
            << (r.no_unstable_point_found ? "no unstable point found" : "UNSTABLE points found")
            << "\n";
  for (std::size_t i = 0; i < r.box.dimension(); ++i) {
    std::cout << "  " << r.box.names()[i] << " = " << core::format_number(r.search.worst[i], 4)
              << "\n";
  }
  std::cout << "  (J = " << core::format_number(r.worst_lumped.J, 4)
            << ", B = " << core::format_number(r.worst_lumped.B, 4) << ")\n";
  std::cout << "Kharitonov on the coefficient box (eq 61): "
            << (kharitonov.robustly_stable ? "robustly stable" : "not robustly stable")
            << (!kharitonov.robustly_stable && r.no_unstable_point_found
                    ? " -- conservative: the physical box's worst case is stable"
                    : "")
            << "\n";
  return kExitOk;
}

int run_montecarlo(const MonteCarloCliOptions& o) {
  if (o.mode == "nonlinear" && !o.worst_case) {
    const std::optional<std::uint64_t> seed = study::unsigned_number(o.seed);
    if (!seed) {
      throw std::invalid_argument("--seed '" + o.seed + "': expected a non-negative integer");
    }
    study::MonteCarloOptions mc;
    mc.samples = positive_count(o.samples, "--samples");
    mc.seed = *seed;
    mc.threads = o.threads;
    mc.scheme = robust::sampling_scheme_from_string(o.sampling);
    study::NonlinearOptions nl;
    std::optional<study::PreparedScenario> scenario;
    try {
      scenario.emplace(nonlinear_scenario(o, nl.random_grade_per_sample));
    } catch (const study::NumericalSetupError& e) {
      throw NumericalFailure(e.what());
    }
    // Every option is valid by now: only then does --out come into existence.
    if (!o.out.empty()) report::prepare_output_directory(o.out);
    Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
    mc.progress = progress.callback();
    return run_nonlinear(o, mc, *scenario, nl);
  }
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(o.controller, "--controller"), "--controller");
  const std::optional<std::uint64_t> seed = study::unsigned_number(o.seed);
  if (!seed) {
    throw std::invalid_argument("--seed '" + o.seed + "': expected a non-negative integer");
  }
  if (o.worst_case) return run_worst_case(o, controller);
  if (o.mode != "lti" && o.mode != "nonlinear") {
    throw std::invalid_argument("--mode '" + o.mode + "': expected lti or nonlinear");
  }
  study::MonteCarloOptions mc;
  mc.samples = positive_count(o.samples, "--samples");
  mc.seed = *seed;
  mc.threads = o.threads;
  mc.scheme = robust::sampling_scheme_from_string(o.sampling);
  // Every option is valid by now: only then does --out come into existence.
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
  mc.progress = progress.callback();
  return run_lti(o, controller, mc);
}

}  // namespace

void register_montecarlo(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<MonteCarloCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo",
      "Uncertain-parameter sweeps over Table 1's box: Table 7's statistics, IAE/ISE, worst cases");
  cmd->add_option("--controller", options->controller,
                  "controller (one grammar with simulate): gain:K, paper:NAME, a transfer "
                  "function, FILE.json from hinf/reduce --out; nonlinear mode also pid, "
                  "stf-pid, sm-mras")
      ->required();
  cmd->add_option("--mode", options->mode, "lti (eq 16 x eq 27 plants) or nonlinear (simulator)")
      ->capture_default_str();
  cmd->add_option("-n,--samples", options->samples, "number of samples (positive)")
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "seed (non-negative integer)")->capture_default_str();
  cmd->add_option("--threads", options->threads, "worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--sampling", options->sampling, "uniform | lhs | sobol")->capture_default_str();
  cmd->add_option("--grade", options->grade,
                  "nonlinear mode: none | const:DEG | DEG | random:SEED | random:per-sample (a "
                  "random grade per sample, seeded from the sample) | FILE.csv")
      ->capture_default_str();
  cmd->add_option("--integrator", options->integrator,
                  "nonlinear mode: dopri5, bs32, rk4 or cvode (the older spelling of --solver)");
  // The nonlinear mode takes every simulate option (the scenario); it varies the parameters.
  add_scenario_options(*cmd, options->scenario, {"--controller", "--grade", "--params"});
  cmd->add_flag("--worst-case", options->worst_case,
                "search the physical Table 1 box for the least stable closed loop instead");
  cmd->add_option("--box", options->box,
                  "worst-case box: derived (J, B from eq 6) or printed (J, B in Table 1's "
                  "printed intervals)")
      ->capture_default_str();
  cmd->add_option("--box-samples", options->box_samples, "worst-case Sobol' samples")
      ->capture_default_str();
  cmd->add_flag("--progress", options->progress,
                "progress lines on stderr (default: only when stderr is a terminal)");
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->add_option("--out", options->out, "write samples.csv (or worst_case.csv) here");
  cmd->callback([options, &run] { run = [options] { return run_montecarlo(*options); }; });
}

}  // namespace hevctl::cli
