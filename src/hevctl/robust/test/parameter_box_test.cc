// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/parameter_box.h"

#include <set>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hevctl::robust {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

ParameterBox unit_box(std::size_t d) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < d; ++i) names.push_back("x" + std::to_string(i));
  return ParameterBox(names, std::vector<double>(d, -1.0), std::vector<double>(d, 2.0));
}

TEST(ParameterBox, RejectsBadBoxesNamingTheCoordinate) {
  EXPECT_THROW(ParameterBox({"a"}, {1.0, 2.0}, {3.0}), std::invalid_argument);
  EXPECT_THROW(ParameterBox({}, {}, {}), std::invalid_argument);
  EXPECT_THROW(ParameterBox({"a", "a"}, {0.0, 0.0}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THAT([&] { const ParameterBox bad({"R_a"}, {2.5}, {1.5}); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("R_a"), HasSubstr("2.5"))));
}

TEST(ParameterBox, UnitMappingAndContainment) {
  const ParameterBox box({"a", "b"}, {1.0, -2.0}, {3.0, -2.0});  // b degenerate
  EXPECT_EQ(box.from_unit({0.0, 0.7}), (ParameterVector{1.0, -2.0}));
  EXPECT_EQ(box.from_unit({1.0, 0.0}), (ParameterVector{3.0, -2.0}));
  EXPECT_EQ(box.center(), (ParameterVector{2.0, -2.0}));
  EXPECT_TRUE(box.contains({2.5, -2.0}));
  EXPECT_FALSE(box.contains({3.5, -2.0}));
  EXPECT_FALSE(box.contains({2.5}));
  EXPECT_EQ(box.clamp({5.0, 0.0}), (ParameterVector{3.0, -2.0}));
  EXPECT_EQ(box.index_of("b"), 1U);
  EXPECT_THROW((void)box.index_of("c"), std::invalid_argument);
  EXPECT_THROW((void)box.from_unit({0.5}), std::invalid_argument);
}

// A d-cube has 2^d vertices, all distinct, each coordinate at an end of its interval.
TEST(ParameterBox, VerticesCountIsTwoToTheD) {
  for (std::size_t d : {1U, 2U, 5U, 10U}) {
    const ParameterBox box = unit_box(d);
    const std::vector<ParameterVector> v = box_vertices(box);
    ASSERT_EQ(v.size(), std::size_t{1} << d);
    EXPECT_EQ(vertex_count(box), std::uint64_t{1} << d);
    const std::set<ParameterVector> distinct(v.begin(), v.end());
    EXPECT_EQ(distinct.size(), v.size());
    for (const ParameterVector& x : v) {
      for (double xi : x) EXPECT_TRUE(xi == -1.0 || xi == 2.0);
    }
  }
  const ParameterBox box = unit_box(3);
  EXPECT_EQ(box_vertex(box, 0), (ParameterVector{-1.0, -1.0, -1.0}));
  EXPECT_EQ(box_vertex(box, 5), (ParameterVector{2.0, -1.0, 2.0}));  // bits 0 and 2
  EXPECT_THROW((void)box_vertex(box, 8), std::invalid_argument);
  EXPECT_THROW((void)box_vertices(unit_box(12), 1000), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::robust
