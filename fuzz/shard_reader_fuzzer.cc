// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: report::read_shard (the shard file reader of `hevctl merge`) on arbitrary
// bytes (tools/run-fuzzers.sh). Every input must either be refused with std::invalid_argument
// or give a shard whose header agrees with itself (shard < shards <= samples, the range
// study::shard_range gives, as many samples as the range, consecutive indices, x of the
// limits' dimension) and that writes back to a shard file the reader reads to the same text.
// Anything else, and every ASan/UBSan report, is a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/monte_carlo.h"

namespace {

using hevctl::report::ShardFile;

std::string text_of(const ShardFile& f) {
  return f.header.mode == hevctl::study::MonteCarloMode::kLti
             ? hevctl::report::lti_shard_text(f.header, f.lti)
             : hevctl::report::nonlinear_shard_text(f.header, f.nonlinear);
}

// The seed corpus's shards have 20 parameters a sample; a small limit keeps inputs cheap.
constexpr hevctl::report::ShardLimits kLimits{20, 1000};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  ShardFile f;
  try {
    f = hevctl::report::read_shard(in, "fuzz.json", kLimits);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const hevctl::report::ShardHeader& h = f.header;
  if (h.shard >= h.shards || h.shards > h.samples) std::abort();
  if (hevctl::study::shard_range(h.samples, h.shard, h.shards) != std::pair{h.first, h.last}) {
    std::abort();
  }
  const std::size_t count =
      h.mode == hevctl::study::MonteCarloMode::kLti ? f.lti.size() : f.nonlinear.size();
  if (count != h.last - h.first || count > kLimits.max_samples) std::abort();
  for (std::size_t i = 0; i < f.lti.size(); ++i) {
    if (f.lti[i].index != h.first + i || f.lti[i].x.size() != kLimits.dimension) std::abort();
  }
  for (std::size_t i = 0; i < f.nonlinear.size(); ++i) {
    if (f.nonlinear[i].index != h.first + i || f.nonlinear[i].x.size() != kLimits.dimension) {
      std::abort();
    }
  }
  // What it read writes back to a shard the reader accepts, to the same text.
  const std::string text = text_of(f);
  std::istringstream again(text);
  try {
    if (text_of(hevctl::report::read_shard(again, "fuzz.json", kLimits)) != text) std::abort();
  } catch (const std::invalid_argument&) {
    std::abort();  // refused what it wrote itself
  }
  return 0;
}
