// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: lti::TransferFunction::parse on arbitrary bytes (tools/run-fuzzers.sh).
// Every input must either parse or throw TfParseError naming a column inside the text (or one
// past its end); a parsed function must read back from its own to_string(), as
// transfer_function.h promises. Anything else, and every ASan/UBSan report, is a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hevctl/lti/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hevctl::lti::TransferFunction g;
  try {
    g = hevctl::lti::TransferFunction::parse(text);
  } catch (const hevctl::lti::TfParseError& e) {
    if (e.column() < 1 || e.column() > size + 1) std::abort();
    return 0;
  }
  try {
    (void)hevctl::lti::TransferFunction::parse(g.to_string());
  } catch (const hevctl::lti::TfParseError&) {
    std::abort();  // to_string() wrote something parse() does not read back
  }
  return 0;
}
