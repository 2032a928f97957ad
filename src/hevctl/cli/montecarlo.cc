// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl montecarlo`: Table 7's "Uncertain" rows by sampling Table 1's box (LTI mode), the
// IAE/ISE of the nonlinear closed loop over the same samples (nonlinear mode), and the
// physical-box worst case (--worst-case). Parsing and printing only; the work is in
// study/monte_carlo.h and study/physical_box.h. See docs/montecarlo.md.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/scenario_options.h"
#include "hevctl/core/format.h"
#include "hevctl/core/name_table.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/robust/quantile_sketch.h"
#include "hevctl/sim/ode/ode.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/monte_carlo_scenario.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// The samples one process holds by default (--max-mc-samples): about 2 GB (docs/campaigns.md).
constexpr std::size_t kDefaultMaxSamples = 1000000;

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
  std::string shard;  // "I/N": run only shard I of N and write its shard file to --out
  bool no_figures = false;
  std::size_t max_samples = kDefaultMaxSamples;  // held by one process (--max-mc-samples)
};

// The files a run's options name (a controller file, a grade or profile CSV, a --params TOML,
// fuzzy rules): every option value that names a regular file, with its contents' FNV-1a-64.
std::map<std::string, std::string> input_files(const MonteCarloCliOptions& o) {
  std::map<std::string, std::string> inputs;
  const study::Scenario& s = o.scenario;
  for (const std::string* value :
       {&o.controller, &o.grade, &s.controller, &s.fuzzy_rules, &s.params, &s.grade, &s.profile}) {
    std::error_code ec;
    if (value->empty() || !std::filesystem::is_regular_file(*value, ec)) continue;
    inputs.emplace(*value, report::fnv1a64_file(*value));
  }
  return inputs;
}

// The samples of a run that merge provides (from shard files) instead of computing them.
struct ProvidedSamples {
  std::vector<study::LtiSample> lti;
  std::vector<study::NonlinearSample> nonlinear;
  std::string coverage;  // "" when complete; else what --allow-missing merged
};

// The options that define a run's samples and results, as a shard header carries them.
nlohmann::json run_options_json(const MonteCarloCliOptions& o) {
  return {{"controller", o.controller},
          {"mode", o.mode},
          {"grade", o.grade},
          {"samples", o.samples},
          {"seed", o.seed},
          {"sampling", o.sampling},
          {"integrator", o.integrator},
          {"scenario", study::scenario_toml(o.scenario)}};
}

MonteCarloCliOptions run_options_from_json(const nlohmann::json& j) {
  MonteCarloCliOptions o;
  o.controller = j.at("controller").get<std::string>();
  o.mode = j.at("mode").get<std::string>();
  o.grade = j.at("grade").get<std::string>();
  o.samples = j.at("samples").get<std::string>();
  o.seed = j.at("seed").get<std::string>();
  o.sampling = j.at("sampling").get<std::string>();
  o.integrator = j.at("integrator").get<std::string>();
  study::apply_scenario_toml(o.scenario, j.at("scenario").get<std::string>(), "shard header", {});
  return o;
}

std::string command_line(const MonteCarloCliOptions& o) {
  std::string c = "hevctl montecarlo --controller '" + o.controller + "' --mode " + o.mode +
                  " -n " + o.samples + " --seed " + o.seed + " --sampling " + o.sampling;
  if (o.mode == "nonlinear") {
    c += " --grade '" + o.grade + "'";
    if (!o.integrator.empty()) c += " --integrator " + o.integrator;
    c += " (scenario: " + std::to_string(study::scenario_keys().size()) + " keys in options)";
  }
  return c;
}

