// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "hevctl/lti/state_space.h"

namespace hevctl::lti {

/// Result of an H∞-norm computation.
struct HinfNorm {
  /// ||G||∞ = sup_ω σ_max(G(jω)); +inf for an unstable G or a pole on the jω axis.
  double value = 0.0;
  /// Frequency (rad/s) where the peak is attained; +inf when the peak is at ω → ∞, 0 for a
  /// static gain, NaN for an unstable system (then `message` says so, with ok = true).
  double peak_frequency = 0.0;
  /// False when SLICOT reported a failure, or the refinement of the grid peak did not
  /// converge (value and peak_frequency are then NaN); message then says why.
  bool ok = true;
  std::string message;
};

/// L∞/H∞ norm by the Bruinsma–Steinbuch / Boyd–Balakrishnan level-set algorithm
/// (SLICOT AB13DD, relative tolerance tol). The system's own stability is checked
/// first: an unstable system has infinite H∞ norm (value = +inf, ok = true).
/// AB13DD is started from the peak of an independent dense log-frequency grid (200 points
/// per decade over the pole range ± 2 decades, refined by Brent's method, Boost.Math's
/// brent_find_minima, to about 3e-8 relative in ω), and the larger of
/// the two values is returned: both are attained values of σ_max, so the result is a lower
/// bound that is exact unless both miss the peak. This guards against AB13DD stopping on a
/// local maximum for poorly scaled realizations (observed with SLICOT 5.0).
HinfNorm hinf_norm(const StateSpace& sys, double tol = 1e-10);
HinfNorm hinf_norm(const TransferFunction& sys, double tol = 1e-10);

/// ‖sys‖∞ < γ for a stable sys, by the bounded-real lemma (Boyd, Balakrishnan & Kabamba,
/// Math. Control Signals Systems 2, 1989): with R = γ²I − DᵀD > 0, the norm is below γ iff the
/// Hamiltonian
///   H = [A + B R⁻¹ DᵀC,  B R⁻¹ Bᵀ;  −Cᵀ(I + D R⁻¹ Dᵀ)C,  −(A + B R⁻¹ DᵀC)ᵀ]
/// has no eigenvalue on the imaginary axis (|Re λ| ≤ 1e-8 (1 + |λ|) counts as on it). One
/// 2n×2n eigenvalue problem: the cheap test inside a γ-iteration. False for an unstable sys
/// or σ_max(D) ≥ γ. Throws std::invalid_argument for γ ≤ 0.
bool hinf_norm_below(const StateSpace& sys, double gamma);
/// hinf_norm_below() for a system the caller knows to be stable (its A is not checked again).
bool hinf_norm_below_stable(const StateSpace& sys, double gamma);

}  // namespace hevctl::lti
