// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Random123/philox.h>

namespace hevctl::robust {

std::array<std::uint64_t, 4> philox_block(const std::array<std::uint64_t, 4>& counter,
                                          const std::array<std::uint64_t, 2>& key) {
  const r123::Philox4x64 philox;  // 10 rounds
  const r123::Philox4x64::ctr_type c = {{counter[0], counter[1], counter[2], counter[3]}};
  const r123::Philox4x64::key_type k = {{key[0], key[1]}};
  const r123::Philox4x64::ctr_type out = philox(c, k);
  return {out[0], out[1], out[2], out[3]};
}

SampleStream::SampleStream(std::uint64_t seed, std::uint64_t index, std::uint64_t stream)
    : key_{seed, stream}, index_(index) {}

std::uint64_t SampleStream::next() {
  if (used_ == 4) {
    words_ = philox_block({index_, block_++, 0, 0}, key_);
    used_ = 0;
  }
  return words_[static_cast<std::size_t>(used_++)];
}

double SampleStream::uniform() {
  const std::uint64_t bits = next() >> 11;  // top 53 bits
  return (static_cast<double>(bits) + 0.5) / 9007199254740992.0;
}

SampleStream sample_generator(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return {seed, index, stream};
}

std::uint64_t keyed_permutation(std::uint64_t i, std::uint64_t n, std::uint64_t seed,
                                std::uint64_t stream, std::uint64_t tag) {
  if (i >= n) {
    throw std::invalid_argument("keyed_permutation: index " + std::to_string(i) + " outside [0, " +
                                std::to_string(n) + ")");
  }
  if (n == 1) return 0;
  unsigned bits = 0;  // of n − 1
  for (std::uint64_t m = n - 1; m != 0; m >>= 1) ++bits;
  const unsigned half = (bits + 1) / 2;  // w: the domain is 2^(2w) >= n
  const std::uint64_t mask = (std::uint64_t{1} << half) - 1;
  const std::array<std::uint64_t, 2> key{seed, stream};
  std::uint64_t x = i;
  do {  // cycle walking: every x of [0, n) is reached again within the network's cycle
    std::uint64_t left = x >> half;
    std::uint64_t right = x & mask;
    for (std::uint64_t round = 0; round < 6; ++round) {
      const std::uint64_t f = philox_block({right, round, tag, 0}, key)[0] & mask;
      const std::uint64_t next = left ^ f;
      left = right;
      right = next;
    }
    x = (left << half) | right;
  } while (x >= n);
  return x;
}

std::string_view to_string(SamplingScheme scheme) {
  return core::name_of(kSamplingSchemeNames, scheme);
}

SamplingScheme sampling_scheme_from_string(std::string_view text) {
  return core::parse_name(kSamplingSchemeNames, text, "sampling scheme");
}

namespace {

// new-joe-kuo-6.21201, dimensions 2..32: s, a, m_1..m_s (Joe & Kuo 2008).
struct DirectionRow {
  unsigned s;
  unsigned a;
  std::array<std::uint32_t, 7> m;
};
constexpr std::array<DirectionRow, kSobolMaxDimension - 1> kJoeKuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
}};

constexpr unsigned kBits = 32;
using Directions = std::array<std::uint32_t, kBits>;  // V_1..V_32 scaled by 2^32

// The direction numbers of every dimension, computed once (Bratley & Fox 1988, Algorithm 659
// recurrence, as in Joe & Kuo's sobol.cc).
const std::array<Directions, kSobolMaxDimension>& sobol_directions() {
  static const std::array<Directions, kSobolMaxDimension> kTable = [] {
    std::array<Directions, kSobolMaxDimension> t{};
    for (unsigned k = 0; k < kBits; ++k) t[0][k] = std::uint32_t{1} << (kBits - 1 - k);
    for (std::size_t j = 1; j < kSobolMaxDimension; ++j) {
      const DirectionRow& row = kJoeKuo[j - 1];
      Directions& v = t[j];
      for (unsigned k = 0; k < row.s; ++k) v[k] = row.m[k] << (kBits - 1 - k);
      for (unsigned k = row.s; k < kBits; ++k) {
        std::uint32_t x = v[k - row.s] ^ (v[k - row.s] >> row.s);
        for (unsigned l = 1; l < row.s; ++l) {
          if (((row.a >> (row.s - 1 - l)) & 1U) != 0) x ^= v[k - l];
        }
        v[k] = x;
      }
    }
    return t;
  }();
  return kTable;
}

}  // namespace