// --shard I/N as (I, N); throws std::invalid_argument naming the value.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text, std::size_t samples) {
  const std::size_t slash = text.find('/');
  const std::optional<std::uint64_t> i =
      slash == std::string::npos ? std::nullopt : study::unsigned_number(text.substr(0, slash));
  const std::optional<std::uint64_t> n =
      slash == std::string::npos ? std::nullopt : study::unsigned_number(text.substr(slash + 1));
  if (!i || !n || *n == 0 || *i >= *n || *n > samples || *n > report::kMaxShards) {
    throw std::invalid_argument("--shard '" + report::clipped(text) +
                                "': expected I/N with 0 <= I < N <= the number of samples (" +
                                std::to_string(samples) +
                                ") and N <= " + std::to_string(report::kMaxShards));
  }
  return {static_cast<std::size_t>(*i), static_cast<std::size_t>(*n)};
}

report::ShardHeader shard_header(const MonteCarloCliOptions& o, const study::MonteCarloOptions& mc,
                                 std::size_t shard, std::size_t shards) {
  report::ShardHeader h;
  h.version = HEVCTL_VERSION;
  h.options = run_options_json(o).dump();
  h.command = command_line(o);
  h.mode = o.mode;
  h.seed = mc.seed;
  h.samples = mc.samples;
  h.shards = shards;
  h.shard = shard;
  std::tie(h.first, h.last) = study::shard_range(mc.samples, shard, shards);
  h.inputs = input_files(o);
  h.numerics = report::numerical_libraries();
  h.digest = report::shard_digest(h);
  return h;
}

void write_shard(const MonteCarloCliOptions& o, const report::ShardHeader& h,
                 const std::string& text) {
  report::FileBatch batch;  // atomic: a killed shard leaves no half-written file
  const std::filesystem::path path =
      std::filesystem::path(o.out) / report::shard_file_name(h.shard, h.shards);
  batch.add(path, text);
  batch.commit();
  std::cout << "montecarlo: shard " << h.shard << "/" << h.shards << ", samples [" << h.first
            << ", " << h.last << ") of " << h.samples << " -> " << path.string() << "\n";
}

std::size_t positive_count(const std::string& text, const char* what) {
  const std::optional<std::uint64_t> n = study::unsigned_number(text);
  if (!n || *n == 0) {
    throw std::invalid_argument(std::string(what) + " '" + report::clipped(text) +
                                "': expected a positive integer number of samples");
  }
  return static_cast<std::size_t>(*n);
}

