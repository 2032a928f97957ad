// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Integration of dx/dt = f(t, x), x ∈ Rⁿ, for sampled-data simulation: an input held
// constant between sample instants t_k (zero-order hold), the plant integrated from t_k to
// t_{k+1}, the integrator restarted where the input jumps.
//
// Three integrators with one interface (ode_core.h), one per file in sim/ode/ as in Drake's
// systems/analysis:
// - CvodeIntegrator (cvode.h): SUNDIALS CVODE's BDF, for stiff systems;
// - ErkIntegrator (erk.h): Boost.Odeint's Dormand–Prince 5(4), and hevctl's own
//   Bogacki–Shampine 3(2) step (Odeint's `explicit_error_generic_rk` arithmetic with the pair's
//   tableau), with hevctl's step control and event location;
// - Rk4Integrator (rk4.h): classical fixed-step RK4 with its continuous extension;
// and sim::Integrator, the one a caller picks by IntegratorMethod.
//
// The right-hand side is passed to every advance_to() call, as in boost::odeint, so the
// integrator never holds a reference to a callable that may have died; the caller may pass a
// different callable (a new held input) on each call. Nothing here allocates after
// construction on the success path: not advance_to(), restart(), reinit(), dense() or
// counters() (sim/test/ode_alloc_test.cc counts every malloc to check it).

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hevctl/sim/ode/cvode.h"
#include "hevctl/sim/ode/erk.h"
#include "hevctl/sim/ode/ode_core.h"
#include "hevctl/sim/ode/rk4.h"

namespace hevctl::sim {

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
