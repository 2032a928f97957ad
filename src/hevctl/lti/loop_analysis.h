// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <vector>

#include "hevctl/lti/disk_margin.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/norms.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {

/// Everything `hevctl analyze` reports about a plant P under a controller C in unity
/// negative feedback: L = C P, S = 1/(1+L), T = L/(1+L).
struct LoopAnalysis {
  TransferFunction plant;
  TransferFunction controller;
  TransferFunction loop;         ///< L = C P (no cancellation)
  TransferFunction closed_loop;  ///< T = L / (1 + L), reference to output
  std::vector<std::complex<double>> plant_poles;
  double plant_dcgain = 0.0;
  std::vector<std::complex<double>> closed_loop_poles;  ///< roots of den(L) + num(L)
  bool stable = false;
  StabilityMargins margins;
  StepInfo step;  ///< of T
  HinfNorm hinf_s;
  HinfNorm hinf_t;
  /// Disk margin of L for the requested skew (disk_margin.h), from the interconnection of the
  /// controller's and the plant's realizations; alpha = 0 with a status for an unstable loop.
  DiskMargin disk_margin;
  /// Largest K with K·P stable for every gain in (0, K): the paper's "root locus" gain.
  /// Depends on the plant only.
  double max_stable_gain = 0.0;
  /// Largest k with k·C·P stable for every k in (0, k): the loop's gain-margin range.
  double max_gain_multiplier = 0.0;
};

/// `skew` is the σ of the disk margin (0: the balanced disk). Throws std::invalid_argument when
/// P or C is improper, L is improper, or the skew is not finite.
LoopAnalysis analyze_loop(const TransferFunction& plant, const TransferFunction& controller,
                          double skew = 0.0);

}  // namespace hevctl::lti
