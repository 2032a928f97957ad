// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The data of Figs 13–16: step responses and Bode plots of the closed/open loop over random
// samples of Table 1's box (the paper draws 20), for a controller (the P controller 1e-4 in
// Figs 13–14, the H-inf controller of eq 56 in Figs 15–16). The samples are those of
// lti_monte_carlo with the same seed (table1_box, sample_box uniform), so the curves belong to
// the statistics `hevctl montecarlo` reports.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "hevctl/lti/transfer_function.h"

namespace hevctl::study {

struct UncertainLoopCurves {
  Eigen::VectorXd t;      ///< s, common step-response grid
  Eigen::VectorXd omega;  ///< rad/s, common frequency grid
  /// Per sample: the plant (eq 16 × eq 27 at the sampled parameters), the closed-loop unit-step
  /// response y(t) of C P / (1 + C P), and |L(jω)| in dB and ∠L(jω) in degrees (unwrapped).
  std::vector<lti::TransferFunction> plants;
  std::vector<Eigen::VectorXd> step;
  std::vector<Eigen::VectorXd> magnitude_db;
  std::vector<Eigen::VectorXd> phase_deg;
};

/// `samples` uniform samples (seed as `hevctl montecarlo --seed`) on `t` and `omega`. Throws
/// std::invalid_argument for samples = 0, an empty grid or a non-increasing t.
UncertainLoopCurves uncertain_loop_curves(const lti::TransferFunction& controller,
                                          std::size_t samples, std::uint64_t seed,
                                          const Eigen::VectorXd& t, const Eigen::VectorXd& omega);

}  // namespace hevctl::study
