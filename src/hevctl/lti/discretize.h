// SPDX-License-Identifier: GPL-3.0-or-later
//
// Continuous-to-discrete conversion (MATLAB/python-control c2d), entirely in state space, and
// the balanced realization used for high-order controllers (docs/discretize.md).
#pragma once

#include <complex>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {

/// Discretization methods, with MATLAB's c2d names (see to_string).
enum class C2dMethod { kZoh, kFoh, kTustin, kMatched, kBackwardEuler };

/// The one name table of C2dMethod.
inline constexpr core::NameTable<C2dMethod, 5> kC2dMethodNames = {{
    {C2dMethod::kZoh, "zoh"},
    {C2dMethod::kFoh, "foh"},
    {C2dMethod::kTustin, "tustin"},
    {C2dMethod::kMatched, "matched"},
    {C2dMethod::kBackwardEuler, "backward-euler"},
}};

/// "zoh", "foh", "tustin", "matched", "backward-euler" (kC2dMethodNames).
std::string_view to_string(C2dMethod method);
/// The inverse of to_string (exact, lower case). Throws std::invalid_argument "unknown
/// discretization method 'NAME'; valid names: zoh, ...".
C2dMethod parse_c2d_method(std::string_view name);

struct C2dOptions {
  C2dMethod method = C2dMethod::kTustin;
  /// Tustin only: the frequency ω_p (rad/s) at which the discrete response equals the
  /// continuous one exactly, 0 < ω_p < π/T; 0 means no prewarping.
  double prewarp_rad_s = 0.0;
};

/// A discrete-time MIMO state-space system x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]
/// with sample period T (s): A n×n, B n×m, C p×n, D p×m. A value type, like StateSpace.
class DiscreteStateSpace {
 public:
  DiscreteStateSpace() = default;
  /// Throws std::invalid_argument on inconsistent sizes or non-finite entries (as StateSpace)
  /// and for a sample period that is not finite and positive (quoting it).
  DiscreteStateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d,
                     double sample_period);

  const Eigen::MatrixXd& a() const { return sys_.a(); }
  const Eigen::MatrixXd& b() const { return sys_.b(); }
  const Eigen::MatrixXd& c() const { return sys_.c(); }
  const Eigen::MatrixXd& d() const { return sys_.d(); }
  double sample_period() const { return sample_period_; }
  int nstates() const { return sys_.nstates(); }
  int ninputs() const { return sys_.ninputs(); }
  int noutputs() const { return sys_.noutputs(); }

  /// D + C (I - A)^-1 B (the response to a constant input), by an LU solve; not finite when
  /// A has an eigenvalue at z = 1.
  Eigen::MatrixXd dcgain() const;
  /// C (zI - A)^-1 B + D at complex z (p×m), by an LU solve.
  Eigen::MatrixXcd operator()(std::complex<double> z) const;
  /// Eigenvalues of A (LAPACK DGEEV with balancing).
  std::vector<std::complex<double>> poles() const;
  /// True when every eigenvalue of A lies strictly inside the unit circle.
  bool is_stable() const;

 private:
  StateSpace sys_;  // the same four matrices; StateSpace validates them
  double sample_period_ = 1.0;
};

/// The discrete equivalent of `sys` at sample period T = sample_period (s), in state space
/// (never through polynomials in z). With Φ = e^{AT}:
/// - kZoh (zero-order hold, exact for piecewise-constant inputs): [[Φ, Γ], [0, I]] =
///   exp([[A, B], [0, 0]] T); A_d = Φ, B_d = Γ = ∫_0^T e^{Aσ} dσ B, C_d = C, D_d = D.
/// - kFoh (triangle hold, exact for piecewise-linear inputs; Franklin, Powell & Workman,
///   "Digital Control of Dynamic Systems", 3rd ed., §6.3.2): exp([[A, B, 0], [0, 0, I/T],
///   [0, 0, 0]] T) gives Φ, Γ_1 and Γ_2 = (1/T) ∫_0^T e^{Aσ} (T - σ) dσ B; with the state
///   ξ = x - Γ_2 u: A_d = Φ, B_d = Γ_1 + (Φ - I) Γ_2, C_d = C, D_d = D + C Γ_2 (n states,
///   as MATLAB and Octave).
/// - kTustin (bilinear s ← (2/T)(z - 1)/(z + 1), or with prewarping s ← (ω_p / tan(ω_p T/2))
///   (z - 1)/(z + 1), MATLAB's PrewarpFrequency): with h = 1/β (β = 2/T or ω_p/tan(ω_p T/2))
///   and M = I - hA (one LU factorization, no explicit inverse): A_d = M^-1 (I + hA),
///   B_d = √(2h) M^-1 B, C_d = √(2h) C M^-1, D_d = D + h C M^-1 B.
/// - kMatched (matched pole-zero, SISO only; Franklin, Powell & Workman §6.2): poles and
///   finite zeros mapped by z = e^{sT}; of the r = n - m zeros at infinity, r - 1 are mapped
///   to z = -1 (one is kept at infinity, a one-sample delay, as Octave's c2d 'matched'); the
///   gain matches the continuous one at s = 0 (or, with a pole or zero within √ε of the
///   origin, at s = 0.1k/T, k = 1, 2, ..., z = e^{sT}, as Octave). The result is the
///   realization of the cascade of first- and second-order real sections (no polynomial in
///   z of degree > 2 is formed).
/// - kBackwardEuler (s ← (z - 1)/(zT)): with M = I - AT: A_d = M^-1, B_d = T M^-1 B,
///   C_d = C M^-1, D_d = D + T C M^-1 B.
/// Throws std::invalid_argument for a sample period that is not finite and positive, a
/// prewarp frequency with another method than Tustin or outside (0, π/T), a MIMO system with
/// kMatched, a Tustin/backward-Euler map whose M is singular (a pole of sys at s = β or
/// 1/T), and a matched map whose poles or zeros overflow e^{sT} (each message quotes the
/// values).
DiscreteStateSpace c2d(const StateSpace& sys, double sample_period, const C2dOptions& options = {});

/// H(e^{jωT}) of a SISO discrete system at each ω of omega (rad/s). Throws
/// std::invalid_argument for a MIMO system.
Eigen::VectorXcd frequency_response(const DiscreteStateSpace& g, const Eigen::VectorXd& omega);

/// A balanced realization of a proper SISO transfer function, for high-order controllers
/// whose polynomial (companion) forms are ill-conditioned: ss(g) (controllable form with
/// TB01ID scaling), then balanced_realization(const StateSpace&) of reduction.h (square-root
/// balancing of the stable part by SLICOT AB09AD, an unstable part kept in real Schur form).
/// Throws std::invalid_argument for an improper g.
StateSpace balanced_realization(const TransferFunction& g);

}  // namespace hevctl::lti
