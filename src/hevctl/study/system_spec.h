// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hevctl/lti/transfer_function.h"

namespace hevctl::study {

/// A plant or controller named on the command line:
/// - `paper:NAME` — a published transfer function (paper:G_N, paper:G_L, paper:G_U,
///   paper:C_hinf, paper:G_ETCS, paper:G_vehicle, paper:W1, ...);
/// - `gain:K` — the static gain K (a finite number, nothing after it);
/// - anything else — a transfer-function string, e.g. "(100s+1)/(s+100)".
/// Throws std::invalid_argument (TfParseError for strings) whose message names `what`
/// ("--plant", "--controller") and the offending text; also for a transfer-function string
/// whose coefficients do not determine its frequency response to 8 digits
/// (lti::response_conditioning above kMaxResponseCondition: (s + 1)^n from n of about 50 on),
/// naming its order.
lti::TransferFunction resolve_system(std::string_view spec, std::string_view what);

/// resolve_system for the option `key` ("plant", "w1"): its errors are core::OptionError about
/// the key, worded as resolve_system words them for the key's flag ("--plant 'x': ...").
lti::TransferFunction resolve_system_option(std::string_view spec, const std::string& key);

/// The largest condition number of a transfer function's response in its coefficients
/// (lti::response_conditioning) that a transfer-function string may have: 1e8, 8 of double
/// precision's 16 digits.
inline constexpr double kMaxResponseCondition = 1e8;

/// The whole of `text` as a finite number (std::from_chars: locale-free), or nullopt for empty
/// text, trailing characters, overflow, inf or NaN.
std::optional<double> finite_number(std::string_view text);
/// The whole of `text` as a non-negative integer (a seed), or nullopt.
std::optional<std::uint64_t> unsigned_number(std::string_view text);

}  // namespace hevctl::study
