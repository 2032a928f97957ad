// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl merge SHARD...`: the shard files of a sharded montecarlo (read by
// report/montecarlo_shard.h) merged by study::Campaign into the unsharded run's output, byte for
// byte, or by study::StreamingMerge into its statistics without holding the samples
// (--streaming). Parsing and printing only. See docs/campaigns.md.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/montecarlo.h"
#include "hevctl/core/format.h"
#include "hevctl/report/montecarlo_output.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/campaign.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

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
    if (paths.size() >= study::kMaxShards) {
      throw std::invalid_argument("merge: more than " + std::to_string(study::kMaxShards) +
                                  " shard files (a campaign has at most that many shards)");
    }
    paths.push_back(std::move(path));
  };
  std::error_code ec;
  if (!m.from_dir.empty()) {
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
      if (found.size() >= study::kMaxShards) add("");  // refuses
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

// merge --streaming: one shard file in memory at a time (study::StreamingMerge).
int run_streaming_merge(const MergeOptions& m) {
  if (!m.out.empty()) {
    throw std::invalid_argument(
        "merge --streaming: writes statistics only, no --out (the "
        "samples are not kept)");
  }
  study::StreamingMerge merge(m.alpha);
  const report::ShardLimits limits{study::table1_box().dimension(), m.max_samples};
  for (const std::string& path : merge_inputs(m)) {
    merge.add(report::read_shard(path, limits));
  }
  const study::StreamingMergeResult r = merge.result(m.allow_missing);
  if (m.json) {
    std::cout << report::streaming_merge_json(r).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "merge --streaming (" << study::to_string(r.mode) << "): " << r.samples << "/"
            << r.of_samples << " samples, " << r.shards << "/" << r.of_shards
            << " shards; quantiles within " << core::format_number(r.alpha) << " relative\n"
            << "  figure                    min        p05     median        p95        max\n";
  for (const auto& [name, st] : r.figures) print_statistics(std::cout, name.c_str(), st);
  return kExitOk;
}

int run_merge(const MergeOptions& m) {
  if (m.streaming) return run_streaming_merge(m);
  const report::ShardLimits limits{study::table1_box().dimension(), m.max_samples};
  study::Campaign campaign(m.max_samples);
  for (const std::string& path : merge_inputs(m)) campaign.add(report::read_shard(path, limits));
  report::check_inputs_unchanged(campaign.header(), campaign.source());
  const study::MergedSamples merged = std::move(campaign).merge(m.allow_missing);
  MonteCarloRequest r;
  r.run = report::run_from_options(merged.campaign.options, merged.campaign_source);
  r.out = m.out;
  r.json = m.json;
  r.no_figures = m.no_figures;
  // run_monte_carlo checks every option (the controller, the scenario and gnuplot when it
  // draws) before it creates --out.
  return run_monte_carlo(r, &merged);
}

}  // namespace

void register_merge(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, options] = add_command<MergeOptions>(
      app, run, "merge",
      "Combine the shard files of a sharded montecarlo into the unsharded run's output", run_merge);
  cmd.add_option("shards", options.shards, "shard files (montecarlo --shard I/N --out DIR)");
  cmd.add_option("--from-dir", options.from_dir,
                 "also every shard-I-of-N.json in DIR (no argv limit: 100,000 shards and more)");
  cmd.add_option("--list", options.list, "also the shard files listed in FILE, one a line");
  cmd.add_option("--out", options.out,
                 "write samples.csv and the figures here, as montecarlo --out does");
  add_no_figures_flag(cmd, options.no_figures);
  cmd.add_option("--max-mc-samples", options.max_samples,
                 "the most samples the exact merge holds (about 2 kB each)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_json_flag(cmd, options.json);  // montecarlo --json's document
  cmd.add_flag("--allow-missing", options.allow_missing,
               "merge the shards that are there and report the coverage");
  cmd.add_flag("--streaming", options.streaming,
               "statistics without holding the samples (past 10^7): exact counts, extremes and "
               "means, quantiles within --alpha relative (DDSketch)");
  cmd.add_option("--alpha", options.alpha, "--streaming: the quantiles' relative accuracy")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
}

}  // namespace hevctl::cli
