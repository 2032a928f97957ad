// SPDX-License-Identifier: GPL-3.0-or-later
// study::shard_range (declared in monte_carlo.h) and study::clipped_text (campaign.h) on their
// own: the shard file reader (report/montecarlo_shard.cc) checks a header's range with them,
// and the shard reader's fuzzer (fuzz/shard_reader_fuzzer.cc) links them without the rest of
// the Monte Carlo.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "hevctl/study/campaign.h"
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

std::string clipped_text(std::string_view text, std::size_t max) {
  std::string s;
  for (const char c : text.substr(0, max)) {
    s += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
  }
  if (text.size() > max) s += "...";
  return s;
}

}  // namespace hevctl::study
