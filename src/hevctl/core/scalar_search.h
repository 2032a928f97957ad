// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl (not installed as API): the one-dimensional root and extremum searches of
// lti (step_info, stability_margins, hinf_norm), control (tune_pi) and sim (the kinks of the
// dense-output quadrature), as thin wrappers over Boost.Math that say how the search ended; in
// core, below all three. Include it only from .cc files and internal headers of targets that
// link Boost::headers privately: no public header may include Boost (hevctl::core itself does
// not link Boost: each user does).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "hevctl/core/name_table.h"

namespace hevctl::core {

/// How a search ended. Only kConverged meets the requested tolerance; every caller turns the
/// others into its own numerical-failure status.
enum class SearchStatus {
  kConverged,
  kMaxIterations,  ///< the tolerance was not met within max_iterations evaluations
  kNoSignChange,   ///< f(a) and f(b) have the same sign (neither is 0): no root is bracketed
  kNonFinite,      ///< f returned inf or NaN (at x), or an end was not finite
};

/// The one name table of SearchStatus (snake_case, as every status hevctl writes).
inline constexpr core::NameTable<SearchStatus, 4> kSearchStatusNames = {{
    {SearchStatus::kConverged, "converged"},
    {SearchStatus::kMaxIterations, "max_iterations"},
    {SearchStatus::kNoSignChange, "no_sign_change"},
    {SearchStatus::kNonFinite, "non_finite"},
}};

constexpr std::string_view to_string(SearchStatus status) {
  return core::name_of(kSearchStatusNames, status);
}

/// The outcome of find_root() or find_maximum().
struct SearchResult {
  /// The root or maximizer. When not converged: the best estimate so far (kMaxIterations),
  /// the end with the smaller |f| (kNoSignChange), or where f was not finite (kNonFinite).
  double x = std::numeric_limits<double>::quiet_NaN();
  double f = std::numeric_limits<double>::quiet_NaN();  ///< f(x)
  /// Evaluations of f made by the Boost.Math iteration (its max_iter on return), <=
  /// max_iterations: for find_root() those inside (a, b), the two ends not counted; for
  /// find_maximum() those after the first, at b.
  int iterations = 0;
  SearchStatus status = SearchStatus::kConverged;

  bool converged() const { return status == SearchStatus::kConverged; }
};

/// One line for a caller's failure message, e.g. "max_iterations after 2 evaluations, at
/// x = 1.5 (f = 0.25)".
inline std::string describe(const SearchResult& r) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%s after %d evaluations, at x = %.17g (f = %.17g)",
                std::string(to_string(r.status)).c_str(), r.iterations, r.x, r.f);
  return buffer;
}

inline constexpr int kDefaultMaxIterations = 100;

/// Stopping rule of find_root(): the bracket [lo, hi] is accepted once
/// hi − lo <= absolute + relative · max(|lo|, |hi|).
struct RootTolerance {
  double absolute = 0.0;
  double relative = 4.0 * std::numeric_limits<double>::epsilon();
};

