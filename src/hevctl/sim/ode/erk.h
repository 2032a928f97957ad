// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Embedded explicit Runge–Kutta pairs with error control, dense output and event location: the
// fast integrators of the sampled-data loop and of the continuous realization
// (docs/simulator.md has the measured comparison with CVODE, RK4 and scipy).
// - Dormand–Prince 5(4), 7 stages, first same as last: Boost.Odeint's `runge_kutta_dopri5`
//   (Dormand & Prince, "A family of embedded Runge–Kutta formulae", J. Comput. Appl. Math.
//   6(1), 1980), with its fourth-order continuous extension (Hairer, Nørsett, Wanner, "Solving
//   Ordinary Differential Equations I", 2nd ed., Section II.6).
// - Bogacki–Shampine 3(2), 4 stages, first same as last ("A 3(2) pair of Runge–Kutta
//   formulas", Appl. Math. Lett. 2(4), 1989; MATLAB's ode23): hevctl's loops, the arithmetic of
//   Odeint's `explicit_error_generic_rk` with the pair's tableau to the bit, keeping the last
//   stage (f at the step's end) that Odeint discards; the cubic Hermite interpolant of the
//   step's end points and derivatives as its third-order dense output (HNW I, II.6). Four
//   evaluations a step against seven: the cheaper pair where the step is bounded by something
//   else than accuracy — a sampled-data loop's sample period.
// The error norm is Odeint's `default_error_checker` (for Bogacki–Shampine its arithmetic in
// hevctl's loop), the step-size adjustment that of Odeint's `default_step_adjuster` (HNW I
// eq 4.13, computed in erk.cc). What hevctl adds: the loop over steps that never crosses t_out, the
// starting step size (HNW I, Section II.4), a rejected step on a non-finite derivative instead
// of an accepted NaN, a state of fixed capacity (no allocation after construction) and root
// finding of event functions on the dense output (Boost.Math's TOMS 748).
//
// Stiffness: explicit, so its step is bounded by stability, h|λ| ≲ 3.3 on the negative real
// axis — h ≲ 5 ms for the throttle's electrical pole near −660 rad/s, ≲ 2.6 ms with a stop
// in contact (≈ −1270 rad/s on Table 1's lower column). The error control finds that bound by
// itself (with rejected steps); for a stiffer system use CvodeIntegrator.

#include <limits>
#include <memory>
#include <span>

#include "hevctl/sim/ode/ode_core.h"

namespace hevctl::sim {

namespace detail {
class ErkCore;  // erk.cc: the integrator for one state type
}  // namespace detail

/// The embedded pair of an ErkIntegrator.
enum class ErkPair { kDopri5, kBs32 };

/// Options of ErkIntegrator. A step is accepted when, for every component,
/// |e_i| <= atol + rtol |x_i| (x at the step's start, e the embedded error estimate: Odeint's
/// default_error_checker with a_x = 1, a_dxdt = 0, i.e. the maximum norm).
struct ErkOptions {
  ErkPair pair = ErkPair::kDopri5;
  double rtol = 1e-6;
  double atol = 1e-9;
  /// Maximum number of accepted and rejected steps in one advance_to() call.
  long max_steps = 100'000;
  /// Maximum |h| in s; 0 means unbounded.
  double max_step = 0.0;
  /// First step, in s; 0: estimated from f and the tolerances (HNW I, Section II.4).
  double initial_step = 0.0;
  /// A step whose state has some |x_i| > state_limit ends the integration with kStateLimit.
  double state_limit = std::numeric_limits<double>::infinity();
  /// Number of event functions advance_to_event() watches; 0: none.
  int root_count = 0;
};

/// An embedded explicit Runge–Kutta pair with error control. Each advance_to() call evaluates
/// f at its start (the caller may pass a different right-hand side on every call: a new held
/// input) and reuses f at a step's end as the next step's first stage within the call (first
/// same as last). The step size carries over between calls and across
/// restart(). Nothing allocates after construction on the success path
/// (test/ode_alloc_test.cc). Movable, not copyable.
/// Throws std::invalid_argument for n outside 1..kMaxSize, x0 of the wrong size or not finite,
/// rtol or atol negative or both zero, max_steps < 1, negative max_step or initial_step,
/// state_limit <= 0, negative root_count.
class ErkIntegrator {
 public:
  /// The largest state (fixed capacity: the states live in the integrator, not on the heap).
  static constexpr int kMaxSize = 48;
  /// The largest number of event functions.
  static constexpr int kMaxRoots = 16;

