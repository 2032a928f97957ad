// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/core/scalar_search.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hevctl::core {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- find_root (Boost.Math TOMS 748) --------------------------------------------------------

TEST(FindRoot, SquareRootOfTwoToTheRelativeTolerance) {
  // x² − 2 on [1, 2]: the root √2 (analytic). The accepted bracket is at most
  // 4 eps · 2 wide and holds √2, so either end is that close.
  const auto r = find_root([](double x) { return x * x - 2.0; }, 1.0, 2.0, RootTolerance{});
  ASSERT_TRUE(r.converged()) << describe(r);
  EXPECT_NEAR(r.x, std::numbers::sqrt2, 4.0 * kEps * 2.0);
  EXPECT_NEAR(r.f, r.x * r.x - 2.0, 0.0);  // f is the value at x, not recomputed elsewhere
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, kDefaultMaxIterations);
}

TEST(FindRoot, AbsoluteToleranceGivenEndValuesAndReversedEnds) {
  // e^x − 3 on [2, 0] (ends given in reverse, with their values): the root ln 3 (analytic).
  auto f = [](double x) { return std::exp(x) - 3.0; };
  const RootTolerance tolerance{.absolute = 1e-10, .relative = 0.0};
  const auto r = find_root(f, 2.0, f(2.0), 0.0, f(0.0), tolerance, 40);
  ASSERT_TRUE(r.converged()) << describe(r);
  EXPECT_NEAR(r.x, std::log(3.0), 1e-10);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, 40);
}

TEST(FindRoot, AZeroAtAnEndNeedsNoIteration) {
  const auto r = find_root([](double x) { return x - 1.0; }, 1.0, 3.0, RootTolerance{});
  EXPECT_TRUE(r.converged());
  EXPECT_EQ(r.x, 1.0);
  EXPECT_EQ(r.f, 0.0);
  EXPECT_EQ(r.iterations, 0);
}

TEST(FindRoot, NoSignChangeIsAStatus) {
  // x² + 1 > 0 everywhere: no root in [−1, 2]; x is the end with the smaller |f|.
  const auto r = find_root([](double x) { return x * x + 1.0; }, -1.0, 2.0, RootTolerance{});
  EXPECT_EQ(r.status, SearchStatus::kNoSignChange);
  EXPECT_EQ(r.x, -1.0);
  EXPECT_EQ(r.f, 2.0);
  EXPECT_EQ(r.iterations, 0);
}

TEST(FindRoot, TwoEvaluationsDoNotReachMachinePrecision) {
  int calls = 0;
  auto f = [&](double x) {
    ++calls;
    return x * x * x - 2.0;
  };
  const auto r = find_root(f, 0.0, 2.0, RootTolerance{}, 2);
  EXPECT_EQ(r.status, SearchStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(calls, 2 + 2);  // the two ends, then the two allowed
  EXPECT_GT(r.x, 0.0);      // the best estimate, inside the bracket
  EXPECT_LT(r.x, 2.0);
  EXPECT_EQ(r.f, r.x * r.x * r.x - 2.0);
}

TEST(FindRoot, NonFiniteValuesAreAStatus) {
  // Finite at the ends, NaN inside: stopped at the first interior evaluation.
  auto nan_inside = [](double x) { return x == 0.0 || x == 1.0 ? x - 0.5 : kNaN; };
  const auto inside = find_root(nan_inside, 0.0, 1.0, RootTolerance{});
  EXPECT_EQ(inside.status, SearchStatus::kNonFinite);
  EXPECT_EQ(inside.iterations, 1);
  EXPECT_GT(inside.x, 0.0);
  EXPECT_LT(inside.x, 1.0);
  EXPECT_TRUE(std::isnan(inside.f));

  // An infinite end value: nothing to iterate on.
  auto inf_at_zero = [](double x) {
    return x == 0.0 ? std::numeric_limits<double>::infinity() : x - 0.5;
  };
  const auto end = find_root(inf_at_zero, 0.0, 1.0, RootTolerance{});
  EXPECT_EQ(end.status, SearchStatus::kNonFinite);
  EXPECT_EQ(end.x, 0.0);
  EXPECT_EQ(end.iterations, 0);
}

TEST(FindRoot, ThrowsForNoIterations) {
  EXPECT_THROW(find_root([](double x) { return x; }, -1.0, 1.0, RootTolerance{}, 0),
               std::invalid_argument);
}

// ---- find_maximum (Boost.Math brent_find_minima) --------------------------------------------

// Brent's stopping rule (Boost.Math): the final bracket, which holds both x and the maximizer,
// is at most 4 tol (|x| + 1/4) wide, tol = 2^-25.
double location_bound(double x) { return 4.0 * std::ldexp(1.0, -25) * (std::abs(x) + 0.25); }

TEST(FindMaximum, SineAtHalfPi) {
  // sin on [1, 2]: maximum 1 at π/2 (analytic). At a smooth maximum f is off by
  // (Δx)²/2 at most.
  const auto r = find_maximum([](double x) { return std::sin(x); }, 1.0, 2.0);
  ASSERT_TRUE(r.converged()) << describe(r);
  const double dx = location_bound(std::numbers::pi / 2.0);
  EXPECT_NEAR(r.x, std::numbers::pi / 2.0, dx);
  EXPECT_NEAR(r.f, 1.0, 0.5 * dx * dx + kEps);
  EXPECT_EQ(r.f, std::sin(r.x));
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, kDefaultMaxIterations);
}

TEST(FindMaximum, ParabolaInReversedInterval) {
  // 1 − (x − 0.3)² on [1, 0]: maximum 1 at 0.3 (analytic).
  const auto r = find_maximum([](double x) { return 1.0 - (x - 0.3) * (x - 0.3); }, 1.0, 0.0, 50);
  ASSERT_TRUE(r.converged()) << describe(r);
  EXPECT_NEAR(r.x, 0.3, location_bound(0.3));
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, 50);
}

TEST(FindMaximum, TwoIterationsAreNotEnough) {
  const auto r = find_maximum([](double x) { return std::sin(x); }, 0.0, 3.0, 2);
  EXPECT_EQ(r.status, SearchStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.f, std::sin(r.x));  // the best point seen
}

TEST(FindMaximum, NonFiniteValuesAreAStatus) {
  auto nan_left = [](double x) { return x < 1.5 ? kNaN : -x; };
  const auto r = find_maximum(nan_left, 1.0, 2.0);
  EXPECT_EQ(r.status, SearchStatus::kNonFinite);
  EXPECT_LT(r.x, 1.5);
  EXPECT_TRUE(std::isnan(r.f));
}

TEST(FindMaximum, ThrowsForNoIterations) {
  EXPECT_THROW(find_maximum([](double x) { return -x * x; }, -1.0, 1.0, 0), std::invalid_argument);
}

TEST(SearchStatus, NamesAndDescription) {
  EXPECT_EQ(to_string(SearchStatus::kConverged), "converged");
  EXPECT_EQ(to_string(SearchStatus::kMaxIterations), "max_iterations");
  EXPECT_EQ(to_string(SearchStatus::kNoSignChange), "no_sign_change");
  EXPECT_EQ(to_string(SearchStatus::kNonFinite), "non_finite");
  const SearchResult r{1.5, 0.25, 2, SearchStatus::kMaxIterations};
  EXPECT_EQ(describe(r), "max_iterations after 2 evaluations, at x = 1.5 (f = 0.25)");
}

}  // namespace
}  // namespace hevctl::core
