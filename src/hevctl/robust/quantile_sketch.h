// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>

#include "hevctl/robust/sampling.h"

namespace hevctl::robust {

/// A mergeable quantile sketch with relative accuracy α: DDSketch (C. Masson, J. E. Rim and
/// H. K. Lee, "DDSketch: a fast and fully-mergeable quantile sketch with relative-error
/// guarantees", PVLDB 12(12), 2019). A value x ≠ 0 falls in the bucket i = ⌈log_γ |x|⌉ of its
/// sign, γ = (1 + α)/(1 − α), represented by ±2γ^i/(γ + 1), which is within α|x| of x;
/// |x| < 1e-300 counts as 0. Buckets only count, so two sketches of the same α merge exactly
/// (the merge of the sketches of two sets is the sketch of their union) and the memory is the
/// number of occupied buckets, about log_γ(max/min) per sign — 7,000 for α = 0.001 over 10^±3,
/// whatever the number of values. count, min, max and the mean are exact.
///
/// The guarantee (tested): quantile(q) is within relative error α of x_(r), the order
/// statistic of rank r = ⌊q (n − 1)⌋ (0-based) of the values added, for every q in [0, 1].
class QuantileSketch {
 public:
  /// Throws std::invalid_argument unless 0 < α < 1.
  explicit QuantileSketch(double alpha = 1e-3);

  /// Adds a finite value; a non-finite one is only counted (non_finite()).
  void add(double x);
  /// Adds every value of `other`; throws std::invalid_argument for another α.
  void merge(const QuantileSketch& other);

  double alpha() const { return alpha_; }
  std::uint64_t count() const { return count_; }  ///< finite values
  std::uint64_t non_finite() const { return non_finite_; }
  double min() const;   ///< NaN when empty
  double max() const;   ///< NaN when empty
  double mean() const;  ///< NaN when empty
  /// The estimate of x_(⌊q (n − 1)⌋); NaN when empty. Throws std::invalid_argument for q
  /// outside [0, 1].
  double quantile(double q) const;
  /// Occupied buckets (the memory).
  std::size_t buckets() const { return positive_.size() + negative_.size() + (zeros_ > 0); }

  /// Statistics with min, max, mean and counts exact and the median, p05 and p95 from
  /// quantile() (order statistics, within α; summarize() interpolates between them instead).
  Statistics statistics() const;

 private:
  double alpha_;
  double gamma_;
  double log_gamma_;
  std::map<int, std::uint64_t> positive_;
  std::map<int, std::uint64_t> negative_;  // by the bucket index of |x|
  std::uint64_t zeros_ = 0;
  std::uint64_t count_ = 0;
  std::uint64_t non_finite_ = 0;
  double min_ = 0.0;
  double max_ = 0.0;
  double sum_ = 0.0;
};

}  // namespace hevctl::robust
