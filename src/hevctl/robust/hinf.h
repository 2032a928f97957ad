// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Mixed-sensitivity H∞ synthesis: the augmented plant (MATLAB's augw), γ-iteration by
// bisection around SLICOT SB10FD (the Glover–Doyle 1988 formulas; Zhou, Doyle & Glover,
// "Robust and Optimal Control", 1996, Ch. 16), and an emulation of the legacy MATLAB
// `hinfopt`, which maximizes a scaling ϑ on the weighted outputs by bisection (the paper's
// "iteration 7 out of 9 ... ϑ = 0.76563", Section 5.1). Every controller returned comes with a
// certificate computed independently of SB10FD: closed-loop poles and ‖F_l(P, K)‖∞ (AB13DD).

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::robust {

/// The weights of the mixed-sensitivity problem min ‖[W1 S; W2 K S; W3 T]‖∞ (eq 52). An empty
/// weight drops its channel. W3 may be bi-proper (e.g. (100s+1)/(s+100), eq 55) as long as
/// W3·G is proper.
struct MixsynWeights {
  std::optional<lti::TransferFunction> w1;
  std::optional<lti::TransferFunction> w2;
  std::optional<lti::TransferFunction> w3;
};

/// The augmented plant P of Fig. 6(a): inputs [w; u] (reference, control), outputs
/// [z1; z2; z3; y] with z1 = W1 e, z2 = W2 u, z3 = W3 G u and the measurement y = e = w − G u
/// (MATLAB augw's convention: the controller closes u = K y, unity negative feedback).
/// States: G's, then W1's, W2's, W3's (their minimal controllable-canonical realizations).
struct AugmentedPlant {
  lti::StateSpace p;
  int nz = 0;  ///< weighted outputs (1 to 3)
  int nw = 1;
  int nu = 1;
  int ny = 1;
  std::vector<std::string> z_names;  ///< "W1S", "W2KS", "W3T" for those present
};
/// Throws std::invalid_argument when G is not SISO, every weight is empty, or W3·G is improper.
AugmentedPlant augw(const lti::TransferFunction& g, const MixsynWeights& weights);

/// Why a γ was not feasible (or kOk). The SB10FD INFO codes 1–9 and the closed-loop check.
enum class HinfInfo {
  kOk,
  kP12JwAxisZero,       ///< [A − jωI, B2; C1, D12] loses column rank (INFO 1)
  kP21JwAxisZero,       ///< [A − jωI, B1; C2, D21] loses row rank (INFO 2)
  kD12RankDeficient,    ///< INFO 3
  kD21RankDeficient,    ///< INFO 4
  kSvdFailed,           ///< INFO 5
  kNotAdmissible,       ///< γ too small: ρ(XY) ≥ γ² or X, Y not ≥ 0 (INFO 6)
  kXRiccatiFailed,      ///< INFO 7
  kYRiccatiFailed,      ///< INFO 8
  kSingularD,           ///< INFO 9
  kClosedLoopUnstable,  ///< SB10FD returned a controller but F_l(P, K) has a pole with Re ≥ 0
  kNormAboveGamma,      ///< stabilizing, but ‖F_l(P, K)‖∞ > γ (ill-conditioned near γ_opt)
};
/// The verdicts are sentences (the "verdict" of a γ-iteration row), not identifiers.
inline constexpr core::NameTable<HinfInfo, 12> kHinfInfoNames = {{
    {HinfInfo::kOk, "ok"},
    {HinfInfo::kP12JwAxisZero, "P12 has a zero on the imaginary axis"},
    {HinfInfo::kP21JwAxisZero, "P21 has a zero on the imaginary axis"},
    {HinfInfo::kD12RankDeficient, "D12 is not of full column rank"},
    {HinfInfo::kD21RankDeficient, "D21 is not of full row rank"},
    {HinfInfo::kSvdFailed, "SVD did not converge"},
    {HinfInfo::kNotAdmissible, "gamma too small (controller not admissible)"},
    {HinfInfo::kXRiccatiFailed,
     "X-Riccati equation not solved (gamma too small or ill-conditioned)"},
    {HinfInfo::kYRiccatiFailed,
     "Y-Riccati equation not solved (gamma too small or ill-conditioned)"},
    {HinfInfo::kSingularD, "I + Tu D11hat Ty D22 is singular"},
    {HinfInfo::kClosedLoopUnstable, "closed loop not internally stable"},
    {HinfInfo::kNormAboveGamma, "closed-loop norm above gamma"},
}};
std::string_view to_string(HinfInfo info);
/// True for the codes that no γ can cure (assumption failures 1–5).
bool is_assumption_failure(HinfInfo info);
/// One sentence: what failed and the standard remedy (e.g. an ε-shift of a weight's pole).
std::string explain(HinfInfo info);

/// One SB10FD call at a fixed γ.
struct GammaTrial {
  double gamma = 0.0;
  bool feasible = false;
  HinfInfo info = HinfInfo::kOk;
  lti::StateSpace controller;  ///< set when feasible
  std::vector<double> rcond;   ///< SB10FD's four reciprocal condition numbers (when INFO = 0)
};
/// Solves the suboptimal problem ‖F_l(P, K)‖∞ < γ for P with `ncon` control inputs (its last
/// inputs) and `nmeas` measurements (its last outputs). Feasible when SB10FD succeeds, the
/// closed loop is internally stable and its norm is below γ (1 + 1e-6) by the bounded-real
/// test (lti::hinf_norm_below). Throws std::invalid_argument for bad sizes or γ <= 0.
/// `check_norm` false skips the bounded-real test (hinfsyn's bisection defers it to its final
/// candidate); the trial is then feasible on SB10FD's verdict and closed-loop stability.
GammaTrial hinf_at_gamma(const lti::StateSpace& p, int ncon, int nmeas, double gamma,
                         bool check_norm = true);

/// Checks stabilizability of (A, B2) and detectability of (C2, A) by the PBH test on every
/// eigenvalue with Re ≥ 0; returns an empty string when both hold, else a sentence naming the
/// mode.
std::string check_stabilizable_detectable(const lti::StateSpace& p, int ncon, int nmeas);

/// The certificate of a controller, independent of the synthesis routine.
struct HinfCertificate {
  bool closed_loop_stable = false;
  double spectral_abscissa = 0.0;  ///< max Re of the closed-loop poles
  double closed_loop_norm = std::numeric_limits<double>::infinity();  ///< ‖F_l(P, K)‖∞
  /// ‖row i of F_l(P, K)‖∞ for each weighted output (W1S, W2KS, W3T for mixsyn).
  std::vector<double> channel_norms;
};
HinfCertificate certify(const lti::StateSpace& p, const lti::StateSpace& k, int ncon, int nmeas,
                        int nz);

enum class HinfStatus {
  kOk,
  kAssumptionFailed,  ///< an assumption fails: no γ helps (message says which, and the remedy)
  kNoSolution,        ///< no feasible γ up to gamma_max / ϑ down to the minimum
};
inline constexpr core::NameTable<HinfStatus, 3> kHinfStatusNames = {{
    {HinfStatus::kOk, "ok"},
    {HinfStatus::kAssumptionFailed, "assumption_failed"},
    {HinfStatus::kNoSolution, "no_solution"},
}};
std::string_view to_string(HinfStatus status);

struct HinfOptions {
  double gamma_min = 0.0;  ///< lower end of the bisection (0: none known)
  /// Upper end; +inf: doubled from max(1, 2 gamma_min) until feasible (at most 40 times).
  double gamma_max = std::numeric_limits<double>::infinity();
  double tol = 1e-3;  ///< stop when (γ_hi − γ_lo) ≤ tol·γ_hi
  int max_iterations = 200;
};

struct HinfResult {
  HinfStatus status = HinfStatus::kOk;
  std::string message;
  double gamma = std::numeric_limits<double>::infinity();  ///< best feasible γ
  lti::StateSpace controller;
  std::vector<GammaTrial> iterations;  ///< every SB10FD call, in order (controllers dropped)
  HinfCertificate certificate;
  double elapsed_s = 0.0;          ///< the synthesis (every SB10FD trial), wall time
  double certify_elapsed_s = 0.0;  ///< the certificate's norms and poles, wall time
};

/// γ-iteration: bisection on γ with SB10FD, from the doubling's last infeasible γ (or
/// gamma_min) to its first feasible one. A trial counts as feasible on SB10FD's verdict and the
/// closed loop's stability; the bounded-real test (‖F_l(P, K)‖∞ < γ) is made on the final
/// candidate, and should it fail (SB10FD's formulas are ill-conditioned near γ_opt) the
/// bisection is run again with the test on every trial. The returned controller is the one of the
/// smallest feasible γ; its certificate must satisfy closed_loop_norm ≤ γ (checked by tests).
HinfResult hinfsyn(const lti::StateSpace& p, int ncon, int nmeas, const HinfOptions& options = {});

/// mixsyn(G, W1, W2, W3): augw, then hinfsyn; channel norms in certificate.channel_norms.
HinfResult mixsyn(const lti::TransferFunction& g, const MixsynWeights& weights,
                  const HinfOptions& options = {});

/// The legacy MATLAB hinfopt: the weighted outputs are scaled by ϑ and the problem
/// ‖ϑ M‖∞ ≤ 1 (eq 54) is tested with γ = 1; ϑ is bisected on [min, max], starting at max:
/// feasible → the lower end moves up, infeasible → the upper end moves down, until
/// (hi − lo) < tol·lo. The best answer is the largest feasible ϑ (= 1/γ_opt to tol).
struct HinfoptOptions {
  double tol = 0.01;
  double vartheta_max = 1.0;
  double vartheta_min = 0.0;
  int max_iterations = 100;
};
struct HinfoptIterate {
  int iteration = 0;  ///< 1-based
  double vartheta = 0.0;
  bool feasible = false;
  HinfInfo info = HinfInfo::kOk;
};
struct HinfoptResult {
  HinfStatus status = HinfStatus::kOk;
  std::string message;
  std::vector<HinfoptIterate> iterations;
  int best_iteration = 0;  ///< 1-based; 0 when none was feasible
  double vartheta = 0.0;   ///< the best (largest feasible) ϑ
  lti::StateSpace controller;
  HinfCertificate certificate;     ///< of the unscaled problem: closed_loop_norm ≤ 1/ϑ
  double elapsed_s = 0.0;          ///< the synthesis (every SB10FD trial), wall time
  double certify_elapsed_s = 0.0;  ///< the certificate, wall time
};
HinfoptResult hinfopt(const lti::TransferFunction& g, const MixsynWeights& weights,
                      const HinfoptOptions& options = {});

}  // namespace hevctl::robust
