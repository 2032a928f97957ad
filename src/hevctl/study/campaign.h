// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// A campaign: one Monte Carlo run (MonteCarloRun) cut into shards, each computed alone
// (`hevctl montecarlo --shard I/N`), and their merge back into the unsharded run's samples,
// exactly (Campaign) or as statistics without holding the samples (StreamingMerge). Data in,
// data out: the shard files are read and written by report/montecarlo_shard.h, the commands
// are cli/montecarlo.cc, cli/merge.cc and cli/campaign.cc. See docs/campaigns.md.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/robust/quantile_sketch.h"
#include "hevctl/robust/sampling.h"
#include "hevctl/study/monte_carlo.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// The largest shard count of a campaign (montecarlo --shard I/N, campaign --shards, a shard
/// header's "shards").
inline constexpr std::size_t kMaxShards = 1000000;
/// The largest number of samples of a campaign (-n, a shard header's "samples"): shard ranges
/// stay exact in 64 bits; one process holds at most --max-mc-samples of them.
inline constexpr std::size_t kMaxCampaignSamples = 1000000000000ULL;

/// What a Monte Carlo run evaluates per sample.
enum class MonteCarloMode {
  kLti,        ///< ["lti"] Table 7's loop figures on eq (16) x eq (27) (lti_monte_carlo)
  kNonlinear,  ///< ["nonlinear"] the closed loop on the simulator (nonlinear_monte_carlo)
};
inline constexpr core::NameTable<MonteCarloMode, 2> kMonteCarloModeNames = {{
    {MonteCarloMode::kLti, "lti"},
    {MonteCarloMode::kNonlinear, "nonlinear"},
}};
constexpr std::string_view to_string(MonteCarloMode mode) {
  return core::name_of(kMonteCarloModeNames, mode);
}

/// One Monte Carlo run as its options define it: the identity every shard of a campaign
/// carries in its header (report::run_options_json), from which merge runs the summary again.
struct MonteCarloRun {
  std::string controller;  ///< the controller as given (parse_controller_spec's grammar)
  MonteCarloMode mode = MonteCarloMode::kLti;
  /// The nonlinear mode's grade as given (nonlinear_monte_carlo_scenario's spellings).
  std::string grade = "const:10";
  std::size_t samples = 20;
  std::uint64_t seed = 1;
  robust::SamplingScheme scheme = robust::SamplingScheme::kUniform;
  /// The nonlinear mode's scenario (every simulate option but the controller and the grade).
  Scenario scenario;
};

/// Shard `shard` (from 0) of `shards`.
struct ShardIndex {
  std::size_t shard = 0;
  std::size_t shards = 1;
};

/// What every shard of one campaign shares, and which shard it is.
struct ShardHeader {
  std::string version;  ///< hevctl's
  /// The run's options (MonteCarloRun) as merge re-reads them: a compact JSON object's text
  /// (report::run_options_json).
  std::string options;
  std::string command;  ///< the same as a command line, for people
  MonteCarloMode mode = MonteCarloMode::kLti;
  std::uint64_t seed = 0;
  std::size_t samples = 0;  ///< N of the whole run
  std::size_t shards = 0;
  std::size_t shard = 0;
  std::size_t first = 0;  ///< the shard's samples are [first, last)
  std::size_t last = 0;
  /// The files the options name (a controller file, a grade or profile CSV, ...), as the
  /// options spell them, each with the FNV-1a-64 (hex) of its contents when the shard ran.
  std::map<std::string, std::string> inputs;
  /// The BLAS and LAPACK the shard computed with (report::numerical_libraries()): shards of
  /// two libraries differ in the last digits and must not be merged.
  std::string numerics;
  /// FNV-1a-64 (hex) of every field above but shard, first and last (report::shard_digest()):
  /// two shards of one campaign have the same digest.
  std::string digest;
};

/// One shard: its header and its samples (those of its mode), as a shard file holds them.
struct Shard {
  std::string source;  ///< where it was read from (a path), for messages
  ShardHeader header;
  std::vector<LtiSample> lti;              ///< mode lti
  std::vector<NonlinearSample> nonlinear;  ///< mode nonlinear
};