// -n as montecarlo takes it: at most kMaxCampaignSamples, and at most --max-mc-samples of them in
// this process (the whole run, or the shard's range); returns N and the shard (I, N) if any.
std::pair<std::size_t, std::optional<std::pair<std::size_t, std::size_t>>> checked_samples(
    const MonteCarloCliOptions& o, bool merged) {
  const std::optional<std::uint64_t> n = study::unsigned_number(o.samples);
  if (!n || *n == 0) {
    throw std::invalid_argument("--samples '" + report::clipped(o.samples) +
                                "': expected a positive integer number of samples, at most " +
                                std::to_string(o.max_samples) +
                                " in one process (--max-mc-samples) and " +
                                std::to_string(report::kMaxCampaignSamples) + " in a run");
  }
  const auto samples = static_cast<std::size_t>(*n);
  if (samples > report::kMaxCampaignSamples) {
    throw std::invalid_argument("--samples " + o.samples + ": at most " +
                                std::to_string(report::kMaxCampaignSamples) +
                                " samples in a run, sharded or not");
  }
  std::optional<std::pair<std::size_t, std::size_t>> shard;
  std::size_t held = samples;
  if (!o.shard.empty()) {
    shard = parse_shard(o.shard, samples);
    const auto [first, last] = study::shard_range(samples, shard->first, shard->second);
    held = last - first;
  }
  if (!merged && held > o.max_samples) {
    throw std::invalid_argument(
        "--samples " + o.samples + (o.shard.empty() ? "" : " --shard " + o.shard) + ": " +
        std::to_string(held) + " samples in one process, more than --max-mc-samples " +
        std::to_string(o.max_samples) +
        " (about 2 kB each): shard the run (--shard I/N, hevctl campaign) or raise "
        "--max-mc-samples");
  }
  return {samples, shard};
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

// Whether this run draws: montecarlo or merge --out without --no-figures, not a shard (a
// nonlinear shard keeps the speed traces for the merge's envelope). Checks gnuplot: call it
// before --out is created.
bool run_draws(const MonteCarloCliOptions& o) {
  return o.shard.empty() && figures_wanted(o.out, o.no_figures);
}

using ShardIndex = std::optional<std::pair<std::size_t, std::size_t>>;

int run_lti(const MonteCarloCliOptions& o, const lti::TransferFunction& controller,
            const study::MonteCarloOptions& mc, const ShardIndex& shard_index,
            const ProvidedSamples* provided, bool draw) {
  if (shard_index) {
    const auto [shard, shards] = *shard_index;
    const report::ShardHeader h = shard_header(o, mc, shard, shards);
    write_shard(
        o, h,
        report::lti_shard_text(h, study::lti_monte_carlo_samples(controller, mc, h.first, h.last)));
    return kExitOk;
  }
  const study::LtiMonteCarloResult r =
      provided != nullptr ? study::lti_monte_carlo_summary(controller, mc, provided->lti)
                          : study::lti_monte_carlo(controller, mc);
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "samples.csv", report::lti_samples_csv(r));
    if (draw) {
      write_figures(report::lti_monte_carlo_figures(r, o.controller), o.out, "hevctl montecarlo");
    }
    batch.commit();
  }
  const study::LtiSample& worst = r.samples[r.worst_index];
  if (o.json) {
    nlohmann::json j = report::lti_monte_carlo_json(o.controller, mc, r);
    if (provided != nullptr && !provided->coverage.empty()) j["coverage"] = provided->coverage;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  if (provided != nullptr && !provided->coverage.empty()) {
    std::cout << "coverage: " << provided->coverage << "\n";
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
// degrees (the older spelling) or random:per-sample (study::nonlinear_monte_carlo_scenario),
// and --integrator, the legacy spelling of --solver.
study::Scenario nonlinear_scenario(const MonteCarloCliOptions& o, bool& per_sample_grade) {
  study::Scenario s =
      study::nonlinear_monte_carlo_scenario(o.scenario, o.controller, o.grade, per_sample_grade);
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
                  const study::PreparedScenario& scenario, const study::NonlinearOptions& nl,
                  const ShardIndex& shard_index, const ProvidedSamples* provided, bool draw) {
  if (shard_index) {
    const auto [shard, shards] = *shard_index;
    const report::ShardHeader h = shard_header(o, mc, shard, shards);
    write_shard(o, h,
                report::nonlinear_shard_text(
                    h, study::nonlinear_monte_carlo_samples(scenario, mc, nl, h.first, h.last)));
    return kExitOk;
  }
  const study::NonlinearMonteCarloResult r =
      provided != nullptr
          ? study::nonlinear_monte_carlo_summary(scenario, mc, nl, provided->nonlinear)
          : study::nonlinear_monte_carlo(scenario, mc, nl);
  if (!o.out.empty()) {
    report::FileBatch batch;
    batch.add(std::filesystem::path(o.out) / "samples.csv", report::nonlinear_samples_csv(r));
    if (draw) {
      write_figures(report::nonlinear_monte_carlo_figures(r, scenario, nl.speed_times), o.out,
                    "hevctl montecarlo");
    }
    batch.commit();
  }
  if (o.json) {
    nlohmann::json j = report::nonlinear_monte_carlo_json(o.controller, o.grade, mc, scenario, r);
    if (provided != nullptr && !provided->coverage.empty()) j["coverage"] = provided->coverage;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  if (provided != nullptr && !provided->coverage.empty()) {
    std::cout << "coverage: " << provided->coverage << "\n";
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

// Runs montecarlo, or merge with the shards' samples `provided`. Every option is checked
// before anything is computed or --out is created; `check_only` stops there (campaign's
// validation of each shard's command: the same checks, nothing run, nothing written).
int run_montecarlo(const MonteCarloCliOptions& o, const ProvidedSamples* provided = nullptr,
                   bool check_only = false) {
  if (!o.shard.empty() && o.worst_case) {
    throw std::invalid_argument("--shard: the --worst-case search is not sharded");
  }
  if (!o.shard.empty() && o.out.empty()) {
    throw std::invalid_argument("--shard " + report::clipped(o.shard) +
                                ": needs --out DIR for the shard file");
  }
  if (o.mode == "nonlinear" && !o.worst_case) {
    const std::optional<std::uint64_t> seed = study::unsigned_number(o.seed);
    if (!seed) {
      throw std::invalid_argument("--seed '" + report::clipped(o.seed) +
                                  "': expected a non-negative integer");
    }
    study::MonteCarloOptions mc;
    ShardIndex shard;
    std::tie(mc.samples, shard) = checked_samples(o, provided != nullptr);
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
    // Every option is valid by now (and gnuplot there when it draws): only then --out.
    const bool draw = run_draws(o);
    if (check_only) return kExitOk;
    // A shard keeps the speed traces for the merge's envelope figure, as the unsharded run
    // does when it draws.
    if ((draw || shard) && mc.samples <= report::kMaxEnvelopeSamples)
      nl.speed_times = report::monte_carlo_speed_times(scenario->scenario());
    if (!o.out.empty()) report::prepare_output_directory(o.out);
    Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
    mc.progress = progress.callback();
    return run_nonlinear(o, mc, *scenario, nl, shard, provided, draw);
  }
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(o.controller, "--controller"), "--controller");
  const std::optional<std::uint64_t> seed = study::unsigned_number(o.seed);
  if (!seed) {
    throw std::invalid_argument("--seed '" + report::clipped(o.seed) +
                                "': expected a non-negative integer");
  }
  if (o.worst_case && !check_only) return run_worst_case(o, controller);
  if (o.mode != "lti" && o.mode != "nonlinear") {
    throw std::invalid_argument("--mode '" + report::clipped(o.mode) +
                                "': expected lti or nonlinear");
  }
  study::MonteCarloOptions mc;
  ShardIndex shard;
  std::tie(mc.samples, shard) = checked_samples(o, provided != nullptr);
  mc.seed = *seed;
  mc.threads = o.threads;
  mc.scheme = robust::sampling_scheme_from_string(o.sampling);
  // Every option is valid by now (and gnuplot there when it draws): only then --out.
  const bool draw = run_draws(o);
  if (check_only) return kExitOk;
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
  mc.progress = progress.callback();
  return run_lti(o, controller, mc, shard, provided, draw);
}

struct MergeOptions {
  std::vector<std::string> shards;
  std::string from_dir;  // every shard-I-of-N.json in it
  std::string list;      // a file of shard paths, one a line
  std::string out;
  bool json = false;
  bool allow_missing = false;
  bool streaming = false;
  bool no_figures = false;
  std::size_t max_samples = kDefaultMaxSamples;
  double alpha = 1e-3;
};

// The shard files a merge reads: its arguments, then the shard-I-of-N.json files of --from-dir
// (by N, then I), then the lines of --list; at most kMaxShards of them (more cannot be one
// campaign's), read without argv (a campaign of 100,000 shards exceeds the kernel's limit).
std::vector<std::string> merge_inputs(const MergeOptions& m) {
  std::vector<std::string> paths = m.shards;
  const auto add = [&paths](std::string path) {
    if (paths.size() >= report::kMaxShards) {
      throw std::invalid_argument("merge: more than " + std::to_string(report::kMaxShards) +
                                  " shard files (a campaign has at most that many shards)");
    }
    paths.push_back(std::move(path));
  };
  if (!m.from_dir.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(m.from_dir, ec)) {
      throw std::invalid_argument("merge --from-dir '" + report::clipped(m.from_dir) +
                                  "': not a directory");
    }
    std::vector<std::tuple<std::uint64_t, std::uint64_t, std::string>> found;
    for (const auto& entry : std::filesystem::directory_iterator(m.from_dir)) {
      const std::string name = entry.path().filename().string();
      const std::size_t of = name.find("-of-");
      if (!name.starts_with("shard-") || !name.ends_with(".json") || of == std::string::npos) {
        continue;
      }
      const std::optional<std::uint64_t> i = study::unsigned_number(name.substr(6, of - 6));
      const std::optional<std::uint64_t> n =
          study::unsigned_number(name.substr(of + 4, name.size() - of - 4 - 5));
      if (!i || !n) continue;
      if (found.size() >= report::kMaxShards) add("");  // refuses
      found.emplace_back(*n, *i, entry.path().string());
    }
    if (found.empty()) {
      throw std::invalid_argument("merge --from-dir '" + report::clipped(m.from_dir) +
                                  "': no shard-I-of-N.json files in it");
    }
    std::sort(found.begin(), found.end());
    for (auto& f : found) add(std::move(std::get<2>(f)));
  }
  if (!m.list.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(m.list, ec)) {
      throw std::invalid_argument("merge --list '" + report::clipped(m.list) +
                                  "': not a readable file");
    }
    std::ifstream in(m.list);
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.size() > 4096) {
        throw std::invalid_argument("merge --list " + report::clipped(m.list) + ": line " +
                                    std::to_string(number) + " is longer than 4096 characters");
      }
      if (!line.empty()) add(line);
    }
  }
  if (paths.empty()) {
    throw std::invalid_argument("merge: no shard files (give them, --from-dir DIR or --list FILE)");
  }
  return paths;
}

