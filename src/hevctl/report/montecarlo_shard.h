// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The shard file of a sharded Monte Carlo (`hevctl montecarlo --shard I/N --out DIR`): one JSON
// document per shard with the campaign's header and its samples, every number exact (finite
// doubles in shortest round-trip form, non-finite ones as "nan", "inf", "-inf"), so that
// `hevctl merge` rebuilds the samples bit for bit and writes the unsharded run's files.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hevctl/study/monte_carlo.h"

namespace hevctl::report {

/// What every shard of one campaign shares, and which shard it is.
struct ShardHeader {
  std::string version;  ///< hevctl's
  /// The montecarlo options that define the run, as merge re-reads them (montecarlo's flags
  /// without --shard, --out, --threads, --progress and --json): a compact JSON object's text.
  std::string options;
  std::string command;  ///< the same as a command line, for people
  std::string mode;     ///< "lti" or "nonlinear"
  std::uint64_t seed = 0;
  std::size_t samples = 0;  ///< N of the whole run
  std::size_t shards = 0;
  std::size_t shard = 0;
  std::size_t first = 0;  ///< the shard's samples are [first, last)
  std::size_t last = 0;
  /// FNV-1a-64 (hex) of options: two shards of one campaign have the same digest.
  std::string digest;
};

/// FNV-1a-64 of `text`, 16 hex digits.
std::string fnv1a64_hex(std::string_view text);

/// The shard file's text.
std::string lti_shard_text(const ShardHeader& header, const std::vector<study::LtiSample>& samples);
std::string nonlinear_shard_text(const ShardHeader& header,
                                 const std::vector<study::NonlinearSample>& samples);

struct ShardFile {
  std::filesystem::path path;
  ShardHeader header;
  std::vector<study::LtiSample> lti;              ///< mode lti
  std::vector<study::NonlinearSample> nonlinear;  ///< mode nonlinear
};

/// Reads a shard file; throws std::invalid_argument naming the file for an unreadable or
/// malformed one (not a shard, a sample count that does not match its range).
ShardFile read_shard(const std::filesystem::path& path);

/// The file name of shard I of N: "shard-I-of-N.json".
std::string shard_file_name(std::size_t shard, std::size_t shards);

}  // namespace hevctl::report
