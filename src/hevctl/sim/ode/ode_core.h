// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The vocabulary every integrator of hevctl::sim shares (sim/ode/: cvode.h, erk.h, rk4.h and
// the run-time choice in ode.h): the non-owning callable reference through which the
// right-hand side, Jacobian, root functions and step observer are passed, the status and
// result of an advance, and the work counters.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "hevctl/core/name_table.h"

namespace hevctl::sim {

template <class Signature>
class FunctionRef;

/// A non-owning, non-allocating reference to a callable with signature R(Args...): two
/// words, one indirect call (the idea of P0792's std::function_ref). It binds to lambdas,
/// function objects and functions; the referenced callable must outlive every call through
/// the reference (a lambda written in the argument list of advance_to() does).
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  FunctionRef() noexcept = default;

  template <class F, std::enable_if_t<!std::is_same_v<std::remove_cvref_t<F>, FunctionRef> &&
                                          std::is_invocable_r_v<R, F&, Args...>,
                                      int> = 0>
  FunctionRef(F&& f) noexcept {  // NOLINT(google-explicit-constructor): binds like a reference
    using Target = std::remove_reference_t<F>;
    if constexpr (std::is_function_v<Target>) {
      target_.function = reinterpret_cast<void (*)()>(&f);
      call_ = [](Storage t, Args... args) -> R {
        return reinterpret_cast<Target*>(t.function)(std::forward<Args>(args)...);
      };
    } else {
      target_.object = const_cast<void*>(static_cast<const void*>(std::addressof(f)));
      call_ = [](Storage t, Args... args) -> R {
        return std::invoke(*static_cast<Target*>(t.object), std::forward<Args>(args)...);
      };
    }
  }

  R operator()(Args... args) const { return call_(target_, std::forward<Args>(args)...); }
  explicit operator bool() const noexcept { return call_ != nullptr; }

 private:
  union Storage {
    void* object;
    void (*function)();
  };
  Storage target_{nullptr};
  R (*call_)(Storage, Args...) = nullptr;
};

/// f(t, x) → dxdt: t in s, x and dxdt arrays of n doubles (dxdt is written, not read). Must
/// not allocate if the stepping is to stay allocation-free. May throw: CvodeIntegrator
/// carries the exception out of CVODE's C frames and rethrows it from advance_to(), leaving
/// the integrator at its last successful step. Non-finite derivatives are reported to CVODE
/// as a recoverable error (it retries with a smaller step) and end an RK4 step as
/// OdeStatus::kNonFiniteState.
using RhsFunction = FunctionRef<void(double t, const double* x, double* dxdt)>;

/// The Jacobian ∂f/∂x at (t, x), written column-major into n×n doubles:
/// jac[i + j n] = ∂f_i/∂x_j. It is zeroed before the call, so only non-zeros need writing.
using JacobianFunction = FunctionRef<void(double t, const double* x, double* jac)>;

/// g(t, x) → the values of the root functions g_0 … g_{m−1} (m = CvodeOptions::root_count),
/// written into g: CvodeIntegrator::advance_to_event() stops where one changes sign. Each must
/// be continuous in t along the solution (the event surfaces of a hybrid system, e.g. a
/// saturation's unsaturated output minus its limit). Same rules as RhsFunction: allocates
/// nothing, may throw.
using RootFunction = FunctionRef<void(double t, const double* x, double* g)>;

/// Called after every internal step that ends inside the advance_to() interval, with the
/// step's interval [t_begin, t_end]; during the call, dense(t, ...) is valid for t in it.
/// This is the hook for event-free evaluation between steps (quadrature of a non-smooth
/// integrand by Gauss rules on the dense output, logging at arbitrary times).
using StepObserver = FunctionRef<void(double t_begin, double t_end)>;

