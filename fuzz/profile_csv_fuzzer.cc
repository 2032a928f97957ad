// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the CSV profile readers sim::parse_speed_profile_csv and
// sim::parse_grade_csv on the same arbitrary bytes (tools/run-fuzzers.sh). Every input must
// either give a profile that is finite wherever it is evaluated, or throw std::invalid_argument
// (CsvError); anything else, and every ASan/UBSan report, is a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "hevctl/sim/profiles.h"

namespace {

constexpr double kTimes[] = {-1.0, 0.0, 0.5, 1.0, 7.25, 20.0, 1e6};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hevctl::sim::ReferenceProfile r = hevctl::sim::parse_speed_profile_csv(text, "fuzz.csv");
    for (double t : kTimes)
      if (!std::isfinite(r.value(t))) std::abort();
  } catch (const std::invalid_argument&) {
  }
  try {
    const hevctl::sim::GradeProfile g = hevctl::sim::parse_grade_csv(text, "fuzz.csv");
    for (double t : kTimes)
      if (!std::isfinite(g.beta(t, t))) std::abort();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