/// `text` for an error line: at most `max` characters (then "..."), control characters as '?'
/// (a shard's fields come from files). Defined in shard_range.cc, which the shard reader's
/// fuzzer links.
std::string clipped_text(std::string_view text, std::size_t max = 100);

/// The samples a process holds for `samples` (the run) or for its shard's range; throws
/// std::invalid_argument as shard_range() does for a shard index out of range.
std::size_t samples_held(std::size_t samples, const std::optional<ShardIndex>& shard);

/// Throws std::invalid_argument naming both sources unless shard `h` (from `source`) belongs
/// to the campaign of `first` (from `first_source`): the same numerical libraries, input files,
/// options (digest), seed, N, shard count and hevctl version.
void check_same_campaign(const ShardHeader& first, const std::string& first_source,
                         const ShardHeader& h, const std::string& source);

/// The exact merge's outcome: the run's samples in index order (those of the shards there).
struct MergedSamples {
  ShardHeader campaign;  ///< the first shard's header: the run's options, N, shard count
  std::string campaign_source;
  std::vector<LtiSample> lti;
  std::vector<NonlinearSample> nonlinear;
  std::size_t present_samples = 0;
  std::vector<std::size_t> missing_shards;  ///< ascending; empty when complete
  std::string coverage;                     ///< "" when complete; else what was merged
};

/// The exact merge: shards added in any order (each checked against the first as it comes,
/// so that a wrong file is named before the next is read), then merge() puts their samples in
/// index order: the unsharded run's samples, bit for bit.
class Campaign {
 public:
  /// At most `max_samples` samples held (--max-mc-samples).
  explicit Campaign(std::size_t max_samples) : max_samples_(max_samples) {}

  /// Throws std::invalid_argument when `shard` is of another campaign than the first one added
  /// (check_same_campaign) or the shards would hold more than max_samples.
  void add(Shard shard);
  /// The first shard's header (call after add()).
  const ShardHeader& header() const { return shards_.front().header; }
  const std::string& source() const { return shards_.front().source; }

  /// Throws std::invalid_argument when no shard was added, a shard was given twice or shards
  /// are missing and !allow_missing (naming up to 20 of them).
  MergedSamples merge(bool allow_missing) &&;

 private:
  std::size_t max_samples_;
  std::size_t held_ = 0;
  std::vector<Shard> shards_;
};

/// The streaming merge's outcome.
struct StreamingMergeResult {
  MonteCarloMode mode = MonteCarloMode::kLti;
  std::size_t samples = 0;     ///< in the shards merged
  std::size_t of_samples = 0;  ///< N of the run
  std::size_t shards = 0;
  std::size_t of_shards = 0;
  std::size_t good = 0;  ///< stable (lti) or ok (nonlinear) samples
  double alpha = 0.0;
  /// Per figure (lti: overshoot_pct, rise_time_s, settling_time_s, gain_margin_db,
  /// phase_margin_deg over the stable samples, spectral_abscissa over all; nonlinear: iae, ise
  /// and the drive-quality figures rmsse_mps, dr_pct, ascr_pct, trace_violations over the ok
  /// ones): count, non_finite, min, max and mean exact; median, p05, p95 the order statistic
  /// of rank ⌊q (n − 1)⌋ within relative error alpha (robust::QuantileSketch).
  std::map<std::string, robust::Statistics> figures;
};

/// The streaming merge: the statistics without holding the samples, one shard at a time and a
/// QuantileSketch per figure.
class StreamingMerge {
 public:
  /// Throws std::invalid_argument unless 0 < alpha < 1.
  explicit StreamingMerge(double alpha);

  /// Throws std::invalid_argument when `shard` is of another campaign than the first added or
  /// was added before.
  void add(const Shard& shard);
  /// Throws std::invalid_argument when nothing was added, or shards are missing and
  /// !allow_missing.
  StreamingMergeResult result(bool allow_missing) const;

 private:
  double alpha_;
  std::optional<ShardHeader> first_;
  std::string first_source_;
  std::set<std::size_t> seen_;
  std::size_t present_ = 0;
  std::size_t good_ = 0;
  std::map<std::string, robust::QuantileSketch> sketches_;
};

}  // namespace hevctl::study
