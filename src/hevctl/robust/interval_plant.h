// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/polynomial.h"
#include "hevctl/robust/interval_polynomial.h"

namespace hevctl::robust {

/// An interval plant G(s) = N(s)/D(s): N and D interval polynomials whose coefficients all vary
/// independently (e.g. the paper's eq 61). Throws std::invalid_argument when deg N > deg D.
struct IntervalPlant {
  IntervalPlant(IntervalPolynomial numerator, IntervalPolynomial denominator);
  IntervalPolynomial num;
  IntervalPolynomial den;
};

/// The characteristic interval polynomial D(s) + K N(s) of the unity-feedback loop with the
/// proportional controller C = K (eq 62): coefficient i ranges over [α_i^D + min(Kα_i^N, Kβ_i^N),
/// β_i^D + max(Kα_i^N, Kβ_i^N)], exact because the coefficients are independent. Throws
/// std::invalid_argument for a non-finite K or when the leading interval then contains 0.
IntervalPolynomial closed_loop_interval(const IntervalPlant& g, double gain);

/// The largest proportional gain K* such that D + K N is robustly Hurwitz for every K ∈ (0, K*).
struct MaxRobustGain {
  enum class Status {
    kOk,              ///< K* finite; `gain` and `bracket_*` valid
    kUnstableAtZero,  ///< not robustly stable for small K > 0 (the open-loop family is not)
    kUnbounded,       ///< robustly stable for every K > 0 (K* = +inf)
  };
  Status status = Status::kOk;
  /// K* from the exact crossing conditions: for each Kharitonov polynomial p_k(K) = A_k + K B_k
  /// (A_k, B_k the eq-58 selections of D and N), the gains where a root crosses the imaginary
  /// axis solve A_k(jω) + K B_k(jω) = 0, i.e. E_A(ω²) O_B(ω²) − O_A(ω²) E_B(ω²) = 0 with
  /// K = −A_k(jω)/B_k(jω) (real), plus ω = 0 (K = −A_k(0)/B_k(0)) and a vanishing leading
  /// coefficient; K* is the first such gain after which the Routh test fails. +inf when unbounded,
  /// 0 when unstable at zero.
  double gain = 0.0;
  /// Bisection on the Routh verdict of the four Kharitonov polynomials, independent of `gain`:
  /// robustly stable at bracket_lo, not at bracket_hi, (hi − lo) ≤ relative_tolerance · hi.
  double bracket_lo = 0.0;
  double bracket_hi = 0.0;
  int bisection_steps = 0;
  /// The Kharitonov polynomial (0..3 for p1..p4) that loses stability at K*, and the crossing
  /// frequency (rad/s; 0 for a real root through the origin, +inf for a degree drop).
  int limiting_polynomial = -1;
  double crossing_frequency = 0.0;
  /// bracket_lo ≤ gain ≤ bracket_hi (to 1e-9 relative): the two methods agree.
  bool methods_agree = false;
};
inline constexpr core::NameTable<MaxRobustGain::Status, 3> kMaxRobustGainStatusNames = {{
    {MaxRobustGain::Status::kOk, "ok"},
    {MaxRobustGain::Status::kUnstableAtZero, "unstable_at_zero"},
    {MaxRobustGain::Status::kUnbounded, "unbounded"},
}};
/// "ok", "unstable_at_zero", "unbounded" (kMaxRobustGainStatusNames).
std::string_view to_string(MaxRobustGain::Status status);

/// K* for the interval plant g (see MaxRobustGain). Throws std::invalid_argument unless
/// 0 < relative_tolerance < 1.
MaxRobustGain max_robust_gain(const IntervalPlant& g, double relative_tolerance = 1e-12);

/// Segment lemma (Chapellat & Bhattacharyya, "A generalization of Kharitonov's theorem: robust
/// stability of interval plants", IEEE TAC 34(3):306–311, 1989; Bhattacharyya, Chapellat &
/// Keel, "Robust Control: The Parametric Approach", Prentice Hall 1995, Lemma 2.4): for Hurwitz
/// p0, p1 of the same degree and leading sign, every (1−λ) p0 + λ p1, λ ∈ [0, 1], is Hurwitz iff
/// there is no ω > 0 with
///   E0(ω²) O1(ω²) − E1(ω²) O0(ω²) = 0,  E0 E1 ≤ 0  and  O0 O1 ≤ 0,
/// where p(jω) = E(ω²) + jω O(ω²). The positive real zeros of the first polynomial (in x = ω²)
/// are found as companion-matrix eigenvalues (lti::Polynomial::roots), accepting |Im x| ≤
/// 1e-6 |x|; the sign tests allow 1e-10 of the terms' magnitude (towards "not Hurwitz").
/// False when p0 or p1 is not Hurwitz or their degrees/leading signs differ.
bool segment_is_hurwitz(const lti::Polynomial& p0, const lti::Polynomial& p1);

/// Robust stability of the loop of a fixed controller C = N_c/D_c and an interval plant N/D,
/// closed-loop characteristic polynomial δ = D_c·D + N_c·N (Chapellat & Bhattacharyya 1989,
/// the generalized Kharitonov theorem; Bhattacharyya, Chapellat & Keel 1995, Thm 7.1).
struct GeneralizedKharitonovAnalysis {
  /// vertices[i][j] = D_c·K_i(D) + N_c·K_j(N): the 16 Kharitonov vertex polynomials ("16
  /// plants" K_j(N)/K_i(D)), K_i the eq-58 selections (p1..p4).
  std::array<std::array<lti::Polynomial, 4>, 4> vertices;
  std::array<std::array<bool, 4>, 4> vertex_hurwitz{};
  /// All 16 vertices Hurwitz: necessary; sufficient only for special controllers
  /// (e.g. first-order ones; Bhattacharyya, Chapellat & Keel 1995, §7.4).
  bool vertices_stable = false;