// Throws std::invalid_argument naming the file unless every input file the shards' options
// name (a controller file, a CSV, ...) is readable here and has the contents it had when the
// shards ran: the merge re-reads them (the nominal run, the controller's figures).
void check_inputs_unchanged(const report::ShardHeader& h, const std::string& path) {
  for (const auto& [name, digest] : h.inputs) {
    std::string now;
    try {
      now = report::fnv1a64_file(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("merge: the shards' input file '" + report::clipped(name) +
                                  "' (" + report::clipped(path) + ") cannot be read here (" +
                                  e.what() +
                                  "): merge where the shards ran, or give them absolute paths");
    }
    if (now != digest) {
      std::string message = "merge: '" + report::clipped(name);
      message += "' has changed since the shards ran (FNV-1a-64 " + digest;
      message += " in " + report::clipped(path);
      message += ", " + now + " now)";
      throw std::invalid_argument(message);
    }
  }
}

// Throws std::invalid_argument naming both files unless shard `h` (from `path`) belongs to the
// campaign of `first` (from `first_path`): the same options (digest), seed, N, shard count and
// hevctl version.
void check_same_campaign(const report::ShardHeader& first, const std::string& first_path,
                         const report::ShardHeader& h, const std::string& path) {
  if (h.numerics != first.numerics) {
    throw std::invalid_argument(
        "merge: " + path + " and " + first_path +
        " were computed with different numerical libraries (their last digits differ): " +
        report::clipped(h.numerics, 200) + " against " + report::clipped(first.numerics, 200));
  }
  if (h.inputs != first.inputs) {
    std::string name;
    for (const auto& [k, v] : h.inputs) {
      const auto it = first.inputs.find(k);
      if (it == first.inputs.end() || it->second != v) name = k;
    }
    for (const auto& [k, v] : first.inputs) {
      if (h.inputs.find(k) == h.inputs.end()) name = k;
    }
    throw std::invalid_argument("merge: " + path + " belongs to another '" + report::clipped(name) +
                                "' (the file's contents differ) than " + first_path);
  }
  const char* what = h.digest != first.digest     ? "another command (options digest)"
                     : h.seed != first.seed       ? "another seed"
                     : h.samples != first.samples ? "another number of samples"
                     : h.shards != first.shards   ? "another number of shards"
                     : h.version != first.version ? "another hevctl version"
                                                  : nullptr;
  if (what != nullptr) {
    throw std::invalid_argument("merge: " + path + " belongs to " + what + " than " + first_path);
  }
}

nlohmann::json sketch_json(const robust::QuantileSketch& s) {
  const robust::Statistics st = s.statistics();
  auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  return {{"count", st.count},  {"non_finite", st.non_finite}, {"min", num(st.min)},
          {"max", num(st.max)}, {"mean", num(st.mean)},        {"median", num(st.median)},
          {"p05", num(st.p05)}, {"p95", num(st.p95)}};
}

// merge --streaming: the statistics without holding the samples, one shard file in memory at a
// time and a QuantileSketch per figure: counts, min, max and means exact; the median, p05 and
// p95 are order statistics (rank ⌊q (n − 1)⌋) within relative error alpha.
int run_streaming_merge(const MergeOptions& m) {
  if (!m.out.empty()) {
    throw std::invalid_argument(
        "merge --streaming: writes statistics only, no --out (the "
        "samples are not kept)");
  }
  const std::vector<std::string> lti_names = {"overshoot_pct",    "rise_time_s",
                                              "settling_time_s",  "gain_margin_db",
                                              "phase_margin_deg", "spectral_abscissa"};
  const std::vector<std::string> nonlinear_names = {"iae",    "ise",      "rmsse_mps",
                                                    "dr_pct", "ascr_pct", "trace_violations"};
  std::map<std::string, robust::QuantileSketch> sketches;
  std::optional<report::ShardHeader> first;
  std::string first_path;
  std::set<std::size_t> seen;
  std::size_t present = 0;
  std::size_t good = 0;  // stable (lti) or ok (nonlinear) samples
  const report::ShardLimits limits{study::table1_box().dimension(), m.max_samples};
  for (const std::string& path : merge_inputs(m)) {
    const report::ShardFile f = report::read_shard(path, limits);
    const report::ShardHeader& h = f.header;
    if (!first) {
      first = h;
      first_path = path;
      for (const std::string& n : h.mode == "lti" ? lti_names : nonlinear_names)
        sketches.emplace(n, robust::QuantileSketch(m.alpha));
    } else {
      check_same_campaign(*first, first_path, h, path);
    }
    if (!seen.insert(h.shard).second) {
      throw std::invalid_argument("merge: shard " + std::to_string(h.shard) + " given twice");
    }
    present += h.last - h.first;
    for (const study::LtiSample& s : f.lti) {
      const study::LoopFigures& x = s.figures;
      sketches.at("spectral_abscissa").add(x.spectral_abscissa);
      if (!x.stable) continue;
      ++good;
      sketches.at("overshoot_pct").add(x.overshoot_pct);
      sketches.at("rise_time_s").add(x.rise_time_s);
      sketches.at("settling_time_s").add(x.settling_time_s);
      sketches.at("gain_margin_db").add(x.gain_margin_db);
      sketches.at("phase_margin_deg").add(x.phase_margin_deg);
    }
    for (const study::NonlinearSample& s : f.nonlinear) {
      if (!s.ok) continue;
      ++good;
      sketches.at("iae").add(s.iae);
      sketches.at("ise").add(s.ise);
      if (!std::isnan(s.rmsse_mps)) {
        sketches.at("rmsse_mps").add(s.rmsse_mps);
        sketches.at("dr_pct").add(s.dr_pct);
        sketches.at("ascr_pct").add(s.ascr_pct);
        sketches.at("trace_violations").add(s.trace_violations);
      }
    }
  }
  if (seen.size() != first->shards && !m.allow_missing) {
    throw std::invalid_argument("merge: " + std::to_string(first->shards - seen.size()) + " of " +
                                std::to_string(first->shards) +
                                " shards missing (--allow-missing merges the others)");
  }
  nlohmann::json j;
  j["mode"] = first->mode;
  j["samples"] = present;
  j["of_samples"] = first->samples;
  j["shards"] = seen.size();
  j["of_shards"] = first->shards;
  j[first->mode == "lti" ? "stable_count" : "ok_count"] = good;
  j["streaming"] = {{"alpha", m.alpha},
                    {"method",
                     "DDSketch per figure: count, min, max and mean exact; median, p05, p95 the "
                     "order statistic of rank floor(q (n - 1)) within relative error alpha"}};
  nlohmann::json stats;
  for (const auto& [name, sketch] : sketches) stats[name] = sketch_json(sketch);
  j["stats"] = stats;
  if (m.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "merge --streaming (" << first->mode << "): " << present << "/" << first->samples
            << " samples, " << seen.size() << "/" << first->shards << " shards; quantiles within "
            << core::format_number(m.alpha) << " relative\n"
            << "  figure                    min        p05     median        p95        max\n";
  for (const auto& [name, sketch] : sketches)
    print_stats(std::cout, name.c_str(), sketch.statistics());
  return kExitOk;
}

int run_merge(const MergeOptions& m) {
  if (m.streaming) return run_streaming_merge(m);
  const report::ShardLimits limits{study::table1_box().dimension(), m.max_samples};
  std::vector<report::ShardFile> files;
  std::size_t held = 0;
  for (const std::string& path : merge_inputs(m)) {
    files.push_back(report::read_shard(path, limits));
    const report::ShardFile& f = files.back();
    check_same_campaign(files.front().header, files.front().path.string(), f.header,
                        f.path.string());
    held += f.header.last - f.header.first;
    if (held > m.max_samples) {
      throw std::invalid_argument("merge: the shards hold more than --max-mc-samples " +
                                  std::to_string(m.max_samples) +
                                  " samples (about 2 kB each): merge --streaming holds one "
                                  "shard at a time, or raise --max-mc-samples");
    }
  }
  const report::ShardHeader first = files.front().header;
  const std::string first_path = files.front().path.string();
  check_inputs_unchanged(first, first_path);
  std::vector<report::ShardFile*> by_shard(first.shards, nullptr);
  for (report::ShardFile& f : files) {
    if (by_shard[f.header.shard] != nullptr) {
      throw std::invalid_argument("merge: shard " + std::to_string(f.header.shard) +
                                  " given twice: " + by_shard[f.header.shard]->path.string() +
                                  " and " + f.path.string());
    }
    by_shard[f.header.shard] = &f;
  }
  std::vector<std::string> missing;
  std::size_t present_samples = 0;
  for (std::size_t i = 0; i < by_shard.size(); ++i) {
    if (by_shard[i] == nullptr) {
      missing.push_back(std::to_string(i));
    } else {
      present_samples += by_shard[i]->header.last - by_shard[i]->header.first;
    }
  }
  ProvidedSamples provided;
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) {
      list += (list.empty() ? "" : ", ") + missing[i];
    }
    if (missing.size() > 20) list += " and " + std::to_string(missing.size() - 20) + " more";
    if (!m.allow_missing) {
      throw std::invalid_argument("merge: shard" + std::string(missing.size() > 1 ? "s " : " ") +
                                  list + " of " + std::to_string(first.shards) +
                                  " missing (--allow-missing merges the others)");
    }
    provided.coverage = std::to_string(present_samples) + "/" + std::to_string(first.samples) +
                        " samples, " + std::to_string(first.shards - missing.size()) + "/" +
                        std::to_string(first.shards) + " shards (missing: " + list + ")";
  }
  for (report::ShardFile* f : by_shard) {
    if (f == nullptr) continue;
    provided.lti.insert(provided.lti.end(), std::make_move_iterator(f->lti.begin()),
                        std::make_move_iterator(f->lti.end()));
    provided.nonlinear.insert(provided.nonlinear.end(),
                              std::make_move_iterator(f->nonlinear.begin()),
                              std::make_move_iterator(f->nonlinear.end()));
    *f = report::ShardFile{};
  }
  MonteCarloCliOptions o;
  try {
    o = run_options_from_json(nlohmann::json::parse(first.options));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("merge: " + first_path + ": its options are not montecarlo's (" +
                                report::clipped(e.what()) + ")");
  }
  o.out = m.out;
  o.json = m.json;
  o.no_figures = m.no_figures;
  // run_montecarlo checks every option (the controller, the scenario and gnuplot when it
  // draws) before it creates --out.
  return run_montecarlo(o, &provided);
}

