// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Integration of dx/dt = f(t, x), x ∈ Rⁿ, for sampled-data simulation: an input held
// constant between sample instants t_k (zero-order hold), the plant integrated from t_k to
// t_{k+1}, the integrator restarted where the input jumps.
//
// Two integrators with one interface:
// - CvodeIntegrator: SUNDIALS CVODE, variable-order variable-step BDF (orders 1–5) with a
//   Newton iteration, the dense direct linear solver and a finite-difference (or the user's)
//   Jacobian — for stiff systems such as the throttle's electrical pole near −660 rad/s.
//   Hindmarsh et al., "SUNDIALS: Suite of nonlinear and differential/algebraic equation
//   solvers", ACM TOMS 31(3), 2005; the CVODE 6.4 user guide.
// - Rk4Integrator: the classical fixed-step fourth-order Runge–Kutta method (Hairer, Nørsett,
//   Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Section II.1), with its
//   third-order continuous extension for dense output (ibid., Section II.6).
//
// The right-hand side is passed to every advance_to() call, as in boost::odeint, so the
// integrator never holds a reference to a callable that may have died; the caller may pass a
// different callable (a new held input) on each call. Nothing here allocates after
// construction on the success path: not advance_to(), restart(), reinit(), dense() or
// counters() (test/ode_alloc_test.cc counts every malloc to check it).

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hevctl/sim/erk.h"
#include "hevctl/sim/ode_core.h"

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

enum class IntegratorMethod { kCvodeBdf, kRk4, kDopri5, kBs32 };
/// In the order the CLI lists them (`--solver dopri5|bs32|cvode|rk4`).
inline constexpr core::NameTable<IntegratorMethod, 4> kIntegratorMethodNames = {{
    {IntegratorMethod::kDopri5, "dopri5"},
    {IntegratorMethod::kBs32, "bs32"},
    {IntegratorMethod::kCvodeBdf, "cvode"},
    {IntegratorMethod::kRk4, "rk4"},
}};
std::string_view to_string(IntegratorMethod method);

/// The method's name: "cvode", "rk4", "dopri5", "bs32"; throws std::invalid_argument "unknown
/// integrator 'NAME'; valid names: dopri5, bs32, cvode, rk4".
IntegratorMethod integrator_method_from_string(std::string_view name);

/// Run-time choice of integrator (`--solver dopri5|bs32|cvode|rk4`).
struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kCvodeBdf;  // library default: see the helpers
  CvodeOptions cvode{};
  Rk4Options rk4{};
  /// Dormand–Prince and Bogacki–Shampine (the pair is set from `method`).
  ErkOptions erk{};
};

/// The default integrator of a sampled-data loop: Bogacki–Shampine 3(2) at rtol 1e-3 (MATLAB
/// ode23's default tolerance), atol 1e-9. The sample period bounds the step (one step a
/// sample), so the tolerance only catches the intervals that need more (a stop contact, a
/// kink of a metric's integrand); on the paper's scenario the IAE is within 2e-7 of a
/// tight (rtol 1e-12) run at about 4.3 evaluations a sample (docs/simulator.md).
IntegratorOptions sampled_loop_integrator();
/// The default integrator of the continuous realization: Dormand–Prince 5(4) at rtol 1e-7,
/// atol 1e-9 (the IAE within 3e-8 of scipy's Radau at rtol 1e-10 on the paper's scenario).
IntegratorOptions continuous_loop_integrator();

/// Any of the integrators behind one value type (a std::variant; no virtual calls in the
/// step).
class Integrator {
 public:
  Integrator(int n, double t0, std::span<const double> x0, const IntegratorOptions& options);

  OdeResult advance_to(RhsFunction rhs, double t_out, StepObserver observer = {});
  OdeResult advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                       StepObserver observer = {});
  void restart();
  void reinit(double t, std::span<const double> x);
  void dense(double t, std::span<double> out, int k = 0) const;
  DenseInterval dense_interval() const;
  double time() const;
  std::span<const double> state() const;
  int size() const;
  OdeCounters counters() const;
  IntegratorMethod method() const;

 private:
  std::variant<CvodeIntegrator, Rk4Integrator, ErkIntegrator> impl_;
};

/// When a sampled-data loop restarts the integrator at a sample instant t_k.
/// - kEverySample: restart at every sample. Always correct; every sample then starts again
///   at BDF order 1 with CVODE's estimated first step, so at 1-ms sampling CVODE spends ~10
///   steps per sample resolving the fast transient each input jump excites.
/// - kOnInputChange: restart only when the held input changed (InputHold::update returned
///   true). The same as kEverySample for a controller whose output moves at every sample;
///   far cheaper for piecewise-constant inputs that change now and then.
/// - kNever: only the stop time keeps steps from crossing t_k. The BDF history still holds
///   the old input's derivative, so the first step after a jump is mispredicted by h·Δf and
///   CVODE shrinks h to about tol/|Δf| before the error test passes: slower and less accurate
///   than restarting, and at tight tolerances (rtol 1e-9 in test/ode_test.cc) it fails with
///   CV_ERR_FAILURE. Kept for measurement, not recommended.
/// A restart itself (CVodeReInit) costs ~0.1 µs; its price is the small steps after it.
/// Profile breakpoints (kinks of a reference or grade) deserve a restart under any policy.
/// For a 1-ms loop, RK4 with a step of the sample period (or half of it) is typically ~100×
/// cheaper than CVODE at comparable accuracy (bench/sim_bench.cc): the held input jumps too
/// often for a multistep method's history to pay off. CVODE is the tool for a continuous
/// controller, integrated across samples with restarts only at breakpoints and logging
/// through the StepObserver and dense().
enum class RestartPolicy { kEverySample, kOnInputChange, kNever };
inline constexpr core::NameTable<RestartPolicy, 3> kRestartPolicyNames = {{
    {RestartPolicy::kEverySample, "every_sample"},
    {RestartPolicy::kOnInputChange, "on_input_change"},
    {RestartPolicy::kNever, "never"},
}};
std::string_view to_string(RestartPolicy policy);

/// The zero-order-held input u (m values) of a sampled-data loop, with change detection.
/// Allocates at construction only.
class InputHold {
 public:
  explicit InputHold(int m);
  /// Holds u (size m, else std::invalid_argument) from now on; returns true when it differs
  /// from the value held before (exact comparison), and on the first call.
  bool update(std::span<const double> u);
  std::span<const double> value() const { return u_; }
  /// Whether the integrator should restart before the next interval under `policy`, given
  /// what the last update() returned.
  static bool needs_restart(RestartPolicy policy, bool input_changed) {
    return policy == RestartPolicy::kEverySample ||
           (policy == RestartPolicy::kOnInputChange && input_changed);
  }

 private:
  std::vector<double> u_;
  bool held_ = false;
};

}  // namespace hevctl::sim