  /// One of the 32 generalized Kharitonov segments: a Kharitonov segment of D with a vertex of N
  /// (`of_denominator` true), or a vertex of D with a Kharitonov segment of N. The segments join
  /// p1–p2 (common odd part O_min), p3–p4 (O_max), p1–p3 (E_min), p2–p4 (E_max).
  struct Segment {
    bool of_denominator = true;
    int from = 0, to = 0;        ///< the two Kharitonov indices (0..3) the segment joins
    int vertex = 0;              ///< the Kharitonov index (0..3) of the other polynomial
    bool hurwitz = false;        ///< segment lemma (exact up to root-finding rounding)
    bool sweep_hurwitz = false;  ///< Routh test at every λ of the sweep grid
  };
  std::vector<Segment> segments;  ///< 32 entries
  /// Every segment Hurwitz by the segment lemma: the family is robustly stable (GKT).
  bool segments_stable = false;
  /// The λ-sweep verdict equals the segment-lemma verdict on every segment.
  bool sweep_agrees = false;
  int sweep_points = 0;
  /// = segments_stable.
  bool robustly_stable = false;
};

/// The vertex and segment tests for controller N_c/D_c on g. sweep_points ≥ 2 grid points in
/// λ ∈ [0, 1] for the cross-check. Throws std::invalid_argument when D_c is zero, sweep_points
/// < 2, or the closed-loop degree is not invariant over the family (the leading coefficient of
/// the vertex polynomials changes sign or vanishes).
GeneralizedKharitonovAnalysis generalized_kharitonov(const IntervalPlant& g,
                                                     const lti::Polynomial& controller_num,
                                                     const lti::Polynomial& controller_den,
                                                     int sweep_points = 101);

/// "p1–p2" style names of the four Kharitonov segments, indexed 0..3 as kharitonov_segments().
std::array<std::array<int, 2>, 4> kharitonov_segments();

}  // namespace hevctl::robust
