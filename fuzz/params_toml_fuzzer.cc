// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: plant::parameters_from_toml (the --params FILE.toml loader) on arbitrary
// bytes (tools/run-fuzzers.sh). Every input must either give a parameter set that validates or
// throw std::invalid_argument; anything else, and every ASan/UBSan report, is a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "hevctl/plant/parameter_sets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hevctl::plant::Parameters p;
  try {
    p = hevctl::plant::parameters_from_toml(text, "fuzz.toml");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  try {
    hevctl::plant::validate(p);
  } catch (const std::invalid_argument&) {
    std::abort();  // accepted a set that does not validate
  }
  return 0;
}
