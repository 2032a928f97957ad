// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What `hevctl analyze` analyses (lti::analyze_loop): a plant and a controller in unity
// negative feedback and the skew of the disk margin, with its options once (core/fields.h)
// for the flags, --config TOML and the docs.

#include <optional>
#include <string>

#include "hevctl/core/fields.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/time_response.h"

namespace hevctl::study {

struct LoopQuery {
  std::string plant;                  ///< a system spec (study::resolve_system); required
  std::string controller = "gain:1";  ///< a controller spec (study::parse_controller_spec)
  double skew = 0.0;                  ///< the disk margin's skew sigma, finite
};

/// plant, controller, skew: `hevctl analyze`'s flags (--KEY) and its --config keys. The
/// specs are resolved by the caller (naming --plant / --controller); skew's check refuses a
/// value that is not finite (core::OptionError naming the key, quoting the value).
const core::FieldTable<LoopQuery>& loop_query_fields();

/// The responses `hevctl analyze --out` writes (step.csv, bode.csv) as data.
struct LoopResponses {
  /// T's unit step on lti::step_response's grid; none for an unstable closed loop.
  std::optional<lti::TimeResponse> step;
  /// L = C P on lti::default_frequencies(L, 1000).
  lti::Bode bode;
};

LoopResponses loop_responses(const lti::LoopAnalysis& analysis);

}  // namespace hevctl::study
