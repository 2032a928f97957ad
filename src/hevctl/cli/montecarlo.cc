// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl montecarlo`: Table 7's "Uncertain" rows by sampling Table 1's box (LTI mode), the
// IAE/ISE of the nonlinear closed loop over the same samples (nonlinear mode), and the
// physical-box worst case (--worst-case). Parses the flags into a MonteCarloRequest (run by
// cli/montecarlo_run.cc; the work is in study/). See docs/montecarlo.md.
#include "hevctl/cli/montecarlo.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/config_file.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/scenario_options.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/physical_box.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// montecarlo's flags as typed; parse_request() turns them into a MonteCarloRequest once.
struct MonteCarloFlags {
  MonteCarloRequest request;  // the controller, grade, scenario and outputs are bound directly
  std::string mode = "lti";
  std::string samples = "20";
  std::string seed = "1";
  std::string sampling = "uniform";
  std::string shard;   // "I/N"
  std::string config;  // --config FILE: the nonlinear mode's scenario keys
  bool worst_case = false;
  std::string box = "derived";
  std::string box_samples = "4096";
  std::size_t max_samples = kDefaultMaxSamples;  // held by one process (--max-mc-samples)
};

std::uint64_t parsed_seed(const std::string& text) {
  const std::optional<std::uint64_t> seed = study::unsigned_number(text);
  if (!seed) {
    throw std::invalid_argument("--seed '" + report::clipped(text) +
                                "': expected a non-negative integer");
  }
  return *seed;
}

// -n as montecarlo takes it: at most kMaxCampaignSamples, and at most --max-mc-samples of them in
// this process (the whole run, or the shard's range); and --shard I/N.
void parse_samples(const MonteCarloFlags& f, MonteCarloRequest& r) {
  const std::optional<std::uint64_t> n = study::unsigned_number(f.samples);
  if (!n || *n == 0) {
    throw std::invalid_argument("--samples '" + report::clipped(f.samples) +
                                "': expected a positive integer number of samples, at most " +
                                std::to_string(f.max_samples) +
                                " in one process (--max-mc-samples) and " +
                                std::to_string(study::kMaxCampaignSamples) + " in a run");
  }
  if (*n > study::kMaxCampaignSamples) {
    throw std::invalid_argument("--samples " + f.samples + ": at most " +
                                std::to_string(study::kMaxCampaignSamples) +
                                " samples in a run, sharded or not");
  }
  r.run.samples = static_cast<std::size_t>(*n);
  if (!f.shard.empty()) {
    const std::size_t slash = f.shard.find('/');
    const auto part = [&](std::size_t from, std::size_t to) {
      return slash == std::string::npos ? std::nullopt
                                        : study::unsigned_number(f.shard.substr(from, to));
    };
    const std::optional<std::uint64_t> i = part(0, slash);
    const std::optional<std::uint64_t> k = part(slash + 1, std::string::npos);
    if (!i || !k || *k == 0 || *i >= *k || *k > *n || *k > study::kMaxShards) {
      throw std::invalid_argument("--shard '" + report::clipped(f.shard) +
                                  "': expected I/N with 0 <= I < N <= the number of samples (" +
                                  std::to_string(*n) +
                                  ") and N <= " + std::to_string(study::kMaxShards));
    }
    r.shard = study::ShardIndex{static_cast<std::size_t>(*i), static_cast<std::size_t>(*k)};
  }
  const std::size_t held = study::samples_held(r.run.samples, r.shard);
  if (held > f.max_samples) {
    throw std::invalid_argument(
        "--samples " + f.samples + (f.shard.empty() ? "" : " --shard " + f.shard) + ": " +
        std::to_string(held) + " samples in one process, more than --max-mc-samples " +
        std::to_string(f.max_samples) +
        " (about 2 kB each): shard the run (--shard I/N, hevctl campaign) or raise "
        "--max-mc-samples");
  }
}

// The flags' text as numbers and enums, in the order the errors are reported (the first
// wrong flag is named). --worst-case takes only the controller and the seed.
MonteCarloRequest parse_request(const MonteCarloFlags& f) {
  if (!f.shard.empty() && f.worst_case) {
    throw std::invalid_argument("--shard: the --worst-case search is not sharded");
  }
  if (!f.shard.empty() && f.request.out.empty()) {
    throw std::invalid_argument("--shard " + report::clipped(f.shard) +
                                ": needs --out DIR for the shard file");
  }
  MonteCarloRequest r = f.request;
  const bool nonlinear = f.mode == "nonlinear" && !f.worst_case;
  if (!nonlinear) {  // the controller first, as a transfer function
    study::controller_transfer_function(
        study::parse_controller_spec(r.run.controller, "--controller"), "--controller");
  }
  r.run.seed = parsed_seed(f.seed);
  if (f.worst_case) return r;
  if (!nonlinear && f.mode != "lti") {
    throw std::invalid_argument("--mode '" + report::clipped(f.mode) +
                                "': expected lti or nonlinear");
  }
  r.run.mode = nonlinear ? study::MonteCarloMode::kNonlinear : study::MonteCarloMode::kLti;
  parse_samples(f, r);
  r.run.scheme = robust::sampling_scheme_from_string(f.sampling);
  return r;
}

