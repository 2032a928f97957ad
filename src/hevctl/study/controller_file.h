// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The controller file that `hevctl hinf --out` and `hevctl reduce --out` write and every
// `--controller FILE.json` reads (study::read_controller_file, controller_spec.h), from text:
// the reader that fuzz/controller_file_fuzzer.cc exercises.

#include <string>
#include <string_view>

#include "hevctl/lti/state_space.h"

namespace hevctl::study {

/// The state space of a controller file's text: its top-level "realization" object's "a",
/// "b", "c", "d" (arrays of rows of numbers; a static gain may give a, b and c empty).
/// Throws std::invalid_argument naming `source` for: text that is not JSON (the parser's
/// message without its "[json.exception...]" tag), a number beyond double range (with the
/// keys leading to it, e.g. realization.a), nesting deeper than core::kMaxJsonDepth, a missing
/// or malformed realization, and matrices the state space refuses. Quotes at most
/// core::kMaxQuotedChars characters of any input.
lti::StateSpace controller_from_json(std::string_view text, const std::string& source);

}  // namespace hevctl::study