namespace detail {

struct NonFiniteValue {
  double x;
  double f;
};

inline void check_max_iterations(int max_iterations) {
  if (max_iterations < 1) {
    throw std::invalid_argument("scalar search: max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
}

}  // namespace detail

/// A root of f in [a, b] given fa = f(a) and fb = f(b) of opposite signs (or one of them 0),
/// by Alefeld, Potra & Shi's TOMS Algorithm 748 (ACM Trans. Math. Softw. 21, 1995: cubic
/// inverse interpolation and double-length secant steps inside a bracket that shrinks at
/// least by half every few evaluations; Boost.Math `toms748_solve`). Returns the end of the
/// final bracket with the smaller |f|: within the tolerance of the root. Not converged (and
/// no exception) when max_iterations evaluations leave the bracket wider than `tolerance`,
/// when fa and fb have the same sign, or when f returns inf or NaN. a and b may come in
/// either order. Throws std::invalid_argument for max_iterations < 1.
template <typename F>
SearchResult find_root(F&& f, double a, double fa, double b, double fb, RootTolerance tolerance,
                       int max_iterations = kDefaultMaxIterations) {
  detail::check_max_iterations(max_iterations);
  if (a > b) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  if (!std::isfinite(a) || !std::isfinite(fa)) return {a, fa, 0, SearchStatus::kNonFinite};
  if (!std::isfinite(b) || !std::isfinite(fb)) return {b, fb, 0, SearchStatus::kNonFinite};
  if (fa == 0.0) return {a, fa, 0, SearchStatus::kConverged};
  if (fb == 0.0) return {b, fb, 0, SearchStatus::kConverged};
  if ((fa > 0.0) == (fb > 0.0)) {
    return std::abs(fa) <= std::abs(fb) ? SearchResult{a, fa, 0, SearchStatus::kNoSignChange}
                                        : SearchResult{b, fb, 0, SearchStatus::kNoSignChange};
  }
  // TOMS 748 replaces the end of the bracket whose f has the sign of the new value, so the
  // final ends are the last points evaluated with each sign: their values are kept here
  // rather than evaluated again.
  double x_negative = fa < 0.0 ? a : b;
  double f_negative = fa < 0.0 ? fa : fb;
  double x_positive = fa < 0.0 ? b : a;
  double f_positive = fa < 0.0 ? fb : fa;
  int evaluations = 0;
  auto g = [&](double x) {
    const double v = f(x);
    ++evaluations;
    if (!std::isfinite(v)) throw detail::NonFiniteValue{x, v};
    if (v < 0.0) {
      x_negative = x;
      f_negative = v;
    } else if (v > 0.0) {
      x_positive = x;
      f_positive = v;
    }
    return v;
  };
  const auto accept = [tolerance](double lo, double hi) {
    return hi - lo <=
           tolerance.absolute + tolerance.relative * std::max(std::abs(lo), std::abs(hi));
  };
  auto iterations = static_cast<std::uintmax_t>(max_iterations);
  std::pair<double, double> bracket;
  try {
    bracket = boost::math::tools::toms748_solve(g, a, b, fa, fb, accept, iterations);
  } catch (const detail::NonFiniteValue& e) {
    return {e.x, e.f, evaluations, SearchStatus::kNonFinite};
  }
  SearchResult r;
  r.iterations = static_cast<int>(iterations);
  if (bracket.first == bracket.second) {  // f = 0 there exactly
    r.x = bracket.first;
    r.f = 0.0;
    return r;
  }
  auto value_at = [&](double x) {
    if (x == x_negative) return f_negative;
    if (x == x_positive) return f_positive;
    return static_cast<double>(f(x));  // not reached: the ends are the last points of each sign
  };
  const double f_lo = value_at(bracket.first);
  const double f_hi = value_at(bracket.second);
  const bool lo_better = std::abs(f_lo) <= std::abs(f_hi);
  r.x = lo_better ? bracket.first : bracket.second;
  r.f = lo_better ? f_lo : f_hi;
  if (!accept(bracket.first, bracket.second)) r.status = SearchStatus::kMaxIterations;
  if (!std::isfinite(r.f)) r.status = SearchStatus::kNonFinite;
  return r;
}

/// find_root() evaluating f(a) and f(b) itself (those two evaluations are not counted in
/// iterations).
template <typename F>
SearchResult find_root(F&& f, double a, double b, RootTolerance tolerance,
                       int max_iterations = kDefaultMaxIterations) {
  const double fa = f(a);
  const double fb = f(b);
  return find_root(f, a, fa, b, fb, tolerance, max_iterations);
}

/// A maximizer of f on [a, b], f unimodal there, by Brent's method (R. P. Brent, "Algorithms
/// for Minimization without Derivatives", 1973, Ch. 5: parabolic interpolation safeguarded by
/// golden-section steps; Boost.Math `brent_find_minima` on −f). x is located to
/// 2^-25 (|x| + 1/4), about 3e-8 relative: half the mantissa, Boost's limit and the best any
/// comparison of f values can do at a smooth extremum, where f(x) changes by (Δx)² only; f(x)
/// is then exact to about 1e-15 relative. Not converged when max_iterations evaluations do
/// not meet that tolerance, or f returns inf or NaN. Throws std::invalid_argument for
/// max_iterations < 1.
template <typename F>
SearchResult find_maximum(F&& f, double a, double b, int max_iterations = kDefaultMaxIterations) {
  detail::check_max_iterations(max_iterations);
  if (a > b) std::swap(a, b);
  if (!std::isfinite(a))
    return {a, std::numeric_limits<double>::quiet_NaN(), 0, SearchStatus::kNonFinite};
  if (!std::isfinite(b))
    return {b, std::numeric_limits<double>::quiet_NaN(), 0, SearchStatus::kNonFinite};
  int evaluations = 0;
  auto minus_f = [&](double x) {
    const double v = f(x);
    ++evaluations;
    if (!std::isfinite(v)) throw detail::NonFiniteValue{x, v};
    return -v;
  };
  auto iterations = static_cast<std::uintmax_t>(max_iterations);
  std::pair<double, double> best;
  try {
    best = boost::math::tools::brent_find_minima(
        minus_f, a, b, std::numeric_limits<double>::digits / 2, iterations);
  } catch (const detail::NonFiniteValue& e) {
    return {e.x, e.f, std::max(evaluations - 1, 0), SearchStatus::kNonFinite};
  }
  SearchResult r{best.first, -best.second, static_cast<int>(iterations), SearchStatus::kConverged};
  // Boost leaves its loop without a last convergence test when the count runs out.
  if (r.iterations >= max_iterations) r.status = SearchStatus::kMaxIterations;
  return r;
}

}  // namespace hevctl::core
