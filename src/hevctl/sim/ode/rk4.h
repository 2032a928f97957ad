// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Rk4Integrator: the classical fixed-step fourth-order Runge–Kutta method (Hairer, Nørsett,
// Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Section II.1), with its
// third-order continuous extension for dense output (ibid., Section II.6). One of the
// integrators behind sim::Integrator (ode.h); the contract they share is ode_core.h's.

#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "hevctl/sim/ode/ode_core.h"

namespace hevctl::sim {

/// Options of Rk4Integrator.
struct Rk4Options {
  /// Largest step h in s: each advance_to() interval Δ is divided into ceil(Δ/h) equal steps
  /// (so a step never crosses t_out). The global error is O(h⁴); explicit RK4 is stable for
  /// h|λ| up to about 2.78 on the negative real axis, i.e. h < 4.2 ms for a pole at −660 rad/s.
  double step = 1e-3;
  /// Maximum number of steps in one advance_to() call.
  long max_steps = 10'000'000;
  /// A step whose state has some |x_i| > state_limit ends the integration with kStateLimit.
  double state_limit = std::numeric_limits<double>::infinity();
};

/// Classical fixed-step RK4 (4 f evaluations per step). Restart is a no-op (a one-step
/// method has no history). Stepping allocates nothing. Throws std::invalid_argument for
/// n < 1, x0 of the wrong size or non-finite, step <= 0 or non-finite, max_steps < 1.
class Rk4Integrator {
 public:
  Rk4Integrator(int n, double t0, std::span<const double> x0, const Rk4Options& options = {});

  /// Integrates from time() to t_out (>= time(), else std::invalid_argument).
  OdeResult advance_to(RhsFunction rhs, double t_out, StepObserver observer = {});
  /// The Jacobian is not used by RK4; accepted for a common interface with CVODE.
  OdeResult advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                       StepObserver observer = {});

  void restart();
  void reinit(double t, std::span<const double> x);

  /// Third-order continuous extension of the last step [t_n, t_n + h] (Hairer–Nørsett–Wanner
  /// I, Section II.6): x(t_n + θh) = x_n + h Σ b_i(θ) k_i with b_1 = θ − 3θ²/2 + 2θ³/3,
  /// b_2 = b_3 = θ² − 2θ³/3, b_4 = −θ²/2 + 2θ³/3 (k = 0), or its time derivative (k = 1).
  /// It matches the step's end points exactly. Throws std::invalid_argument for t outside
  /// dense_interval() or k outside {0, 1}.
  void dense(double t, std::span<double> out, int k = 0) const;
  DenseInterval dense_interval() const { return {t_last_, t_}; }

  double time() const { return t_; }
  std::span<const double> state() const { return x_; }
  int size() const { return n_; }
  OdeCounters counters() const { return counters_; }

 private:
  OdeResult fail(OdeStatus status, std::string_view flag_name, std::string message) const;

  int n_ = 0;
  Rk4Options options_;
  double t_ = 0.0;
  double t_last_ = 0.0;  // start of the last step (== t_ before the first step)
  std::vector<double> x_;
  std::vector<double> x_last_;  // state at t_last_
  std::vector<double> k_;       // the four stages of the last step, 4 n
  std::vector<double> tmp_;
  OdeCounters counters_;
};

}  // namespace hevctl::sim
