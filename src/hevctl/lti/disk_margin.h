// SPDX-License-Identifier: GPL-3.0-or-later
//
// Disk margins of a SISO loop (P. Seiler, A. Packard, P. Gahinet, "An introduction to disk
// margins", IEEE Control Systems Magazine 40(5):78-95, 2020), MATLAB's diskmargin.
#pragma once

#include <limits>
#include <string>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {

/// The disk margin of a loop L in unity negative feedback for the skew σ.
///
/// The loop is perturbed to L f with f in the disk D(α, σ) = {(1 + (1-σ)/2 δ) / (1 - (1+σ)/2 δ)
/// : |δ| ≤ α}, which contains f = 1 and is symmetric about the real axis. σ = 0 gives the
/// balanced disk (gain increase and decrease treated alike), σ = 1 the perturbations
/// f = 1/(1 - δ) (alpha = 1/‖S‖∞ = min |1 + L|, the distance of the Nyquist curve to -1),
/// σ = -1 the perturbations f = 1 + δ (alpha = 1/‖T‖∞). The largest α for which the loop stays
/// stable is (Seiler et al. 2020, eq (11) and the sidebar "Derivation of the disk margin")
///
///   α_max = 1 / ‖S + (σ - 1)/2‖∞,   S = 1/(1 + L).
struct DiskMargin {
  /// α_max; 0 when the nominal closed loop is not stable.
  double alpha = 0.0;
  /// Where the peak of |S + (σ-1)/2| is attained (rad/s): the frequency of the destabilizing
  /// perturbation; +inf for a peak at ω → ∞, NaN when the closed loop is not stable.
  double frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  /// The disk's real interval [γ_min, γ_max] = [(2 - α(1-σ))/(2 + α(1+σ)),
  /// (2 + α(1-σ))/(2 - α(1+σ))]: simultaneous gain and phase variations inside the disk are
  /// tolerated, so in particular pure gains in (γ_min, γ_max). gain_max = +inf when
  /// 2 - α(1+σ) ≤ 0 (the disk is then a half-plane or the outside of a circle); |2 - α(1+σ)|
  /// ≤ 2e-9 (the relative accuracy of α) counts as 0.
  double gain_min = 1.0;
  double gain_max = 1.0;
  /// The disk-based phase margin φ_m (degrees): the largest |φ| with e^{jφ} in the disk,
  /// where the disk boundary meets the unit circle,
  ///   cos φ_m = (1 + γ_min γ_max) / (γ_min + γ_max)   (γ_max taken from the formula above
  /// even when it is negative or infinite; the limit γ_max → ∞ gives cos φ_m = γ_min),
  /// clamped to [0°, 180°]. For σ = 0 this is 2 atan(α/2).
  double phase_margin_deg = 0.0;
  /// σ as given.
  double skew = 0.0;
  /// False when the nominal closed loop (1 + L)^-1 has a pole with Re ≥ 0: then alpha = 0,
  /// gain_min = gain_max = 1, phase_margin_deg = 0, frequency NaN and `message` says so.
  bool closed_loop_stable = true;
  std::string message;
};

/// Of a SISO loop given as a state-space system (use series(ss(C), ss(P)) rather than the
/// product polynomials for high-order loops). The norm is lti::hinf_norm (SLICOT AB13DD) of
/// the realization feedback(1, L) + (σ - 1)/2. Throws std::invalid_argument for a MIMO loop,
/// a skew that is not finite (quoting it), or an ill-posed loop (1 + D = 0).
DiskMargin disk_margin(const StateSpace& loop, double sigma = 0.0);
/// Of ss(L). Throws std::invalid_argument for an improper L, as above otherwise.
DiskMargin disk_margin(const TransferFunction& loop, double sigma = 0.0);

/// MATLAB's name.
inline DiskMargin diskmargin(const TransferFunction& loop, double sigma = 0.0) {
  return disk_margin(loop, sigma);
}

}  // namespace hevctl::lti
