// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: study::controller_from_json (the reader of the controller files that
// `hevctl hinf --out` and `hevctl reduce --out` write and every `--controller FILE.json`
// reads) on arbitrary bytes (tools/run-fuzzers.sh). Every input must either give a state
// space whose matrices agree in size, or throw std::invalid_argument whose message quotes a
// bounded excerpt of the input; anything else, and every ASan/UBSan report, is a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "hevctl/core/limits.h"
#include "hevctl/study/controller_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hevctl::lti::StateSpace sys = hevctl::study::controller_from_json(text, "fuzz.json");
    const Eigen::Index n = sys.nstates();
    const Eigen::Index m = sys.ninputs();
    const Eigen::Index p = sys.noutputs();
    if (sys.a().rows() != n || sys.a().cols() != n || sys.b().rows() != n || sys.b().cols() != m ||
        sys.c().rows() != p || sys.c().cols() != n || sys.d().rows() != p || sys.d().cols() != m) {
      std::abort();  // accepted matrices that do not form a state space
    }
  } catch (const std::invalid_argument& e) {
    // One error line, bounded whatever the input: the file name, a reason and at most a few
    // excerpts of core::kMaxQuotedChars characters each.
    if (std::string_view(e.what()).size() > 8 * hevctl::core::kMaxQuotedChars + 400) std::abort();
  }
  return 0;
}