// montecarlo's options and flags on `cmd`, into `options`.
CLI::App* add_montecarlo_command(CLI::App& app,
                                 const std::shared_ptr<MonteCarloCliOptions>& options) {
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
  cmd->add_option("--out", options->out,
                  "write samples.csv (or worst_case.csv) here, and the figures (fig-mc-histograms; "
                  "nonlinear mode also fig-mc-speed-envelope; figures.html) but for --shard and "
                  "--worst-case");
  add_no_figures_flag(*cmd, options->no_figures);
  cmd->add_option("--shard", options->shard,
                  "I/N: compute only shard I (from 0) of N, a contiguous range of the samples, "
                  "and write DIR/shard-I-of-N.json to --out (hevctl merge combines them)");
  cmd->add_option("--max-mc-samples", options->max_samples,
                  "the most samples this process holds (the run, or its shard), about 2 kB "
                  "each: a larger -n is refused before it starts")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return cmd;
}

}  // namespace

void register_montecarlo(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<MonteCarloCliOptions>();
  CLI::App* cmd = add_montecarlo_command(app, options);
  cmd->callback([options, &run] { run = [options] { return run_montecarlo(*options); }; });
}

void check_montecarlo_shards(const std::vector<std::string>& args, std::size_t shards,
                             const std::string& out) {
  CLI::App app;
  auto options = std::make_shared<MonteCarloCliOptions>();
  add_montecarlo_command(app, options);
  std::vector<std::string> argv = {"montecarlo"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::reverse(argv.begin(), argv.end());  // CLI11 parses a reversed vector
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument("campaign: montecarlo options: " + report::clipped(e.what()));
  }
  // The last shard: N <= n and the largest range are checked as its montecarlo would.
  options->shard = std::to_string(shards - 1) + "/" + std::to_string(shards);
  options->out = out;
  try {
    run_montecarlo(*options, nullptr, /*check_only=*/true);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("campaign --shards " + std::to_string(shards) +
                                ": its shards' montecarlo would refuse: " + e.what());
  }
}

void register_merge(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the shard files of a sharded montecarlo into the unsharded run's output");
  cmd->add_option("shards", options->shards, "shard files (montecarlo --shard I/N --out DIR)");
  cmd->add_option("--from-dir", options->from_dir,
                  "also every shard-I-of-N.json in DIR (no argv limit: 100,000 shards and more)");
  cmd->add_option("--list", options->list, "also the shard files listed in FILE, one a line");
  cmd->add_option("--out", options->out,
                  "write samples.csv and the figures here, as montecarlo --out does");
  add_no_figures_flag(*cmd, options->no_figures);
  cmd->add_option("--max-mc-samples", options->max_samples,
                  "the most samples the exact merge holds (about 2 kB each)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout (montecarlo --json's)");
  cmd->add_flag("--allow-missing", options->allow_missing,
                "merge the shards that are there and report the coverage");
  cmd->add_flag("--streaming", options->streaming,
                "statistics without holding the samples (past 10^7): exact counts, extremes and "
                "means, quantiles within --alpha relative (DDSketch)");
  cmd->add_option("--alpha", options->alpha, "--streaming: the quantiles' relative accuracy")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
  cmd->callback([options, &run] { run = [options] { return run_merge(*options); }; });
}

}  // namespace hevctl::cli
