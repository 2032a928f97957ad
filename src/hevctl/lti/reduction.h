// SPDX-License-Identifier: GPL-3.0-or-later
//
// Model-order reduction of SISO systems (docs/reduction.md):
// - routh_table_reduction: Krishnamurthy & Seshadri's Routh-array method, the one the paper's
//   Appendix applies to the H-infinity controller of eq (56);
// - hutton_friedland_reduction: Hutton & Friedland's Routh approximation (alpha-beta expansion);
// - balanced_truncation: square-root balanced truncation of the stable part (SLICOT AB09AD),
//   the unstable part kept (additive decomposition by SLICOT TB01KD).
#pragma once

#include <string>
#include <vector>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {

/// The Routh array of p(s) = c0 s^n + c1 s^(n-1) + ... + cn exactly as Krishnamurthy and
/// Seshadri (and the paper's Appendix) tabulate it, with no special-case substitutions:
/// rows[0] = [c0, c2, c4, ...] (s^n), rows[1] = [c1, c3, ...] (s^(n-1)) and, for the row of
/// s^m, m = n-2, ..., 0,
///
///   r_m[j] = r_(m+2)[j+1] - (r_(m+2)[0] / r_(m+1)[0]) r_(m+1)[j+1]   (missing entries are 0).
///
/// rows[i] belongs to s^(n-i) and has its natural length floor((n-i)/2) + 1, so the last entry
/// of every row of s^m with m even is c_n exactly. A negative leading coefficient is kept (no
/// normalisation). The array stops at the first zero first-column entry (the next row would
/// divide by it): then rows.size() < n + 1 and `complete` is false.
/// Throws std::invalid_argument for the zero polynomial.
struct RouthTable {
  std::vector<std::vector<double>> rows;
  bool complete = true;
  /// Power of s whose row has the zero first-column entry that stopped the array; -1 when
  /// complete.
  int zero_pivot_power = -1;
};
RouthTable routh_table(const Polynomial& p);

/// One step of the recursion above: the row below `lower` given the two rows above it
/// (`upper` two rows up, `lower` directly above), of length max(upper.size(), lower.size()) - 1
/// (at least 1). Exposed so that hand computations with rounded rows (the paper's Appendix)
/// can be replayed. Throws std::invalid_argument when lower is empty or lower[0] == 0.
std::vector<double> routh_next_row(const std::vector<double>& upper,
                                   const std::vector<double>& lower);

/// Result of routh_table_reduction.
struct RouthReduction {
  TransferFunction reduced;
  RouthTable numerator_table;
  RouthTable denominator_table;
};

/// Krishnamurthy & Seshadri's Routh-array reduction (V. Krishnamurthy, V. Seshadri, "Model
/// reduction using the Routh stability criterion", IEEE TAC 23(4):729-731, 1978), as used in
/// the paper's Appendix (ref [30]). For G = N/D, deg D = n, deg N = m <= n, order k < n:
///
///   D_k(s) = d_(k,0) s^k + d_(k-1,0) s^(k-1) + d_(k,1) s^(k-2) + d_(k-1,1) s^(k-3) + ...
///
/// interleaving the rows of s^k and s^(k-1) of the Routh array of D (row of s^k for the
/// powers k, k-2, ...; row of s^(k-1) for k-1, k-3, ...), and N_q likewise from the rows of
/// s^q and s^(q-1) of the Routh array of N with q = max(k - (n - m), 0): the reduced model
/// keeps the relative degree n - m when k >= n - m (for the paper's biproper eq 56, q = k),
/// and is the constant N(0)/D(0) otherwise. The constant terms of N_q and D_k are N(0) and
/// D(0) exactly (the last entries of the even rows), so the DC gain is kept exactly; higher
/// time moments are in general not kept (that is Hutton-Friedland's property). If D is
/// Hurwitz every first-column entry is positive and D_k is Hurwitz.
/// Throws std::invalid_argument for an improper G, k < 0 or k >= n (naming them), and when a
/// zero first-column entry stops either array above the rows needed (naming the power).
RouthReduction routh_table_reduction(const TransferFunction& g, int order);

/// Result of hutton_friedland_reduction.
struct HuttonFriedlandReduction {
  TransferFunction reduced;
  /// The high-frequency gain d = lim G(s), s -> inf, split off before the expansion.
  double feedthrough = 0.0;
  /// alpha_1..alpha_n and beta_1..beta_n of the full expansion of the strictly proper part.
  std::vector<double> alpha;
  std::vector<double> beta;
};

