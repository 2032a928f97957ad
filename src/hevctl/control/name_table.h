// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace hevctl::control {

/// One table of (value, name) pairs per enum: to_string() and parse from the same table, the
/// accepted names listed in the error (OSQP's one-table-per-enum message constants).
template <typename Enum, std::size_t n>
using NameTable = std::array<std::pair<Enum, std::string_view>, n>;

/// The name of `value`, or "(invalid)" when the table lacks it.
template <typename Enum, std::size_t n>
constexpr std::string_view name_of(const NameTable<Enum, n>& table, Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "(invalid)";
}

template <typename Enum, std::size_t n>
constexpr bool is_valid(const NameTable<Enum, n>& table, Enum value) {
  return name_of(table, value) != "(invalid)";
}

/// The value named `text`; throws std::invalid_argument "unknown WHAT 'text'; valid names:
/// a, b, c" otherwise.
template <typename Enum, std::size_t n>
Enum parse_name(const NameTable<Enum, n>& table, std::string_view text, const char* what) {
  std::string valid;
  for (const auto& [v, name] : table) {
    if (name == text) return v;
    valid += (valid.empty() ? "" : ", ") + std::string(name);
  }
  throw std::invalid_argument(std::string("unknown ") + what + " '" + std::string(text) +
                              "'; valid names: " + valid);
}

}  // namespace hevctl::control