  ErkIntegrator(int n, double t0, std::span<const double> x0, const ErkOptions& options = {});
  ~ErkIntegrator();
  ErkIntegrator(ErkIntegrator&&) noexcept;
  ErkIntegrator& operator=(ErkIntegrator&&) noexcept;
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;

  /// Integrates from time() to t_out (>= time(), else std::invalid_argument); no step
  /// crosses t_out. `observer` is called after each accepted step. On failure the integrator
  /// stays at its last accepted step: kRhsFailure when f is not finite at the start,
  /// kErrorTestFailure when the step falls below 16 ulp of t (f not finite or the error test
  /// failing at every size), kTooMuchWork after max_steps steps, kStateLimit or
  /// kNonFiniteState for an accepted state beyond the limit.
  OdeResult advance_to(RhsFunction rhs, double t_out, StepObserver observer = {});
  /// The Jacobian is not used by an explicit method; accepted for a common interface.
  OdeResult advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                       StepObserver observer = {});
  /// As advance_to(), watching root_count event functions: after each accepted step, an event
  /// function whose sign differs at the step's end from its start (or that reached 0) has a
  /// root in the step; the earliest is located on the dense output by TOMS 748 (Boost.Math
  /// toms748_solve) to a bracket of 4 ulp (|t| + |h|) and the integration stops at the
  /// bracket's far end: result.root_found, time() and state() there (the state interpolated),
  /// root_directions() says which functions changed sign up to it, and the observer has seen
  /// the step up to the root. Functions that are 0 at the start of the call are not reported
  /// (CVODE's rule), nor two sign changes of one function within one step (bound max_step by
  /// the spacing of such roots). A root TOMS 748 does not bracket to that tolerance within 60
  /// evaluations (a discontinuous function, typically) is kRootFindingFailure, the integrator
  /// at the end of the step that holds it. Throws std::invalid_argument when root_count is 0.
  OdeResult advance_to_event(RhsFunction rhs, JacobianFunction jacobian, RootFunction roots,
                             double t_out, StepObserver observer = {});
  /// After a root_found result: +1 for each function that crossed rising, −1 falling, 0 for
  /// the others; root_count entries.
  std::span<const int> root_directions() const;
  /// Root returns since construction.
  long root_returns() const;

  /// The right-hand side changed at time(): counted; the next call evaluates f anew anyway.
  void restart();
  /// Restarts from a new state (t, x): x must have n finite entries. Keeps the step size.
  void reinit(double t, std::span<const double> x);

  /// The dense output (k = 0 only) at t in dense_interval(), into out (size n): the
  /// continuous extension of the last accepted step (fourth order for Dormand–Prince, the
  /// cubic Hermite interpolant for Bogacki–Shampine). Throws std::invalid_argument
  /// for t outside the interval, k != 0 or the wrong size.
  void dense(double t, std::span<double> out, int k = 0) const;
  DenseInterval dense_interval() const;

  double time() const;
  std::span<const double> state() const;
  int size() const { return n_; }
  ErkPair pair() const;
  OdeCounters counters() const;
  /// The size of the last accepted step, in s (0 before the first).
  double last_step() const;

 private:
  OdeResult advance(RhsFunction rhs, RootFunction roots, double t_out, StepObserver observer);
  std::unique_ptr<detail::ErkCore> impl_;
  int n_ = 0;
};

}  // namespace hevctl::sim
