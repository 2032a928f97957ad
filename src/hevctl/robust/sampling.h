// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/robust/parallel.h"
#include "hevctl/robust/parameter_box.h"

namespace hevctl::robust {

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014; the constants of Vigna's reference implementation, prng.di.unimi.it): a 64-bit
/// generator whose whole state is one word, so a stream can be derived from (seed, index) and
/// every sample of a Monte Carlo run draws from its own stream, independent of the thread that
/// evaluates it.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next();
  /// (k + 0.5) / 2^53 with k the top 53 bits of next(): uniform on (0, 1), never 0 or 1, the
  /// same on every platform (std::uniform_real_distribution is implementation-defined).
  double uniform();

 private:
  std::uint64_t state_;
};

/// The finalizer of SplitMix64 applied to x (a bijective 64-bit mix).
std::uint64_t mix64(std::uint64_t x);

/// The generator of sample `index` of a run seeded with `seed`:
/// SplitMix64(mix64(mix64(seed) + index)). Its numbers depend only on (seed, index).
SplitMix64 sample_generator(std::uint64_t seed, std::uint64_t index);

/// How points of the unit cube [0, 1)^d are drawn.
enum class SamplingScheme {
  /// ["uniform"] independent uniform coordinates from sample_generator(seed, i).
  kUniform,
  /// ["lhs"] Latin hypercube (McKay, Beckman & Conover, Technometrics 21, 1979): for each
  /// coordinate j a random permutation π_j of 0..n−1 (Fisher–Yates on
  /// sample_generator(seed ^ 0x4c4853, j)) and x_ij = (π_j(i) + u_ij)/n with u_ij from
  /// sample_generator(seed, i): exactly one sample in each of the n strata of every coordinate.
  kLatinHypercube,
  /// ["sobol"] the unscrambled Sobol' sequence (sobol_point); the seed is not used.
  kSobol,
};
inline constexpr core::NameTable<SamplingScheme, 3> kSamplingSchemeNames = {{
    {SamplingScheme::kUniform, "uniform"},
    {SamplingScheme::kLatinHypercube, "lhs"},
    {SamplingScheme::kSobol, "sobol"},
}};
std::string_view to_string(SamplingScheme scheme);
/// "uniform", "lhs", "sobol"; throws std::invalid_argument quoting the text and listing them.
SamplingScheme sampling_scheme_from_string(std::string_view text);

/// Point `index` (from 0) of the Sobol' sequence in dimension d <= kSobolMaxDimension, in the
/// Gray-code order of Antonov & Saleev (1979) that Joe & Kuo's sobol.cc and
/// scipy.stats.qmc.Sobol(scramble=False) use (point 0 is the origin), 32 bits per coordinate.
/// Direction numbers: S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
/// two-dimensional projections", SIAM J. Sci. Comput. 30, 2635–2654 (2008), file
/// new-joe-kuo-6.21201, dimensions 1–32 (dimension 1 is van der Corput). Throws
/// std::invalid_argument for d outside [1, kSobolMaxDimension] or index >= 2^32.
std::vector<double> sobol_point(std::size_t dimension, std::uint64_t index);
inline constexpr std::size_t kSobolMaxDimension = 32;

/// n points of the unit cube by `scheme` (see SamplingScheme). Throws std::invalid_argument for
/// d = 0 or n = 0 (and as sobol_point does).
std::vector<std::vector<double>> sample_unit_cube(SamplingScheme scheme, std::size_t dimension,
                                                  std::size_t n, std::uint64_t seed);

/// sample_unit_cube mapped into `box` by ParameterBox::from_unit.
std::vector<ParameterVector> sample_box(const ParameterBox& box, SamplingScheme scheme,
                                        std::size_t n, std::uint64_t seed);

/// The q-quantile (q in [0, 1]) of sorted finite values by linear interpolation between closest
/// ranks: h = (n − 1) q, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]) — numpy.percentile's default
/// ("linear"), Hyndman & Fan (1996) definition 7, R's type 7. NaN for an empty vector. Throws
/// std::invalid_argument for q outside [0, 1].
double quantile_sorted(const std::vector<double>& sorted, double q);

/// Summary of a sampled quantity over its finite values.
struct Statistics {
  std::size_t count = 0;       ///< finite values summarized
  std::size_t non_finite = 0;  ///< NaN / ±inf values left out (e.g. an infinite gain margin)
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double mean = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();  ///< quantile_sorted(·, 0.5)
  double p05 = std::numeric_limits<double>::quiet_NaN();     ///< quantile_sorted(·, 0.05)
  double p95 = std::numeric_limits<double>::quiet_NaN();     ///< quantile_sorted(·, 0.95)
};

/// Statistics of `values` (order irrelevant); all NaN when no value is finite.
Statistics summarize(const std::vector<double>& values);

/// f(points[i]) for every i, spread over `threads` workers (0 = all cores) with parallel_for:
/// slot i holds f(points[i]) whatever the thread count, so a deterministic f gives identical
/// results for any number of threads. `progress`, if set, is called after each evaluation with
/// the number done so far (from the worker threads: it must be thread-safe).
template <class R>
std::vector<R> evaluate_points(const std::vector<ParameterVector>& points, unsigned threads,
                               const std::function<R(const ParameterVector&)>& f,
                               const std::function<void(std::size_t)>& progress = {});

}  // namespace hevctl::robust

#include <atomic>

namespace hevctl::robust {

template <class R>
std::vector<R> evaluate_points(const std::vector<ParameterVector>& points, unsigned threads,
                               const std::function<R(const ParameterVector&)>& f,
                               const std::function<void(std::size_t)>& progress) {
  std::vector<R> out(points.size());
  std::atomic<std::size_t> done{0};
  parallel_for(points.size(), threads, [&](std::size_t i) {
    out[i] = f(points[i]);
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (progress) progress(d);
  });
  return out;
}

}  // namespace hevctl::robust
