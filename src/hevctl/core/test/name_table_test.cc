// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/core/name_table.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hevctl::core {
namespace {

enum class Color { kRed, kGreen, kDarkBlue };

constexpr NameTable<Color, 3> kColorNames = {{
    {Color::kRed, "red"},
    {Color::kGreen, "green"},
    {Color::kDarkBlue, "dark_blue"},
}};

TEST(NameTableTest, EveryEntryRoundTrips) {
  for (const auto& [value, name] : kColorNames) {
    EXPECT_EQ(name_of(kColorNames, value), name);
    EXPECT_EQ(parse_name(kColorNames, name, "color"), value);
    EXPECT_TRUE(is_valid(kColorNames, value));
  }
}

TEST(NameTableTest, IsNameAcceptsExactlyTheTablesNames) {
  static_assert(is_name(kColorNames, "dark_blue"));
  EXPECT_TRUE(is_name(kColorNames, "red"));
  EXPECT_FALSE(is_name(kColorNames, "Red"));
  EXPECT_FALSE(is_name(kColorNames, "dark-blue"));
  EXPECT_FALSE(is_name(kColorNames, ""));
}

TEST(NameTableTest, NameOfIsConstexpr) {
  static_assert(name_of(kColorNames, Color::kDarkBlue) == "dark_blue");
  static_assert(is_valid(kColorNames, Color::kGreen));
}

TEST(NameTableTest, ValueOutsideTheTableIsInvalid) {
  const auto bad = static_cast<Color>(17);
  EXPECT_EQ(name_of(kColorNames, bad), kInvalidName);
  EXPECT_FALSE(is_valid(kColorNames, bad));
}

TEST(NameTableTest, UnknownNameListsEveryValidName) {
  try {
    parse_name(kColorNames, "Red", "color");
    FAIL() << "parse_name accepted 'Red'";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown color 'Red'; valid names: red, green, dark_blue");
  }
  EXPECT_THROW(parse_name(kColorNames, "", "color"), std::invalid_argument);
}

TEST(NameTableTest, NamesInTableOrder) {
  EXPECT_EQ(names_of(kColorNames), (std::vector<std::string>{"red", "green", "dark_blue"}));
  EXPECT_EQ(joined_names(kColorNames), "red, green, dark_blue");
}

}  // namespace
}  // namespace hevctl::core
