// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/disk_margin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/lti/norms.h"

namespace hevctl::lti {
namespace {

// AB13DD's relative tolerance, and the relative accuracy assumed of α.
constexpr double kNormTolerance = 1e-10;
constexpr double kNormAccuracy = 1e-9;

}  // namespace

DiskMargin disk_margin(const StateSpace& loop, double sigma) {
  if (!std::isfinite(sigma)) {
    throw std::invalid_argument("disk_margin: the skew " + core::format_value(sigma) +
                                " must be a finite number");
  }
  if (loop.ninputs() != 1 || loop.noutputs() != 1) {
    throw std::invalid_argument("disk_margin: a SISO loop is needed, got " +
                                std::to_string(loop.noutputs()) + " outputs and " +
                                std::to_string(loop.ninputs()) + " inputs");
  }
  if (1.0 + loop.d()(0, 0) == 0.0) {
    throw std::invalid_argument("disk_margin: the loop is ill-posed (1 + L(inf) = 0, L(inf) = " +
                                core::format_value(loop.d()(0, 0)) + ")");
  }
  DiskMargin r;
  r.skew = sigma;
  const StateSpace identity(Eigen::MatrixXd::Identity(1, 1));
  const StateSpace s = feedback(identity, loop);
  if (!s.is_stable()) {
    r.closed_loop_stable = false;
    r.message = "the nominal closed loop 1/(1 + L) is not stable: no disk margin (alpha = 0)";
    return r;
  }
  const StateSpace shifted(s.a(), s.b(), s.c(),
                           s.d() + Eigen::MatrixXd::Constant(1, 1, (sigma - 1.0) / 2.0));
  const HinfNorm norm = hinf_norm(shifted, kNormTolerance);
  if (!norm.ok) throw std::domain_error("disk_margin: " + norm.message);
  const double inf = std::numeric_limits<double>::infinity();
  r.alpha = norm.value > 0.0 ? 1.0 / norm.value : inf;
  r.frequency_rad_s = norm.peak_frequency;
  const double a = r.alpha;
  if (std::isinf(a)) {  // S + (σ-1)/2 = 0 identically: any perturbation in the family is safe
    r.gain_min = sigma > -1.0 && sigma < 1.0 ? -(1.0 - sigma) / (1.0 + sigma) : -inf;
    r.gain_max = inf;
    r.phase_margin_deg = 180.0;
    return r;
  }
  r.gain_min = (2.0 - a * (1.0 - sigma)) / (2.0 + a * (1.0 + sigma));
  // 2 - α(1+σ) within the norm's relative accuracy of 0 counts as 0 (e.g. L = 1/s, σ = 0:
  // α = 2 exactly, computed as 2(1 - ε)).
  const double den_raw = 2.0 - a * (1.0 + sigma);
  const double den = std::abs(den_raw) <= kNormAccuracy * 2.0 ? 0.0 : den_raw;
  const double raw_max = den != 0.0 ? (2.0 + a * (1.0 - sigma)) / den : inf;
  r.gain_max = den > 0.0 ? raw_max : inf;
  const double cos_phi =
      std::isinf(raw_max) ? r.gain_min : (1.0 + r.gain_min * raw_max) / (r.gain_min + raw_max);
  r.phase_margin_deg = std::acos(std::clamp(cos_phi, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  return r;
}

DiskMargin disk_margin(const TransferFunction& loop, double sigma) {
  if (!loop.is_proper()) {
    throw std::invalid_argument("disk_margin: the loop " + loop.to_string() + " is improper");
  }
  return disk_margin(ss(loop), sigma);
}

}  // namespace hevctl::lti
