// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The shard file of a sharded Monte Carlo (`hevctl montecarlo --shard I/N --out DIR`): one JSON
// document per shard with the campaign's header and its samples, every number exact (finite
// doubles in shortest round-trip form, non-finite ones as "nan", "inf", "-inf"), so that
// `hevctl merge` rebuilds the samples bit for bit and writes the unsharded run's files.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hevctl/study/campaign.h"
#include "hevctl/study/monte_carlo.h"

namespace hevctl::report {

/// The campaign's bounds (study/campaign.h), as the shard reader checks them.
inline constexpr std::size_t kMaxShards = study::kMaxShards;
inline constexpr std::size_t kMaxCampaignSamples = study::kMaxCampaignSamples;
/// The nesting a shard file may have (its samples' x is at depth 3).
inline constexpr int kMaxShardDepth = 8;

/// The doubles of study::LoopFigures by their JSON key, in declaration order: monte_carlo.json's
/// "figures" and the shard files' LTI samples write (and the reader reads) them by this list.
inline constexpr std::array<std::pair<const char*, double study::LoopFigures::*>, 8>
    kLoopFigureFields = {{{"spectral_abscissa", &study::LoopFigures::spectral_abscissa},
                          {"overshoot_pct", &study::LoopFigures::overshoot_pct},
                          {"rise_time_s", &study::LoopFigures::rise_time_s},
                          {"settling_time_s", &study::LoopFigures::settling_time_s},
                          {"gain_margin_db", &study::LoopFigures::gain_margin_db},
                          {"phase_crossover_rad_s", &study::LoopFigures::phase_crossover_rad_s},
                          {"phase_margin_deg", &study::LoopFigures::phase_margin_deg},
                          {"gain_crossover_rad_s", &study::LoopFigures::gain_crossover_rad_s}}};

/// A shard file's header and its contents: study's types, this file their text.
using ShardHeader = study::ShardHeader;
using ShardFile = study::Shard;

/// FNV-1a-64, fed in pieces.
class Fnv1a64 {
 public:
  void update(std::string_view text);
  std::string hex() const;  ///< 16 hex digits

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

/// FNV-1a-64 of `text`, 16 hex digits.
std::string fnv1a64_hex(std::string_view text);
/// FNV-1a-64 of a file's contents, read in blocks; throws std::invalid_argument naming the
/// file when it is not a readable regular file.
std::string fnv1a64_file(const std::filesystem::path& path);

/// The header's digest (ShardHeader::digest) from its other fields.
std::string shard_digest(const ShardHeader& header);

/// The BLAS and LAPACK this process calls, as the dynamic loader resolved them: the real path
/// of the library defining dgemm_ and dgeev_ (Debian's alternatives: .../blas/libblas.so.3.x
/// is the reference BLAS, .../openblas-pthread/... OpenBLAS) and openblas_get_config() where
/// the library has it (version and the CPU kernel chosen).
std::string numerical_libraries();

/// The shard file's text.
std::string lti_shard_text(const ShardHeader& header, const std::vector<study::LtiSample>& samples);
std::string nonlinear_shard_text(const ShardHeader& header,
                                 const std::vector<study::NonlinearSample>& samples);

/// What read_shard accepts.
struct ShardLimits {
  std::size_t dimension = 20;         ///< the length of every sample's x (table1_box())
  std::size_t max_samples = 1000000;  ///< at most this many samples in the file
};

/// Reads a shard file, streamed (the samples are converted one at a time, never the whole
/// document in memory); throws std::invalid_argument naming the file, in one line quoting at
/// most ~100 characters of the input, for anything but a shard `montecarlo --shard` wrote: not
/// a regular file, malformed or nested deeper than kMaxShardDepth, a header whose fields
/// disagree (shard >= shards, a range that is not shard_range(samples, shard, shards), counts
/// past kMaxShards or kMaxCampaignSamples, a digest that is not the header's), more samples
/// than `limits.max_samples`, a sample out of order or of another dimension, or samples whose
/// checksum is not the one recorded (edited).
ShardFile read_shard(const std::filesystem::path& path, const ShardLimits& limits = {});
/// The same from a stream (`where` names it in the messages): how the fuzzer reads its input.
ShardFile read_shard(std::istream& in, const std::string& where, const ShardLimits& limits = {});

/// Throws std::invalid_argument naming the file unless every input file the shards' options
/// name (ShardHeader::inputs: a controller file, a CSV, ...) is readable here and has the
/// contents it had when the shards ran (`source` names the shard in the message): the merge
/// re-reads them (the nominal run, the controller's figures).
void check_inputs_unchanged(const ShardHeader& header, const std::string& source);

/// The file name of shard I of N: "shard-I-of-N.json".
std::string shard_file_name(std::size_t shard, std::size_t shards);

/// `text` for an error line: at most `max` characters (then "..."), control characters as '?'.
std::string clipped(std::string_view text, std::size_t max = 100);

}  // namespace hevctl::report