std::vector<double> sobol_point(std::size_t dimension, std::uint64_t index) {
  if (dimension == 0 || dimension > kSobolMaxDimension) {
    throw std::invalid_argument("sobol_point: dimension " + std::to_string(dimension) +
                                " outside [1, " + std::to_string(kSobolMaxDimension) + "]");
  }
  if (index >= (std::uint64_t{1} << kBits)) {
    throw std::invalid_argument("sobol_point: index " + std::to_string(index) +
                                " is beyond the 2^32 points of a 32-bit sequence");
  }
  const auto& table = sobol_directions();
  const std::uint64_t gray = index ^ (index >> 1);
  std::vector<double> x(dimension);
  for (std::size_t j = 0; j < dimension; ++j) {
    std::uint32_t bits = 0;
    for (unsigned k = 0; k < kBits; ++k) {
      if (((gray >> k) & 1U) != 0) bits ^= table[j][k];
    }
    x[j] = static_cast<double>(bits) / 4294967296.0;
  }
  return x;
}

std::vector<double> sample_point(SamplingScheme scheme, std::size_t dimension, std::size_t n,
                                 std::uint64_t seed, std::uint64_t index) {
  if (dimension == 0) throw std::invalid_argument("sample_unit_cube: dimension 0");
  if (n == 0) throw std::invalid_argument("sample_unit_cube: 0 samples requested");
  if (index >= n) {
    throw std::invalid_argument("sample_point: index " + std::to_string(index) + " of " +
                                std::to_string(n) + " points");
  }
  std::vector<double> x(dimension);
  switch (scheme) {
    case SamplingScheme::kUniform: {
      SampleStream g = sample_generator(seed, index);
      for (double& u : x) u = g.uniform();
      break;
    }
    case SamplingScheme::kLatinHypercube: {
      SampleStream g = sample_generator(seed, index);
      const double nn = static_cast<double>(n);
      for (std::size_t j = 0; j < dimension; ++j) {
        const std::uint64_t stratum = keyed_permutation(index, n, seed, kLatinHypercubeStream, j);
        x[j] = (static_cast<double>(stratum) + g.uniform()) / nn;
      }
      break;
    }
    case SamplingScheme::kSobol:
      x = sobol_point(dimension, index);
      break;
  }
  return x;
}

std::vector<std::vector<double>> sample_unit_cube(SamplingScheme scheme, std::size_t dimension,
                                                  std::size_t n, std::uint64_t seed) {
  if (dimension == 0) throw std::invalid_argument("sample_unit_cube: dimension 0");
  if (n == 0) throw std::invalid_argument("sample_unit_cube: 0 samples requested");
  std::vector<std::vector<double>> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = sample_point(scheme, dimension, n, seed, i);
  return points;
}

std::vector<ParameterVector> sample_box(const ParameterBox& box, SamplingScheme scheme,
                                        std::size_t n, std::uint64_t seed) {
  std::vector<std::vector<double>> u = sample_unit_cube(scheme, box.dimension(), n, seed);
  std::vector<ParameterVector> x;
  x.reserve(n);
  for (const auto& point : u) x.push_back(box.from_unit(point));
  return x;
}

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    std::ostringstream msg;
    msg << "quantile_sorted: q = " << q << " outside [0, 1]";
    throw std::invalid_argument(msg.str());
  }
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const double lo = std::floor(h);
  const auto k = static_cast<std::size_t>(lo);
  if (k + 1 >= sorted.size()) return sorted.back();
  return sorted[k] + (h - lo) * (sorted[k + 1] - sorted[k]);
}

Statistics summarize(const std::vector<double>& values) {
  Statistics s;
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) {
      finite.push_back(v);
    } else {
      ++s.non_finite;
    }
  }
  s.count = finite.size();
  if (finite.empty()) return s;
  std::sort(finite.begin(), finite.end());
  s.min = finite.front();
  s.max = finite.back();
  double sum = 0.0;
  for (double v : finite) sum += v;
  s.mean = sum / static_cast<double>(finite.size());
  s.median = quantile_sorted(finite, 0.5);
  s.p05 = quantile_sorted(finite, 0.05);
  s.p95 = quantile_sorted(finite, 0.95);
  return s;
}

}  // namespace hevctl::robust
