// SPDX-License-Identifier: GPL-3.0-or-later
// The Monte Carlo runner of `hevctl montecarlo` and `hevctl merge` (cli/montecarlo.h): the study
// (study/monte_carlo.h) run or summarized from the merged samples, its files written by report,
// its summary printed here.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <toml++/toml.h>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/montecarlo.h"
#include "hevctl/core/format.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/monte_carlo_scenario.h"

namespace hevctl::cli {

namespace {

// The scenario's option `key` as its flag and TOML spell it (study::scenario_toml): the CLI
// hashes and prints option text, and reads no Scenario member.
std::string scenario_option(const study::Scenario& scenario, std::string_view key) {
  return toml::parse(study::scenario_toml(scenario))[key].value_or(std::string());
}

// The files a run's options name (a controller file, a grade or profile CSV, a --params TOML,
// fuzzy rules), as the options spell them, each with its contents' FNV-1a-64.
std::map<std::string, std::string> input_files(const study::MonteCarloRun& run) {
  const toml::table scenario = toml::parse(study::scenario_toml(run.scenario));
  std::map<std::string, std::string> inputs;
  std::vector<std::string> values = {run.controller, run.grade};
  for (const char* key : {"controller", "fuzzy-rules", "params", "grade", "profile"}) {
    values.push_back(scenario[key].value_or(std::string()));
  }
  for (const std::string& value : values) {
    std::error_code ec;
    if (value.empty() || !std::filesystem::is_regular_file(value, ec)) continue;
    inputs.emplace(value, report::fnv1a64_file(value));
  }
  return inputs;
}

// Shard I of N's file, atomically (a killed shard leaves no half-written file).
int write_shard(const MonteCarloRequest& r,
                const std::function<std::string(const study::ShardHeader&)>& shard_text) {
  const study::ShardHeader h =
      report::shard_header(r.run, *r.shard, input_files(r.run), HEVCTL_VERSION);
  report::FileBatch batch;
  const std::filesystem::path path =
      std::filesystem::path(r.out) / report::shard_file_name(h.shard, h.shards);
  batch.add(path, shard_text(h));
  batch.commit();
  std::cout << "montecarlo: shard " << h.shard << "/" << h.shards << ", samples [" << h.first
            << ", " << h.last << ") of " << h.samples << " -> " << path.string() << "\n";
  return kExitOk;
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

void print_coverage(const study::MergedSamples* merged) {
  if (merged != nullptr && !merged->coverage.empty()) {
    std::cout << "coverage: " << merged->coverage << "\n";
  }
}

void add_coverage(nlohmann::json& j, const study::MergedSamples* merged) {
  if (merged != nullptr && !merged->coverage.empty()) j["coverage"] = merged->coverage;
}

constexpr const char* kStatisticsHeading =
    "  figure                    min        p05     median        p95        max\n";

int run_lti(const MonteCarloRequest& r, const study::MonteCarloOptions& mc,
            const lti::TransferFunction& controller, const study::MergedSamples* merged,
            bool draw) {
  if (r.shard) {
    return write_shard(r, [&](const study::ShardHeader& h) {
      return report::lti_shard_text(
          h, study::lti_monte_carlo_samples(controller, mc, h.first, h.last));
    });
  }
  const study::LtiMonteCarloResult res =
      merged != nullptr ? study::lti_monte_carlo_summary(controller, mc, merged->lti)
                        : study::lti_monte_carlo(controller, mc);
  if (!r.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(r.out) / "samples.csv", report::lti_samples_csv(res));
    if (draw) {
      write_figures(study::lti_monte_carlo_figures(res, r.run.controller), r.out,
                    "hevctl montecarlo");
    }
    batch.commit();
  }
  if (r.json) {
    nlohmann::json j = report::lti_monte_carlo_json(r.run.controller, mc, res);
    add_coverage(j, merged);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  print_coverage(merged);
  const study::LoopFigures& n = res.nominal;
  std::cout << "montecarlo (lti): controller " << r.run.controller << ", " << res.samples.size()
            << " samples (" << robust::to_string(mc.scheme) << ", seed " << mc.seed << ")\n"
            << "stable " << res.stable_count << "/" << res.samples.size() << " ("
            << core::format_number(100.0 * res.stable_fraction, 4) << " %)\n"
            << kStatisticsHeading;
  print_statistics(std::cout, "overshoot %", res.overshoot_pct);
  print_statistics(std::cout, "rise time s", res.rise_time_s);
  print_statistics(std::cout, "settling time s", res.settling_time_s);
  print_statistics(std::cout, "gain margin dB", res.gain_margin_db);
  print_statistics(std::cout, "phase margin deg", res.phase_margin_deg);
  std::cout << "least stable sample #" << res.worst_index << ": spectral abscissa "
            << core::format_number(res.samples[res.worst_index].figures.spectral_abscissa, 4)
            << " 1/s\n"
            << "nominal: GM " << core::format_number(n.gain_margin_db, 4) << " dB, PM "
            << core::format_number(n.phase_margin_deg, 4) << " deg, RT "
            << core::format_number(n.rise_time_s, 4) << " s, ST "
            << core::format_number(n.settling_time_s, 4) << " s, OS "
            << core::format_number(n.overshoot_pct, 4) << " %\n";
  return kExitOk;
}

int run_nonlinear(const MonteCarloRequest& r, const study::MonteCarloOptions& mc,
                  const study::PreparedScenario& scenario, const study::NonlinearOptions& nl,
                  const study::MergedSamples* merged, bool draw) {
  if (r.shard) {
    return write_shard(r, [&](const study::ShardHeader& h) {
      return report::nonlinear_shard_text(
          h, study::nonlinear_monte_carlo_samples(scenario, mc, nl, h.first, h.last));
    });
  }
  const study::NonlinearMonteCarloResult res =
      merged != nullptr ? study::nonlinear_monte_carlo_summary(scenario, mc, nl, merged->nonlinear)
                        : study::nonlinear_monte_carlo(scenario, mc, nl);
  if (!r.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(r.out) / "samples.csv", report::nonlinear_samples_csv(res));
    if (draw) {
      write_figures(study::nonlinear_monte_carlo_figures(res, scenario, nl.speed_times), r.out,
                    "hevctl montecarlo");
    }
    batch.commit();
  }
  if (r.json) {
    nlohmann::json j =
        report::nonlinear_monte_carlo_json(r.run.controller, r.run.grade, mc, scenario, res);
    add_coverage(j, merged);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  print_coverage(merged);
  std::cout << "montecarlo (nonlinear): " << res.samples.size() << " samples ("
            << robust::to_string(mc.scheme) << ", seed " << mc.seed << "), controller "
            << r.run.controller << " (" << sim::to_string(scenario.topology()) << " loop, "
            << scenario_option(scenario.scenario(), "realization") << "), grade " << r.run.grade
            << ", " << scenario_option(scenario.scenario(), "solver") << "\n"
            << "finished ok " << res.ok_count << "/" << res.samples.size() << "\n"
            << kStatisticsHeading;
  print_statistics(std::cout, "IAE m", res.iae);
  print_statistics(std::cout, "ISE m^2/s", res.ise);
  std::cout << "nominal: IAE " << core::format_number(res.nominal.iae, 4) << " m, ISE "
            << core::format_number(res.nominal.ise, 4) << " m^2/s\n";
  return kExitOk;
}

}  // namespace

void print_statistics(std::ostream& os, const char* name, const robust::Statistics& s) {
  char line[200];
  std::snprintf(line, sizeof line, "  %-18s %10s %10s %10s %10s %10s  (n = %zu)\n", name,
                core::format_number(s.min, 4).c_str(), core::format_number(s.p05, 4).c_str(),
                core::format_number(s.median, 4).c_str(), core::format_number(s.p95, 4).c_str(),
                core::format_number(s.max, 4).c_str(), s.count);
  os << line;
}

int run_monte_carlo(const MonteCarloRequest& r, const study::MergedSamples* merged,
                    bool check_only) {
  study::MonteCarloOptions mc;
  mc.samples = r.run.samples;
  mc.seed = r.run.seed;
  mc.scheme = r.run.scheme;
  mc.threads = r.threads;
  std::optional<lti::TransferFunction> controller;
  study::NonlinearOptions nl;
  std::optional<study::PreparedScenario> scenario;
  if (r.run.mode == study::MonteCarloMode::kNonlinear) {
    // An inner PI that cannot be tuned is a numerical failure (exit 1): cli::add_command.
    scenario.emplace(study::nonlinear_monte_carlo_scenario(
        r.run.scenario, r.run.controller, r.run.grade, nl.random_grade_per_sample));
  } else {
    controller = study::controller_transfer_function(
        study::parse_controller_spec(r.run.controller, "--controller"), "--controller");
  }
  // Every option is valid by now (and gnuplot there when it draws: a shard does not, a
  // nonlinear one keeps the speed traces for the merge's envelope): only then --out.
  const bool draw = !r.shard && figures_wanted(r.out, r.no_figures);
  if (check_only) return kExitOk;
  if (scenario && (draw || r.shard) && mc.samples <= study::kMaxEnvelopeSamples) {
    nl.speed_times = study::monte_carlo_speed_times(scenario->scenario());
  }
  if (!r.out.empty()) report::prepare_output_directory(r.out);
  Progress progress(r.progress || ::isatty(STDERR_FILENO) == 1);
  mc.progress = progress.callback();
  return scenario ? run_nonlinear(r, mc, *scenario, nl, merged, draw)
                  : run_lti(r, mc, *controller, merged, draw);
}

}  // namespace hevctl::cli
