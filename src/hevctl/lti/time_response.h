// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include <Eigen/Dense>

#include "hevctl/lti/state_space.h"

namespace hevctl::lti {

/// Sampled response: t (N), y (N × p), x (N × n) when states were requested.
struct TimeResponse {
  Eigen::VectorXd t;
  Eigen::MatrixXd y;
  Eigen::MatrixXd x;
};

/// Horizon and sample time chosen from the poles (python-control's idea): tfinal covers
/// about 7 time constants of the slowest non-zero stable pole (or 5 periods of the slowest
/// undamped oscillation; 1 s default when nothing sets a scale, 10/|Re p| of the fastest
/// unstable pole for unstable systems); dt resolves the fastest pole with 20 samples per
/// time constant, clamped so that the grid has between 1,000 and 100,000 points.
struct Horizon {
  double tfinal = 0.0;
  double dt = 0.0;
};
Horizon default_horizon(const StateSpace& sys);

/// Response to u (N × m, sampled on the uniform grid t) with zero-order hold between
/// samples, by the exact discretization exp([A B; 0 0] dt) (Eigen's scaling and squaring
/// Padé matrix exponential). x0 defaults to zero. Throws std::invalid_argument when t is not
/// uniform and increasing or sizes disagree.
TimeResponse forced_response(const StateSpace& sys, const Eigen::VectorXd& t,
                             const Eigen::MatrixXd& u, const Eigen::VectorXd& x0 = {},
                             bool return_states = false);

/// Unit step on input `input` from rest; tfinal <= 0 selects default_horizon.
TimeResponse step_response(const StateSpace& sys, double tfinal = 0.0, int input = 0,
                           int npoints = 0);
/// Unit impulse on input `input` (x(0+) = B e_input); the D δ(t) term is not sampled.
TimeResponse impulse_response(const StateSpace& sys, double tfinal = 0.0, int input = 0,
                              int npoints = 0);

/// Unit step of a SISO system from rest on a grid graded by the poles, for step metrics (the
/// grid only has to bracket crossings and extrema, which step_info then refines on the exact
/// response): a pole p is resolved with 20 samples per 1/|p| while its mode is alive,
/// t <= 12/|Re p| (e^-12 ≈ 6e-6), and never with fewer than 1,000 samples over [0, tfinal].
/// A fast electrical pole (−660 rad/s) then costs a few hundred samples near t = 0 instead of
/// setting the step of a 200-s horizon. Exact at every sample (a zero-order-hold recursion
/// per segment, the same exponential as forced_response). The stepping allocates nothing.
/// Throws std::invalid_argument for a non-SISO system or tfinal <= 0.
TimeResponse step_response_graded(const StateSpace& sys, double tfinal);

/// The exact unit-step response of a SISO system at any time t >= 0:
/// y(t) = C Γ(t) + D with Γ(t) = ∫0^t e^{Aτ} dτ B, from one augmented matrix exponential.
double step_value(const StateSpace& sys, double t);

}  // namespace hevctl::lti
