// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace hevctl::core {

/// How a summary spells a NaN, the value of a quantity that does not exist (docs/cli.md: `null`
/// in JSON, `undefined` in a summary), and the infinities. JSON and CSV data are not human text
/// and keep their own conventions.
inline constexpr std::string_view kUndefinedText = "undefined";
inline constexpr std::string_view kInfinityText = "inf";
inline constexpr std::string_view kNegativeInfinityText = "-inf";

namespace internal {

inline std::string non_finite_text(double x) {
  if (std::isnan(x)) return std::string(kUndefinedText);
  return std::string(x > 0.0 ? kInfinityText : kNegativeInfinityText);
}

}  // namespace internal

/// `x` rounded to `significant` significant digits as printf's "%.{significant}g" writes it
/// (1234.5 → "1234.5" at 6, "1.23e+03" at 3), followed by `unit` (e.g. " dB"). NaN is
/// "undefined", ±inf "inf" / "-inf", both without the unit (a margin that does not exist has
/// none). For a summary line; a value that must be read back exactly goes through
/// format_value() or JSON.
inline std::string format_number(double x, int significant = 6, std::string_view unit = {}) {
  if (!std::isfinite(x)) return internal::non_finite_text(x);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, x);
  return std::string(buffer) + std::string(unit);
}

/// The shortest text that reads back as exactly `x` (std::to_chars' shortest round trip: 30.8 →
/// "30.8", not "30.800000000000001"; 1e-6 → "1e-06"), for echoing a value a person typed or a
/// step value in a message. A NaN is "nan" and ±inf "inf" / "-inf", as they are typed and read
/// back (`--rtol nan` is quoted as typed; "undefined" is format_number's word for a result that
/// does not exist, not a value anyone typed).
inline std::string format_value(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return internal::non_finite_text(x);
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return {buffer, result.ptr};
}

/// `x` as printf's "%.10g" writes it: ten significant digits (1/3 → "0.3333333333"), "nan",
/// "inf" and "-inf". The values quoted by plant's and control's validation messages.
inline std::string format_ten_digits(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

}  // namespace hevctl::core