/// Hutton & Friedland's Routh approximation (M. F. Hutton, B. Friedland, "Routh approximations
/// for reducing order of linear, time-invariant systems", IEEE TAC 20(3):329-337, 1975).
/// G = d + G_sp with G_sp strictly proper of order n. The reciprocal Ĝ(s) = G_sp(1/s)/s has
/// denominator D̂ (D's coefficients reversed); with R_0, R_1 the even and odd parts of D̂ and
/// the Routh recursion R_(i+1) = R_(i-1) - alpha_i s R_i, alpha_i = lead R_(i-1) / lead R_i,
///
///   Ĝ = sum_i beta_i f_1 ... f_i,  f_1 = 1/(1 + alpha_1 s + f_2),  f_i = 1/(alpha_i s + f_(i+1)),
///
/// where the beta_i expand the numerator as N̂ = sum_i beta_i R_i. The k-th approximant keeps
/// alpha_1..k, beta_1..k (f_k = 1/(alpha_k s)); reversed back it gives G_k = d + G_sp,k, which
/// matches the first k power-series coefficients of G at s = 0 (DC gain and the first k-1 time
/// moments) and is stable when G is (all alpha_i > 0). Order 0 is the static gain G(0).
/// Needs D(0) != 0. Throws std::invalid_argument for an improper G, k < 0, k >= n, D(0) = 0 or
/// a zero alpha/beta pivot (naming it).
HuttonFriedlandReduction hutton_friedland_reduction(const TransferFunction& g, int order);

/// Result of balanced_truncation.
struct BalancedTruncation {
  StateSpace reduced;
  TransferFunction reduced_tf;
  /// Hankel singular values of the stable part, decreasing (SLICOT AB09AD's HSV).
  std::vector<double> hankel_singular_values;
  /// States of the unstable part (Re λ >= 0 up to a relative 1e-10), kept unchanged.
  int unstable_states = 0;
  /// Order of the reduced stable part: requested order - unstable_states, or less when the
  /// stable part's minimal order is smaller (AB09AD's IWARN = 1; then `message` says so).
  int stable_order = 0;
  /// 2 * (sum of the discarded Hankel singular values): ||G - G_r||∞ is at most this
  /// (Glover 1984; Enns 1984) and at least the largest discarded one.
  double error_bound = 0.0;
  std::string message;
};

/// Square-root balanced truncation (SLICOT AB09AD, JOB = 'B', with TB01ID scaling; Tombs &
/// Postlethwaite 1987) of a SISO or MIMO system to `order` states. An unstable part is
/// split off first by an additive spectral decomposition (SLICOT TB01KD: ordered real Schur
/// form and a Sylvester equation) and kept: G = G_s + G_u, G_r = G_s,r + G_u, so that the
/// error bound applies to G_s alone. D is kept; order 0 of a stable G is D itself.
/// Throws std::invalid_argument for order < 0, order >= nstates or order < unstable_states,
/// and slicot::SlicotError when a SLICOT routine fails.
BalancedTruncation balanced_truncation(const StateSpace& sys, int order);
/// Of ss(g). The result's reduced_tf is tf(reduced).
BalancedTruncation balanced_truncation(const TransferFunction& g, int order);
/// MATLAB/python-control name.
inline BalancedTruncation balred(const StateSpace& sys, int order) {
  return balanced_truncation(sys, order);
}

/// A balanced realization of the same system (Moore 1981; square-root method of Laub, Heath,
/// Paige & Ward, IEEE TAC 32(2), 1987, by SLICOT AB09AD with JOB = 'B' and the full order):
/// for a stable G the controllability and observability gramians of the result are equal and
/// diagonal, diag(σ_1 ≥ ... ≥ σ_n), the Hankel singular values. An unstable part is split off
/// first by the additive decomposition of balanced_truncation (SLICOT TB01KD) and kept in its
/// real Schur form: A = diag(A_s balanced, A_u). States whose Hankel singular value is below
/// AB09AD's default tolerance n ε σ_1 (numerically uncontrollable or unobservable) are
/// dropped, so the result can have fewer states than sys. D is kept. Throws
/// slicot::SlicotError when a SLICOT routine fails.
StateSpace balanced_realization(const StateSpace& sys);

/// Hankel singular values of a stable system, decreasing (SLICOT AB09AD). Throws
/// std::invalid_argument for an unstable system.
std::vector<double> hankel_singular_values(const StateSpace& sys);

/// The first `count` coefficients c_0, c_1, ... of G(s) = sum c_i s^i about s = 0, by power-
/// series division (c_i = (-1)^i M_i / i!, M_i = ∫ t^i g(t) dt the i-th time moment of the
/// impulse response; c_0 is the DC gain). Throws std::invalid_argument when D(0) = 0 or
/// count < 0.
std::vector<double> power_series_at_zero(const TransferFunction& g, int count);

}  // namespace hevctl::lti
