// SPDX-License-Identifier: GPL-3.0-or-later
// study::shard_range (declared in monte_carlo.h) on its own: the shard file reader
// (report/montecarlo_shard.cc) checks a header's range with it, and the shard reader's fuzzer
// (fuzz/shard_reader_fuzzer.cc) links it without the rest of the Monte Carlo.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/study/monte_carlo.h"

namespace hevctl::study {

std::pair<std::size_t, std::size_t> shard_range(std::size_t samples, std::size_t shard,
                                                std::size_t shards) {
  if (shards == 0 || shard >= shards || shards > samples) {
    throw std::invalid_argument("montecarlo: shard " + std::to_string(shard) + "/" +
                                std::to_string(shards) + " of " + std::to_string(samples) +
                                " samples: expected 0 <= I < N <= the number of samples");
  }
  const auto bound = [&](std::size_t k) {
    return static_cast<std::size_t>(static_cast<unsigned __int128>(k) * samples / shards);
  };
  return {bound(shard), bound(shard + 1)};
}

}  // namespace hevctl::study