int run_flags(const MonteCarloFlags& f, bool check_only = false) {
  const MonteCarloRequest r = parse_request(f);
  if (f.worst_case) {
    if (check_only) return kExitOk;
    study::PhysicalBoxOptions box;
    box.mode = study::lumped_mode_from_string(f.box);
    const std::optional<std::uint64_t> n = study::unsigned_number(f.box_samples);
    if (!n || *n == 0) {
      throw std::invalid_argument("--box-samples '" + report::clipped(f.box_samples) +
                                  "': expected a positive integer number of samples");
    }
    box.search.samples = static_cast<std::size_t>(*n);
    box.search.threads = r.threads;
    box.search.seed = r.run.seed;
    return run_worst_case(r, box);
  }
  return run_monte_carlo(r, nullptr, check_only);
}

// --config FILE: the nonlinear mode's scenario by study::scenario_fields()' keys, a flag beside
// it winning; its grade is --grade's (when --grade is not given), and params, which the Monte
// Carlo varies, is refused.
void apply_config(MonteCarloFlags& f, const CLI::App& cmd) {
  study::Scenario& s = f.request.run.scenario;
  apply_config_file(study::scenario_fields(), s, f.config, cmd);
  const study::Scenario defaults;
  if (s.params.text() != defaults.params.text()) {
    throw std::invalid_argument("--config " + f.config +
                                ": 'params' is not montecarlo's (it varies the parameters)");
  }
  if (!(s.grade == defaults.grade)) f.request.run.grade = s.grade.text();
  s.grade = defaults.grade;  // the run's grade is --grade's, as without --config
}

constexpr const char* kMonteCarloHelp =
    "Uncertain-parameter sweeps over Table 1's box: Table 7's statistics, IAE/ISE, worst cases";

// montecarlo's flags on `cmd`, into `f`.
void add_montecarlo_flags(CLI::App& cmd, MonteCarloFlags& f) {
  MonteCarloRequest& r = f.request;
  cmd.add_option("--controller", r.run.controller,
                 "controller (one grammar with simulate): gain:K, paper:NAME, a transfer "
                 "function, FILE.json from hinf/reduce --out; nonlinear mode also pid, "
                 "stf-pid, sm-mras")
      ->required();
  cmd.add_option("--mode", f.mode, "lti (eq 16 x eq 27 plants) or nonlinear (simulator)")
      ->capture_default_str();
  cmd.add_option("-n,--samples", f.samples, "number of samples (positive)")->capture_default_str();
  cmd.add_option("--seed", f.seed, "seed (non-negative integer)")->capture_default_str();
  add_threads_option(cmd, r.threads);
  cmd.add_option("--sampling", f.sampling, "uniform | lhs | sobol")->capture_default_str();
  cmd.add_option("--grade", r.run.grade,
                 "nonlinear mode: none | const:DEG | DEG | random:SEED | random:per-sample (a "
                 "random grade per sample, seeded from the sample) | FILE.csv")
      ->capture_default_str();
  add_config_option(cmd, f.config);
  add_renamed_flag(cmd, "--integrator", "--solver");  // removed (issue 29): exit 2
  // The nonlinear mode takes every simulate option (the scenario); it varies the parameters.
  add_scenario_options(cmd, r.run.scenario, {"--controller", "--grade", "--params"});
  cmd.add_flag("--worst-case", f.worst_case,
               "search the physical Table 1 box for the least stable closed loop instead");
  cmd.add_option("--box", f.box,
                 "worst-case box: derived (J, B from eq 6) or printed (J, B in Table 1's "
                 "printed intervals)")
      ->capture_default_str();
  cmd.add_option("--box-samples", f.box_samples, "worst-case Sobol' samples")
      ->capture_default_str();
  cmd.add_flag("--progress", r.progress,
               "progress lines on stderr (default: only when stderr is a terminal)");
  add_json_flag(cmd, r.json);
  cmd.add_option("--out", r.out,
                 "write samples.csv (or worst_case.csv) here, and the figures (fig-mc-histograms; "
                 "nonlinear mode also fig-mc-speed-envelope; figures.html) but for --shard and "
                 "--worst-case");
  add_no_figures_flag(cmd, r.no_figures);
  cmd.add_option("--shard", f.shard,
                 "I/N: compute only shard I (from 0) of N, a contiguous range of the samples, "
                 "and write DIR/shard-I-of-N.json to --out (hevctl merge combines them)");
  cmd.add_option("--max-mc-samples", f.max_samples,
                 "the most samples this process holds (the run, or its shard), about 2 kB "
                 "each: a larger -n is refused before it starts")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

}  // namespace

void register_montecarlo(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, flags] = add_command<MonteCarloFlags>(app, run, "montecarlo", kMonteCarloHelp,
                                                         [](MonteCarloFlags& f, const CLI::App& c) {
                                                           apply_config(f, c);
                                                           return run_flags(f);
                                                         });
  add_montecarlo_flags(cmd, flags);
}

void check_montecarlo_shards(const std::vector<std::string>& args, std::size_t shards,
                             const std::string& out) {
  CLI::App app;
  MonteCarloFlags flags;
  CLI::App* cmd = app.add_subcommand("montecarlo", kMonteCarloHelp);
  add_montecarlo_flags(*cmd, flags);
  std::vector<std::string> argv = {"montecarlo"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::reverse(argv.begin(), argv.end());  // CLI11 parses a reversed vector
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument("campaign: montecarlo options: " + report::clipped(e.what()));
  }
  // The last shard: N <= n and the largest range are checked as its montecarlo would.
  flags.shard = std::to_string(shards - 1) + "/" + std::to_string(shards);
  flags.request.out = out;
  try {
    apply_config(flags, *cmd);
    run_flags(flags, /*check_only=*/true);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("campaign --shards " + std::to_string(shards) +
                                ": its shards' montecarlo would refuse: " + e.what());
  }
}

}  // namespace hevctl::cli
