// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the CLI: the Monte Carlo runner that `hevctl montecarlo` (montecarlo.cc) and
// `hevctl merge` (merge.cc, with the shards' samples) share.

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>

#include "hevctl/robust/sampling.h"
#include "hevctl/study/campaign.h"
#include "hevctl/study/physical_box.h"

namespace hevctl::cli {

/// The samples one process holds by default (--max-mc-samples): about 2 GB (docs/campaigns.md).
inline constexpr std::size_t kDefaultMaxSamples = 1000000;

/// A Monte Carlo run as the command line asks for it, typed.
struct MonteCarloRequest {
  study::MonteCarloRun run;
  std::optional<study::ShardIndex> shard;  ///< --shard I/N: write shard I's file to --out
  std::string out;
  bool json = false;
  bool no_figures = false;
  bool progress = false;  ///< progress on stderr (also when stderr is a terminal)
  unsigned threads = 0;
};

/// Runs `request` (its options valid: MonteCarloRequest's fields parsed), or, with `merged`, the
/// summary of the merged shards' samples (hevctl merge). Every option is checked before
/// anything is computed or --out is created; `check_only` stops there. Returns the exit code.
int run_monte_carlo(const MonteCarloRequest& request, const study::MergedSamples* merged,
                    bool check_only = false);

/// `montecarlo --worst-case` (montecarlo_worst_case.cc): the search of the physical box for
/// the controller of `request` (its run's controller, threads, output flags), by `box`.
int run_worst_case(const MonteCarloRequest& request, const study::PhysicalBoxOptions& box);

/// One statistics row of the summaries: min, p05, median, p95, max and the count.
void print_statistics(std::ostream& os, const char* name, const robust::Statistics& s);

}  // namespace hevctl::cli
