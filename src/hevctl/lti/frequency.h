// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {

/// n logarithmically spaced frequencies from 10^lo to 10^hi (rad/s).
Eigen::VectorXd logspace(double lo, double hi, int n);

/// A frequency grid of `n` points covering two decades beyond the smallest and largest
/// pole/zero magnitudes (MATLAB-like automatic range).
Eigen::VectorXd default_frequencies(const TransferFunction& g, int n = 1000);

/// How well a transfer function's coefficients determine its frequency response: the largest,
/// over the frequencies, of the relative condition numbers of evaluating its numerator and
/// denominator on the imaginary axis, κ_p(ω) = Σ_k |p_k| ω^k / |p(jω)| (Higham, Accuracy and
/// Stability of Numerical Algorithms, 2nd ed., §5.1: a relative change ε of each coefficient
/// changes p(jω) by at most κ_p ε relatively). Coefficients held in double precision are
/// rounded by eps = 2.2e-16 already, so the response is determined to about
/// -log10(κ eps) digits: (s + 1)^200 has κ = 2^100 = 1.3e30 at ω = 1 (its coefficients reach
/// 9e58 and cancel to |1 + j|^200 = 1e30), and no computation from those coefficients, a
/// realization, its poles or its discretization, is meaningful. A frequency where p(jω) is
/// exactly 0 is passed over.
struct ResponseConditioning {
  double condition = 1.0;  ///< max over the grid of max(κ_num, κ_den), >= 1
  double frequency = 0.0;  ///< where it is attained, rad/s
};
ResponseConditioning response_conditioning(const TransferFunction& g, const Eigen::VectorXd& omega);
/// The same on default_frequencies(g, 200) and at ω = 0.
ResponseConditioning response_conditioning(const TransferFunction& g);

/// G(jω) at each frequency of omega (rad/s), python-control's frequency_response for a SISO
/// transfer function.
Eigen::VectorXcd frequency_response(const TransferFunction& g, const Eigen::VectorXd& omega);
/// G(jω) of a MIMO system: one p×m matrix per frequency.
std::vector<Eigen::MatrixXcd> frequency_response(const StateSpace& g, const Eigen::VectorXd& omega);

/// Bode data: magnitude (absolute and dB) and phase in degrees, unwrapped continuously
/// from the low-frequency end.
struct Bode {
  Eigen::VectorXd omega;
  Eigen::VectorXd magnitude;
  Eigen::VectorXd magnitude_db;
  Eigen::VectorXd phase_deg;
};
Bode bode(const TransferFunction& g, const Eigen::VectorXd& omega);

/// Singular values of G(jω), descending, as columns: result is min(p,m) × N.
Eigen::MatrixXd singular_values(const StateSpace& g, const Eigen::VectorXd& omega);

/// Gain and phase margins of the loop L (unity negative feedback), MATLAB margin /
/// python-control stability_margins definitions:
/// - phase crossovers ω_pc: L(jω) real and negative (phase ≡ -180° mod 360°), found as the
///   positive real roots of Im[num(jω) conj(den(jω))] (exact polynomial roots);
///   gain margin there = 1/|L(jω_pc)|;
/// - gain crossovers ω_gc: |L(jω)| = 1, positive real roots of |num(jω)|² - |den(jω)|²;
///   phase margin there = 180° + ∠L(jω_gc), wrapped into (-180°, 180°];
/// - the reported gain_margin is the one with the smallest |log10 GM| (closest to 0 dB),
///   phase_margin the one with smallest |PM|, as MATLAB's margin;
/// - no phase crossover: gain_margin = +inf and phase_crossover = NaN; no gain crossover:
///   phase_margin = +inf and gain_crossover = NaN.
/// - stability_margin: min over ω of |1 + L(jω)| (vector margin) at sm_frequency.
/// Crossovers found by the grid scan are refined on L itself by TOMS 748 (Boost.Math
/// toms748_solve, to 1e-14 relative), the vector margin by Brent's method (brent_find_minima,
/// ω to ~3e-8 relative); when one of them does not converge, ok is false, message says which,
/// and the margin it refines (gain, phase or vector margin, with its frequency) is NaN.
struct StabilityMargins {
  double gain_margin = std::numeric_limits<double>::infinity();
  double gain_margin_db = std::numeric_limits<double>::infinity();
  double phase_crossover = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  double gain_crossover = std::numeric_limits<double>::quiet_NaN();
  double stability_margin = std::numeric_limits<double>::quiet_NaN();
  double sm_frequency = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> all_phase_crossovers;
  std::vector<double> all_gain_margins;
  std::vector<double> all_gain_crossovers;
  std::vector<double> all_phase_margins_deg;
  /// Closed loop 1/(1+L) internally stable (closed-loop characteristic polynomial Hurwitz).
  bool closed_loop_stable = false;
  /// False when a refinement did not converge (see above); message then says why.
  bool ok = true;
  std::string message;
};
StabilityMargins stability_margins(const TransferFunction& loop);

/// Ranges of proportional gain k > 0 for which den + k num is Hurwitz (negative unity
/// feedback of k G), found exactly: candidate boundaries are the k > 0 where the closed loop
/// has a root on the jω axis (k = -den(jω)/num(jω) real), each interval tested by Routh.
struct GainInterval {
  double lo;
  double hi;  ///< +inf when unbounded
};
struct StableGainRanges {
  std::vector<GainInterval> intervals;
  /// Largest k such that (0, k) is stabilizing; 0 when small gains do not stabilize,
  /// +inf when every k > 0 does. This is the paper's "root locus" marginal gain.
  double max_stable_gain = 0.0;
};
StableGainRanges stable_gain_ranges(const TransferFunction& g);

}  // namespace hevctl::lti
