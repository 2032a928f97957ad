// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/system_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::study {

std::optional<double> finite_number(std::string_view text) {
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(x)) {
    return std::nullopt;
  }
  return x;
}

std::optional<std::uint64_t> unsigned_number(std::string_view text) {
  std::uint64_t n = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return n;
}

lti::TransferFunction resolve_system(std::string_view spec, std::string_view what) {
  const std::string where(what);
  if (spec.empty()) throw std::invalid_argument(where + ": empty system specification");
  if (spec.starts_with("paper:")) {
    const std::string_view name = spec.substr(6);
    try {
      return plant::paper_transfer_function(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + " '" + core::excerpt(spec) + "': " + e.what());
    }
  }
  if (spec.starts_with("gain:")) {
    const std::optional<double> k = finite_number(spec.substr(5));
    if (!k) {
      throw std::invalid_argument(where + " '" + core::excerpt(spec) +
                                  "': expected gain:K with K a finite number, e.g. gain:1e-4");
    }
    return lti::TransferFunction(*k);
  }
  lti::TransferFunction g;
  try {
    g = lti::TransferFunction::parse(spec);
  } catch (const lti::TfParseError& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  // Coefficients that do not determine the response (issue 28: 1/(s+1)^150 discretized to an
  // unstable system with a DC gain of -9163, exit 0; 1/(s+1)^200 was refused as "102 states",
  // the size of its rounding-noise realization): no computation from them means anything.
  const lti::ResponseConditioning rc = lti::response_conditioning(g);
  if (!(rc.condition <= kMaxResponseCondition)) {
    throw std::invalid_argument(
        where + " '" + core::excerpt(spec) + "': order " +
        std::to_string(std::max(g.num().degree(), g.den().degree())) +
        ", and its coefficients do not determine its response in double precision (condition " +
        core::format_number(rc.condition, 3) + " at " + core::format_number(rc.frequency, 4) +
        " rad/s, above the limit " + core::format_number(kMaxResponseCondition, 3) +
        "): give it in factors of lower order, or in state space");
  }
  return g;
}

lti::TransferFunction resolve_system_option(std::string_view spec, const std::string& key) {
  try {
    return resolve_system(spec, core::OptionError::render(key, ""));
  } catch (const std::invalid_argument& e) {
    throw core::OptionError(key, e.what(), core::OptionError::Verbatim{});
  }
}

}  // namespace hevctl::study
