// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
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

/// One block of Random123's Philox4x64-10 (J. K. Salmon, M. A. Moraes, R. O. Dror and
/// D. E. Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC '11; Debian's
/// librandom123-dev): four 64-bit words that depend only on the counter and the key.
std::array<std::uint64_t, 4> philox_block(const std::array<std::uint64_t, 4>& counter,
                                          const std::array<std::uint64_t, 2>& key);

/// The random numbers of one sample: the words of Philox4x64-10 blocks with the key
/// (seed, stream) and the counters (index, 0, 0, 0), (index, 1, 0, 0), ..., four words a block,
/// in order. A counter-based generator: sample `index` draws the same numbers whatever thread,
/// shard or machine computes it, and no sample's stream overlaps another's.
class SampleStream {
 public:
  SampleStream(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0);
  std::uint64_t next();
  /// (k + 0.5) / 2^53 with k the top 53 bits of next(): uniform on (0, 1), never 0 or 1, the
  /// same on every platform (std::uniform_real_distribution is implementation-defined).
  double uniform();

 private:
  std::array<std::uint64_t, 2> key_;
  std::uint64_t index_;
  std::uint64_t block_ = 0;
  std::array<std::uint64_t, 4> words_{};
  int used_ = 4;  // words of words_ already returned
};

/// The streams of a Monte Carlo run: the parameters' uniform draws, the Latin hypercube's
/// permutations and the random grades, each keyed (seed, stream).
inline constexpr std::uint64_t kParameterStream = 0;
inline constexpr std::uint64_t kLatinHypercubeStream = 0x4c4853;  // "LHS"
inline constexpr std::uint64_t kGradeStream = 0x67726164;         // "grad"

/// The generator of sample `index` of a run seeded with `seed`: SampleStream(seed, index,
/// stream). Its numbers depend only on (seed, index, stream).
SampleStream sample_generator(std::uint64_t seed, std::uint64_t index,
                              std::uint64_t stream = kParameterStream);

/// π(i) for a pseudo-random permutation π of 0..n−1 keyed by (seed, stream, tag), in O(1)
/// memory: a balanced Feistel network of 6 rounds (Luby & Rackoff, SIAM J. Comput. 17, 1988)
/// on the smallest domain of 2^(2w) >= n points, each round function a Philox block of (the
/// half, the round, tag), and cycle walking (Black & Rogaway, CT-RSA 2002) back into [0, n):
/// fewer than 4 network evaluations on average. A bijection of [0, n) for every key; throws
/// std::invalid_argument for i >= n.
std::uint64_t keyed_permutation(std::uint64_t i, std::uint64_t n, std::uint64_t seed,
                                std::uint64_t stream, std::uint64_t tag);

/// How points of the unit cube [0, 1)^d are drawn.
enum class SamplingScheme {
  /// ["uniform"] independent uniform coordinates from sample_generator(seed, i).
  kUniform,
  /// ["lhs"] Latin hypercube (McKay, Beckman & Conover, Technometrics 21, 1979): for each
  /// coordinate j a permutation π_j of 0..n−1 (keyed_permutation(·, n, seed,
  /// kLatinHypercubeStream, j)) and x_ij = (π_j(i) + u_ij)/n with u_ij from
  /// sample_generator(seed, i): exactly one sample in each of the n strata of every coordinate;
  /// any point i is computed alone, in O(d) memory.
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

/// Point `index` of the n-point design of `scheme` in the unit cube of dimension d, computed
/// alone (a shard computes only its points). Throws std::invalid_argument for d = 0, n = 0,
/// index >= n (and as sobol_point does).
std::vector<double> sample_point(SamplingScheme scheme, std::size_t dimension, std::size_t n,
                                 std::uint64_t seed, std::uint64_t index);

/// n points of the unit cube by `scheme` (see SamplingScheme): sample_point for index 0..n−1.
/// Throws std::invalid_argument for d = 0 or n = 0 (and as sobol_point does).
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
