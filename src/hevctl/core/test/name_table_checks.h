// SPDX-License-Identifier: GPL-3.0-or-later
//
// Checks every module's name-table test runs on each of its enums: every entry round-trips
// through the module's own to_string() and parse function, and an unknown name's error lists
// every valid name.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/core/name_table.h"

namespace hevctl::core::testing {

/// to_string(value) is the table's name, names are distinct and non-empty.
template <typename Enum, std::size_t n, typename ToString>
void expect_names_match(const NameTable<Enum, n>& table, ToString to_string) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto& [value, name] = table[i];
    EXPECT_FALSE(name.empty()) << "entry " << i;
    EXPECT_EQ(std::string_view(to_string(value)), name) << "entry " << i;
    for (std::size_t k = i + 1; k < n; ++k) {
      EXPECT_NE(table[k].first, value) << "entries " << i << " and " << k;
      EXPECT_NE(table[k].second, name) << "entries " << i << " and " << k;
    }
  }
}

/// parse(to_string(value)) == value for every entry, and parse("no such name") throws
/// std::invalid_argument whose message quotes the text and lists every name of the table.
template <typename Enum, std::size_t n, typename ToString, typename Parse>
void expect_round_trip(const NameTable<Enum, n>& table, ToString to_string, Parse parse) {
  expect_names_match(table, to_string);
  for (const auto& [value, name] : table) {
    EXPECT_EQ(parse(std::string(to_string(value))), value) << name;
  }
  try {
    parse(std::string("no such name"));
    ADD_FAILURE() << "parse accepted 'no such name'";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'no such name'"), std::string::npos) << what;
    EXPECT_NE(what.find("valid names: " + joined_names(table)), std::string::npos) << what;
  }
}

/// expect_names_match with the enum's own to_string (found by argument-dependent lookup).
template <typename Enum, std::size_t n>
void expect_names_match(const NameTable<Enum, n>& table) {
  expect_names_match(table, [](Enum value) { return to_string(value); });
}

/// expect_round_trip with the enum's own to_string (found by argument-dependent lookup).
template <typename Enum, std::size_t n, typename Parse>
void expect_round_trip(const NameTable<Enum, n>& table, Parse parse) {
  expect_round_trip(
      table, [](Enum value) { return to_string(value); }, parse);
}

}  // namespace hevctl::core::testing