/// Numerical outcome of advance_to(). Bad arguments throw instead.
enum class OdeStatus {
  kOk,
  kTooMuchWork,          ///< max_steps internal steps in one advance_to() (CV_TOO_MUCH_WORK)
  kTooMuchAccuracy,      ///< tolerances below machine precision for this problem (CV_TOO_MUCH_ACC)
  kErrorTestFailure,     ///< repeated local-error test failures, or |h| = hmin (CV_ERR_FAILURE)
  kConvergenceFailure,   ///< repeated Newton convergence failures (CV_CONV_FAILURE)
  kLinearSolverFailure,  ///< singular Newton matrix or linear solver error (CV_LSETUP/LSOLVE_FAIL)
  kRhsFailure,           ///< the right-hand side kept returning non-finite values (CV_*RHSFUNC*)
  kNonFiniteState,       ///< a step produced a non-finite state (RK4, or a CVODE step)
  kStateLimit,           ///< |x_i| exceeded the state_limit option: the run diverges
  kSolverError,          ///< any other SUNDIALS failure (memory, illegal input); see flag_name
  /// an event function changed sign over a step but its root was not located to the
  /// integrator's tolerance within its cap on evaluations (ErkIntegrator's TOMS 748)
  kRootFindingFailure,
};
inline constexpr core::NameTable<OdeStatus, 11> kOdeStatusNames = {{
    {OdeStatus::kOk, "ok"},
    {OdeStatus::kTooMuchWork, "too_much_work"},
    {OdeStatus::kTooMuchAccuracy, "too_much_accuracy"},
    {OdeStatus::kErrorTestFailure, "error_test_failure"},
    {OdeStatus::kConvergenceFailure, "convergence_failure"},
    {OdeStatus::kLinearSolverFailure, "linear_solver_failure"},
    {OdeStatus::kRhsFailure, "rhs_failure"},
    {OdeStatus::kNonFiniteState, "non_finite_state"},
    {OdeStatus::kStateLimit, "state_limit"},
    {OdeStatus::kSolverError, "solver_error"},
    {OdeStatus::kRootFindingFailure, "root_finding_failure"},
}};

std::string_view to_string(OdeStatus status);

/// What advance_to() reports. On success: status kOk, t = the requested t_out, state and
/// message empty (so a successful call allocates nothing). On failure: t and state are the
/// time and state of the last successful step (where the integrator now stands),
/// flag_name is the SUNDIALS return flag name ("CV_TOO_MUCH_WORK", ...; "RK4_NON_FINITE" and
/// "STATE_LIMIT" for failures detected by hevctl), flag its value (0 for hevctl's own), and
/// message a sentence with the numbers (CVODE's own error text where there is one).
struct OdeResult {
  OdeStatus status = OdeStatus::kOk;
  std::string_view flag_name = "CV_SUCCESS";
  int flag = 0;
  double t = 0.0;
  std::vector<double> state{};
  std::string message{};
  /// advance_to_event() only: the run stopped at a root of the root functions, at time t
  /// (before t_out); CvodeIntegrator::root_directions() says which.
  bool root_found = false;

  bool ok() const { return status == OdeStatus::kOk; }
};

/// Work counters, accumulated since construction (across restarts and reinits, which reset
/// CVODE's own counters).
struct OdeCounters {
  /// Every evaluation of f, including the n per finite-difference Jacobian.
  long rhs_evals = 0;
  /// Accepted internal steps.
  long steps = 0;
  /// Jacobian evaluations (user or finite-difference); 0 for RK4.
  long jacobian_evals = 0;
  /// Steps rejected by the local error test; 0 for RK4.
  long error_test_failures = 0;
  /// Nonlinear (Newton) convergence failures; 0 for RK4.
  long convergence_failures = 0;
  /// restart() and reinit() calls.
  long restarts = 0;
};

/// The interval [begin, end] on which dense() may be evaluated: the last internal step.
struct DenseInterval {
  double begin = 0.0;
  double end = 0.0;
};

}  // namespace hevctl::sim
