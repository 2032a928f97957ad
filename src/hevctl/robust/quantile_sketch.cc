// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/quantile_sketch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hevctl::robust {

namespace {
constexpr double kZero = 1e-300;  // |x| below: the zero bucket
}  // namespace

QuantileSketch::QuantileSketch(double alpha) : alpha_(alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("quantile sketch: relative accuracy " + std::to_string(alpha) +
                                " outside (0, 1)");
  }
  gamma_ = (1.0 + alpha) / (1.0 - alpha);
  log_gamma_ = std::log(gamma_);
}

void QuantileSketch::add(double x) {
  if (!std::isfinite(x)) {
    ++non_finite_;
    return;
  }
  if (count_ == 0) {
    min_ = x;
    max_ = x;
  } else {
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
  ++count_;
  sum_ += x;
  const double a = std::abs(x);
  if (a < kZero) {
    ++zeros_;
    return;
  }
  const int index = static_cast<int>(std::ceil(std::log(a) / log_gamma_));
  ++(x > 0.0 ? positive_ : negative_)[index];
}

void QuantileSketch::merge(const QuantileSketch& other) {
  if (other.alpha_ != alpha_) {
    throw std::invalid_argument("quantile sketch: cannot merge relative accuracy " +
                                std::to_string(other.alpha_) + " into " + std::to_string(alpha_));
  }
  if (other.count_ > 0) {
    min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
    max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  }
  count_ += other.count_;
  non_finite_ += other.non_finite_;
  sum_ += other.sum_;
  zeros_ += other.zeros_;
  for (const auto& [i, n] : other.positive_) positive_[i] += n;
  for (const auto& [i, n] : other.negative_) negative_[i] += n;
}

double QuantileSketch::min() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN() : min_;
}
double QuantileSketch::max() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN() : max_;
}
double QuantileSketch::mean() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN()
                     : sum_ / static_cast<double>(count_);
}

double QuantileSketch::quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("quantile sketch: q = " + std::to_string(q) + " outside [0, 1]");
  }
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto rank = static_cast<std::uint64_t>(std::floor(q * static_cast<double>(count_ - 1)));
  if (rank == 0) return min_;  // the extremes are kept exactly
  if (rank == count_ - 1) return max_;
  const auto value = [&](int index) { return 2.0 * std::exp(index * log_gamma_) / (gamma_ + 1.0); };
  // Ascending order: negative buckets from the largest |x| down, the zeros, positive up; the
  // estimate is clamped to [min, max], which only brings it closer.
  std::uint64_t seen = 0;
  const auto clamp = [&](double x) { return std::clamp(x, min_, max_); };
  for (auto it = negative_.rbegin(); it != negative_.rend(); ++it) {
    seen += it->second;
    if (seen > rank) return clamp(-value(it->first));
  }
  seen += zeros_;
  if (seen > rank) return clamp(0.0);
  for (const auto& [index, n] : positive_) {
    seen += n;
    if (seen > rank) return clamp(value(index));
  }
  return max_;
}

Statistics QuantileSketch::statistics() const {
  Statistics s;
  s.count = static_cast<std::size_t>(count_);
  s.non_finite = static_cast<std::size_t>(non_finite_);
  s.min = min();
  s.max = max();
  s.mean = mean();
  s.median = quantile(0.5);
  s.p05 = quantile(0.05);
  s.p95 = quantile(0.95);
  return s;
}

}  // namespace hevctl::robust
