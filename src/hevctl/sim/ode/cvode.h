// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// CvodeIntegrator: SUNDIALS CVODE, variable-order variable-step BDF (orders 1–5) with a Newton
// iteration, the dense direct linear solver and a finite-difference (or the user's) Jacobian —
// for stiff systems such as the throttle's electrical pole near −660 rad/s. Hindmarsh et al.,
// "SUNDIALS: Suite of nonlinear and differential/algebraic equation solvers", ACM TOMS 31(3),
// 2005; the CVODE 6.4 user guide. One of the integrators behind sim::Integrator (ode.h); the
// contract they share is ode_core.h's.

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/sim/ode/ode_core.h"

namespace hevctl::sim {

/// Options of CvodeIntegrator. The local error test is, per component,
/// |e_i| <= rtol |x_i| + atol_i (weighted RMS norm ≤ 1; CVODE user guide §2.1).
struct CvodeOptions {
  double rtol = 1e-6;
  /// Absolute tolerance for every component, in the state's units.
  double atol = 1e-9;
  /// Per-component absolute tolerances (size n) instead of atol when non-empty — e.g. a
  /// looser one for quadrature states of metrics, or per-unit tolerances (A, rad, m/s, N).
  std::vector<double> atol_per_state{};
  /// Maximum number of internal steps in one advance_to() call.
  long max_steps = 10000;
  /// Maximum BDF order, 1..5.
  int max_order = 5;
  /// Maximum |h| in s; 0 means unbounded.
  double max_step = 0.0;
  /// First step after construction and after every restart, in s; 0 lets CVODE estimate
  /// it from the tolerances and f (CVODE user guide §2.1, "initial step size").
  double initial_step = 0.0;
  /// A step whose state has some |x_i| > state_limit ends the integration with kStateLimit.
  double state_limit = std::numeric_limits<double>::infinity();
  /// Number of root functions advance_to_event() watches (CVodeRootInit, at construction);
  /// 0: none.
  int root_count = 0;
};

/// CVODE BDF with dense direct linear algebra. Construction allocates everything (SUNDIALS
/// context, vectors, matrix, linear and nonlinear solvers, and — through one throw-away step
/// of dx/dt = 0 followed by a ReInit — what CVODE allocates lazily in its first step);
/// stepping allocates nothing.
/// Movable, not copyable. Throws std::invalid_argument for n < 1, x0 of the wrong size or
/// non-finite, rtol < 0, atol < 0, atol_per_state of the wrong size, max_steps < 1,
/// max_order outside 1..5, negative max_step or initial_step, negative root_count;
/// std::runtime_error if SUNDIALS cannot set up (out of memory).
class CvodeIntegrator {
 public:
  CvodeIntegrator(int n, double t0, std::span<const double> x0, const CvodeOptions& options = {});
  ~CvodeIntegrator();
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Integrates from time() to t_out (>= time(), else std::invalid_argument) with t_out as
  /// CVODE's stop time, so no step crosses t_out: a jump of the input at t_out never lies
  /// inside a step. Without `jacobian`, forward difference quotients with CVODE's own
  /// increments are used (n extra f evaluations per Jacobian; implemented in the adapter
  /// because CVODE 6.4's allocates on every call). `observer` is called after each internal
  /// step.
  OdeResult advance_to(RhsFunction rhs, double t_out, StepObserver observer = {});
  OdeResult advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                       StepObserver observer = {});

  /// Discards the BDF history at the current (t, x) (CVodeReInit): the next step starts at
  /// order 1 with a fresh step-size estimate and Jacobian, as at construction. Call it when
  /// the right-hand side has jumped (a new held input, a breakpoint of a profile): the
  /// Nordsieck history then describes a solution that no longer exists. Costs a few extra
  /// small steps and one Jacobian (see bench/sim_bench.cc and the RestartPolicy note).
  void restart();
  /// Restarts from a new state (t, x): x must have n finite entries.
  void reinit(double t, std::span<const double> x);

  /// As advance_to(), but also watches the CvodeOptions::root_count root functions and stops
  /// at the first t in (time(), t_out] where one changes sign (CVODE's root finding: a
  /// sign change of g over an internal step, located on the dense output by the Illinois
  /// secant method to within about 100 U (|t| + |h|); CVODE user guide §2.4). Then the result
  /// has root_found set and t the root, time() and state() are the root and the interpolated
  /// x there, root_directions() tells which g_i crossed, and the observer has seen the step
  /// up to the root only. CVODE's own last step may reach beyond the root: restart() there
  /// when the right-hand side changes at the event (the usual case: integrate each smooth
  /// piece of a hybrid system with its mode frozen, and restart at each mode change); or call
  /// advance_to_event() again with the same t_out to carry on past a root that changes
  /// nothing. Roots at the start of an interval (g_i = 0 at time()) are not reported.
  /// Throws std::invalid_argument when root_count is 0.
  OdeResult advance_to_event(RhsFunction rhs, JacobianFunction jacobian, RootFunction roots,
                             double t_out, StepObserver observer = {});
  /// After a root_found result: +1 for each g_i that crossed zero rising, −1 falling, 0 for
  /// the others (CVodeGetRootInfo); root_count entries.
  std::span<const int> root_directions() const;
  /// Root returns since construction (across restarts).
  long root_returns() const;

  /// The interpolated solution (k = 0) or its k-th derivative at t, from CVODE's Nordsieck
  /// array (CVodeGetDky), into out (size n). Valid for t in dense_interval() and
  /// 0 <= k <= current order; throws std::invalid_argument otherwise, naming t, k and the
  /// interval.
  void dense(double t, std::span<double> out, int k = 0) const;
  DenseInterval dense_interval() const;

  double time() const { return t_; }
  std::span<const double> state() const;
  int size() const { return n_; }
  OdeCounters counters() const;
  /// The BDF order of the next step (CVodeGetCurrentOrder; dense() accepts k up to it) and
  /// the size of the last step taken, in s (CVodeGetLastStep). Diagnostics.
  int current_order() const;
  double last_step() const;

 private:
  struct Impl;
  OdeResult advance(RhsFunction rhs, JacobianFunction jacobian, RootFunction roots, double t_out,
                    StepObserver observer);
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
  double t_ = 0.0;
};

}  // namespace hevctl::sim
