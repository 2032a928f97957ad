// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hevctl::core {

/// One table of (value, name) pairs per enum, kept beside the enum in its header: to_string()
/// and parse read the same table, and a parse error lists the accepted names (OSQP's one
/// message table per enum, `osqp_api_constants.h`). Names are the spellings written to files
/// and read from the command line; status names are snake_case, option names as the CLI
/// spells them.
template <typename Enum, std::size_t n>
using NameTable = std::array<std::pair<Enum, std::string_view>, n>;

/// What name_of() gives for a value the table lacks (a cast from an integer out of range).
inline constexpr std::string_view kInvalidName = "(invalid)";

/// The name of `value`, or kInvalidName when the table lacks it.
template <typename Enum, std::size_t n>
constexpr std::string_view name_of(const NameTable<Enum, n>& table, Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return kInvalidName;
}

/// Whether `value` is in the table.
template <typename Enum, std::size_t n>
constexpr bool is_valid(const NameTable<Enum, n>& table, Enum value) {
  for (const auto& entry : table) {
    if (entry.first == value) return true;
  }
  return false;
}

/// The names in table order, joined by ", ".
/// Whether `text` is one of the table's names.
template <typename Enum, std::size_t n>
constexpr bool is_name(const NameTable<Enum, n>& table, std::string_view text) {
  for (const auto& entry : table) {
    if (entry.second == text) return true;
  }
  return false;
}

template <typename Enum, std::size_t n>
std::string joined_names(const NameTable<Enum, n>& table) {
  std::string joined;
  for (const auto& entry : table) {
    if (!joined.empty()) joined += ", ";
    joined += entry.second;
  }
  return joined;
}

/// The names in table order (for a CLI's list of choices).
template <typename Enum, std::size_t n>
std::vector<std::string> names_of(const NameTable<Enum, n>& table) {
  std::vector<std::string> names;
  names.reserve(n);
  for (const auto& entry : table) names.emplace_back(entry.second);
  return names;
}

/// The value named `text`. Throws std::invalid_argument "unknown WHAT 'text'; valid names:
/// a, b, c" when no entry has that name (exact, case-sensitive match).
template <typename Enum, std::size_t n>
Enum parse_name(const NameTable<Enum, n>& table, std::string_view text, std::string_view what) {
  for (const auto& [v, name] : table) {
    if (name == text) return v;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(text) +
                              "'; valid names: " + joined_names(table));
}

}  // namespace hevctl::core
