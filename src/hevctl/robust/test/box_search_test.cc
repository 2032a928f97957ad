// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/box_search.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hevctl::robust {
namespace {

using Fn = std::function<double(const ParameterVector&)>;

// f = (x0 − 0.3)² + 2 (x1 + 0.2)² + 0.5 (x2 − 0.9)² on [−1, 1]³: analytic minimum 0 at the
// interior point (0.3, −0.2, 0.9), not a vertex, not on the Sobol' grid.
TEST(BoxSearch, FindsTheAnalyticInteriorMinimum) {
  const ParameterBox box({"a", "b", "c"}, {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0});
  const Fn f = [](const ParameterVector& x) {
    return std::pow(x[0] - 0.3, 2) + 2.0 * std::pow(x[1] + 0.2, 2) + 0.5 * std::pow(x[2] - 0.9, 2);
  };
  BoxSearchOptions o;
  o.sense = SearchSense::kMinimize;
  o.samples = 64;
  const BoxSearchResult r = search_box(box, f, o);
  EXPECT_EQ(r.stage, SearchStage::kLocal);
  // The compass search stops at step 1e-6 of the width 2: |x − x*| <= 2e-6 per coordinate.
  EXPECT_NEAR(r.worst[0], 0.3, 4e-6);
  EXPECT_NEAR(r.worst[1], -0.2, 4e-6);
  EXPECT_NEAR(r.worst[2], 0.9, 4e-6);
  EXPECT_LT(r.value, 1e-10);
  EXPECT_EQ(r.vertices_evaluated, 8U);
  EXPECT_EQ(r.samples_evaluated, 64U);
}

// The maximum of a linear function is a vertex: f = 3x − 2y + z on [0,1]×[−1,2]×[5,6] has its
// maximum 3 + 2 + 6 = 11 at (1, −1, 6); found in stage 1.
TEST(BoxSearch, MaximumOfALinearFunctionIsAVertex) {
  const ParameterBox box({"x", "y", "z"}, {0.0, -1.0, 5.0}, {1.0, 2.0, 6.0});
  const Fn f = [](const ParameterVector& x) { return 3.0 * x[0] - 2.0 * x[1] + x[2]; };
  const BoxSearchResult r = search_box(box, f);
  EXPECT_EQ(r.stage, SearchStage::kVertex);
  EXPECT_EQ(r.worst, (ParameterVector{1.0, -1.0, 6.0}));
  EXPECT_DOUBLE_EQ(r.value, 11.0);
  EXPECT_DOUBLE_EQ(r.best_vertex_value, 11.0);
}

// A minimum on a face: f = (x − 2)² + y² on [0, 1]² has its minimum 1 at (1, 0) — with vertices
// disabled the compass search must reach the face x = 1 and the interior y = 0.
TEST(BoxSearch, LocalSearchReachesAFace) {
  const ParameterBox box({"x", "y"}, {0.0, -1.0}, {1.0, 1.0});
  const Fn f = [](const ParameterVector& x) { return std::pow(x[0] - 2.0, 2) + x[1] * x[1]; };
  BoxSearchOptions o;
  o.sense = SearchSense::kMinimize;
  const LocalSearchResult l = local_search(box, f, {0.1, 0.7}, o);
  EXPECT_DOUBLE_EQ(l.x[0], 1.0);
  EXPECT_NEAR(l.x[1], 0.0, 4e-6);
  EXPECT_NEAR(l.value, 1.0, 1e-10);
}

TEST(BoxSearch, IdenticalForAnyThreadCount) {
  const ParameterBox box({"a", "b", "c", "d"}, {0.0, 0.0, 0.0, 0.0}, {1.0, 2.0, 3.0, 4.0});
  const Fn f = [](const ParameterVector& x) {
    return std::sin(3.0 * x[0]) * std::cos(2.0 * x[1]) + 0.1 * x[2] * x[3];
  };
  BoxSearchOptions o;
  o.scheme = SamplingScheme::kLatinHypercube;
  o.samples = 500;
  o.threads = 1;
  const BoxSearchResult one = search_box(box, f, o);
  o.threads = 2;
  const BoxSearchResult two = search_box(box, f, o);
  o.threads = 7;
  const BoxSearchResult seven = search_box(box, f, o);
  EXPECT_EQ(one.worst, two.worst);
  EXPECT_EQ(one.worst, seven.worst);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.evaluations, seven.evaluations);
}

TEST(BoxSearch, BadOptionsThrow) {
  const ParameterBox box({"a"}, {0.0}, {1.0});
  const Fn f = [](const ParameterVector& x) { return x[0]; };
  BoxSearchOptions o;
  o.vertices = false;
  o.samples = 0;
  EXPECT_THROW((void)search_box(box, f, o), std::invalid_argument);
  o = {};
  o.min_step = 0.0;
  EXPECT_THROW((void)search_box(box, f, o), std::invalid_argument);
  EXPECT_THROW((void)local_search(box, f, {2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::robust
