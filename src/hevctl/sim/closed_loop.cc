// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/closed_loop.h"

#include <array>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hevctl::sim {

namespace {

using plant::HevModel;

constexpr int kQuadrature = HevModel::kStateSize;                 // first quadrature index
constexpr int kPosition = kQuadrature + MetricQuadrature::kSize;  // travelled distance, m
constexpr int kStates = kPosition + 1;

std::string state_text(std::span<const double> x) {
  std::ostringstream os;
  os.precision(6);
  const auto& names = HevModel::state_names();
  for (int i = 0; i < HevModel::kStateSize && i < static_cast<int>(x.size()); ++i) {
    os << (i ? ", " : "") << names[static_cast<std::size_t>(i)] << " = "
       << x[static_cast<std::size_t>(i)];
  }
  return os.str();
}

// Sets a solver-failure status with the time and state where it happened.
void solver_failed(const OdeResult& step, ClosedLoopResult& result) {
  result.status = RunStatus::kSolverFailure;
  std::ostringstream msg;
  msg << "solver failure (" << step.flag_name << ") at t = " << step.t << " s: " << step.message
      << "; state " << state_text(step.state);
  result.message = msg.str();
  result.t_end = step.t;
}

// A non-finite state or |V| above the limit stops the run as diverged.
bool diverged(std::span<const double> x, double t, double speed_limit, ClosedLoopResult& result) {
  bool finite = true;
  for (double value : x) finite = finite && std::isfinite(value);
  if (finite && std::abs(x[HevModel::kSpeed]) <= speed_limit) return false;
  result.status = RunStatus::kDiverged;
  std::ostringstream msg;
  msg << "the state diverged at t = " << t << " s: " << state_text(x);
  result.message = msg.str();
  result.t_end = t;
  return true;
}

void check_options(const ClosedLoopOptions& options) {
  const double h = options.sample_period;
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument("sample period must be positive, got " + std::to_string(h));
  }
  if (!(options.t_final >= h) || !std::isfinite(options.t_final)) {
    throw std::invalid_argument("t_final must be at least one sample period, got " +
                                std::to_string(options.t_final));
  }
  if (options.log_every < 1) {
    throw std::invalid_argument("log_every must be >= 1, got " + std::to_string(options.log_every));
  }
}

// The plant part of the initial state (x[0..4]), and the θ and e_a a steady start holds.
// Returns false (with the status set) when a steady start has no trim.
bool initial_state(const HevModel& model, const ReferenceProfile& reference,
                   const GradeProfile& grade, StartMode start, bool speed_loop, double* x,
                   double& theta_init, double& ea_init, ClosedLoopResult& result) {
  const double r0 = reference.value(0.0);
  if (start == StartMode::kSteady && speed_loop) {
    result.start_trim = plant::trim(model, r0, grade.beta(0.0, 0.0));
    if (!result.start_trim.feasible()) {
      result.status = RunStatus::kInfeasibleStart;
      result.message = "no steady state to start from: " + result.start_trim.message;
      return false;
    }
    for (int i = 0; i < HevModel::kStateSize; ++i)
      x[i] = result.start_trim.state[static_cast<std::size_t>(i)];
    theta_init = result.start_trim.state[HevModel::kAngle];
    ea_init = result.start_trim.input.e_a;
  } else if (start == StartMode::kSteady) {
    const auto hold = model.throttle().hold(r0);
    x[HevModel::kAngle] = r0;
    x[HevModel::kCurrent] = hold.i_a;
    theta_init = r0;
    ea_init = hold.e_a;
  }
  return true;
}

// Metrics from the final state and the trajectory.
void finish(ClosedLoopResult& result, const Integrator& integrator,
            const ReferenceProfile& reference, int output_index, bool speed_loop, double v0) {
  const std::span<const double> xf = integrator.state();
  result.integral = MetricQuadrature::metrics(xf.data() + kQuadrature);
  result.final_error = reference.value(result.t_end) - xf[static_cast<std::size_t>(output_index)];
  result.counters = integrator.counters();
  if (!speed_loop) {
    result.step.status = StepMetricsStatus::kNoData;
    result.step.message = "step metrics are defined for the speed loop only";
    return;
  }
  try {
    result.step = step_metrics(result.trajectory, first_step_window(reference, 0.0, v0));
  } catch (const std::invalid_argument& e) {
    result.step.status = StepMetricsStatus::kNoData;
    result.step.message = e.what();
  }
}

}  // namespace

std::string_view to_string(StartMode mode) {
  return mode == StartMode::kSteady ? "steady" : "standing";
}

StartMode start_mode_from_string(std::string_view name) {
  if (name == "steady") return StartMode::kSteady;
  if (name == "standing") return StartMode::kStanding;
  throw std::invalid_argument("unknown start mode '" + std::string(name) +
                              "'; expected steady or standing");
}

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kInfeasibleStart:
      return "infeasible-start";
    case RunStatus::kSolverFailure:
      return "solver-failure";
    case RunStatus::kDiverged:
      return "diverged";
  }
  return "unknown";
}

ClosedLoopResult simulate_cascade(const plant::HevModel& model, control::Controller* outer,
                                  control::Controller& inner, const ReferenceProfile& reference,
                                  const GradeProfile& grade, const ClosedLoopOptions& options) {
  check_options(options);
  const double h = options.sample_period;
  const bool speed_loop = outer != nullptr;
  ClosedLoopResult result;

  std::array<double, kStates> x0{};
  double theta_init = 0.0;
  double ea_init = 0.0;
  const double r0 = reference.value(0.0);
  if (!initial_state(model, reference, grade, options.start, speed_loop, x0.data(), theta_init,
                     ea_init, result)) {
    return result;
  }
  // A steady start is bumpless (the controllers reproduce the trim's θ and e_a); a standing
  // start switches them on with zero integrators.
  const bool bumpless = options.start == StartMode::kSteady;
  if (speed_loop) {
    outer->reset({0.0, r0, x0[HevModel::kSpeed], theta_init, bumpless});
    inner.reset({0.0, theta_init, x0[HevModel::kAngle], ea_init, bumpless});
  } else {
    inner.reset({0.0, r0, x0[HevModel::kAngle], ea_init, bumpless});
  }

  const long samples = std::lround(options.t_final / h);
  result.trajectory.reserve(static_cast<std::size_t>(samples / options.log_every + 2));
  Integrator integrator(kStates, 0.0, x0, options.integrator);
  InputHold hold(1);
  double held_voltage = 0.0;
  const int output_index = speed_loop ? HevModel::kSpeed : HevModel::kAngle;

  auto rhs = [&](double t, const double* x, double* dx) {
    const double beta = grade.beta(t, x[kPosition]);
    model.derivatives(x, plant::HevInput{held_voltage, beta}, dx);
    const double e = reference.value(t) - x[output_index];
    MetricQuadrature::derivatives(t, e, held_voltage, x[HevModel::kRate], dx + kQuadrature);
    dx[kPosition] = x[HevModel::kSpeed];
  };

  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k <= samples; ++k) {
    const double tk = static_cast<double>(k) * h;
    const std::span<const double> x = integrator.state();
    const double v = x[HevModel::kSpeed];
    const double theta = x[HevModel::kAngle];
    const double r = reference.value(tk);
    double theta_ref = r;
    if (speed_loop) theta_ref = outer->update({tk, r, v, reference.derivative(tk)});
    const double e_a = inner.update({tk, theta_ref, theta});
    if (options.on_sample) options.on_sample(tk, x, speed_loop ? outer : nullptr);
    if (k % options.log_every == 0 || k == samples) {
      result.trajectory.push_back({tk, speed_loop ? r : 0.0, v, theta_ref, theta,
                                   x[HevModel::kCurrent], e_a, x[HevModel::kForce],
                                   grade.beta(tk, x[kPosition])});
    }
    result.t_end = tk;
    if (k == samples) break;
    const bool changed = hold.update(std::span<const double>(&e_a, 1));
    held_voltage = e_a;
    const double t_next = static_cast<double>(k + 1) * h;
    // A kink of the reference at t_k (within half a sample): restart so no step spans it.
    const bool at_breakpoint = reference.next_breakpoint(tk - 0.5 * h) <= tk + 0.5 * h;
    if (k > 0 && (InputHold::needs_restart(options.restart, changed) || at_breakpoint)) {
      integrator.restart();
    }
    const OdeResult step = integrator.advance_to(rhs, t_next);
    if (!step.ok()) {
      solver_failed(step, result);
      break;
    }
    const std::span<const double> xn = integrator.state();
    if (diverged(xn, t_next, options.divergence_speed, result)) break;
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  finish(result, integrator, reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

namespace {

// Continuous PID law with the controller's anti-windup (see the header). Tf = 0: no D term.
struct ContinuousPid {
  double kp, ki, kd, tf, tt, lo, hi;
  control::AntiWindup anti_windup;
  explicit ContinuousPid(const control::PidController& c)
      : kp(c.gains().kp),
        ki(c.gains().ki),
        kd(c.gains().kd),
        tf(c.filter_time_constant()),
        tt(c.tracking_time_constant()),
        lo(c.parameters().u_min),
        hi(c.parameters().u_max),
        anti_windup(c.parameters().anti_windup) {}
  // Returns the saturated output; writes dI and dx_f.
  double evaluate(double e, double integral, double filter, double* d_integral,
                  double* d_filter) const {
    const double derivative = (kd > 0.0 && tf > 0.0) ? kd / tf * (e - filter) : 0.0;
    const double v = kp * e + integral + derivative;
    const double u = std::min(std::max(v, lo), hi);
    if (anti_windup == control::AntiWindup::kClamping) {
      // Conditional integration: stop while saturated and the error drives further out.
      const bool pushing_out = (v > hi && e > 0.0) || (v < lo && e < 0.0);
      *d_integral = pushing_out ? 0.0 : ki * e;
    } else if (anti_windup == control::AntiWindup::kBackCalculation && std::isfinite(tt) &&
               tt > 0.0) {
      *d_integral = ki * e + (u - v) / tt;
    } else {
      *d_integral = ki * e;
    }
    *d_filter = (kd > 0.0 && tf > 0.0) ? (e - filter) / tf : 0.0;
    return u;
  }
};

// Thrown by the step observer to stop a diverging run (the status is set before).
struct DivergedRun {};

constexpr int kOuterI = kPosition + 1;
constexpr int kOuterF = kPosition + 2;
constexpr int kInnerI = kPosition + 3;
constexpr int kContinuousStates = kPosition + 4;

}  // namespace

ClosedLoopResult simulate_cascade_continuous(const plant::HevModel& model,
                                             const control::PidController* outer,
                                             const control::PidController& inner,
                                             const ReferenceProfile& reference,
                                             const GradeProfile& grade,
                                             const ClosedLoopOptions& options) {
  check_options(options);
  const double h = options.sample_period;
  const bool speed_loop = outer != nullptr;
  const ContinuousPid inner_law(inner);
  const ContinuousPid outer_law = speed_loop ? ContinuousPid(*outer) : ContinuousPid(inner);
  ClosedLoopResult result;
  std::array<double, kContinuousStates> x0{};
  double theta_init = 0.0;
  double ea_init = 0.0;
  if (!initial_state(model, reference, grade, options.start, speed_loop, x0.data(), theta_init,
                     ea_init, result)) {
    return result;
  }
  x0[kOuterI] = speed_loop && options.start == StartMode::kSteady ? theta_init : 0.0;
  x0[kInnerI] = options.start == StartMode::kSteady ? ea_init : 0.0;
  const int output_index = speed_loop ? HevModel::kSpeed : HevModel::kAngle;

  // The control laws as functions of the state (no hidden state: the controllers' integrators
  // are ODE states).
  auto laws = [&](double t, const double* x, double* d_outer_i, double* d_outer_f,
                  double* d_inner_i, double* theta_ref, double* e_a) {
    const double r = reference.value(t);
    *theta_ref = r;
    *d_outer_i = 0.0;
    *d_outer_f = 0.0;
    if (speed_loop) {
      *theta_ref =
          outer_law.evaluate(r - x[HevModel::kSpeed], x[kOuterI], x[kOuterF], d_outer_i, d_outer_f);
    }
    double inner_filter_rate = 0.0;  // the inner PI has no D term
    *e_a = inner_law.evaluate(*theta_ref - x[HevModel::kAngle], x[kInnerI], 0.0, d_inner_i,
                              &inner_filter_rate);
  };
  auto rhs = [&](double t, const double* x, double* dx) {
    double theta_ref = 0.0;
    double e_a = 0.0;
    laws(t, x, &dx[kOuterI], &dx[kOuterF], &dx[kInnerI], &theta_ref, &e_a);
    const double beta = grade.beta(t, x[kPosition]);
    model.derivatives(x, plant::HevInput{e_a, beta}, dx);
    const double e = reference.value(t) - x[output_index];
    MetricQuadrature::derivatives(t, e, e_a, x[HevModel::kRate], dx + kQuadrature);
    dx[kPosition] = x[HevModel::kSpeed];
  };

  const long samples = std::lround(options.t_final / h);
  result.trajectory.reserve(static_cast<std::size_t>(samples / options.log_every + 2));
  Integrator integrator(kContinuousStates, 0.0, x0, options.integrator);
  auto log_row = [&](double t, const double* x) {
    double rates[3] = {0.0, 0.0, 0.0};
    double theta_ref = 0.0;
    double e_a = 0.0;
    laws(t, x, &rates[0], &rates[1], &rates[2], &theta_ref, &e_a);
    result.trajectory.push_back({t, speed_loop ? reference.value(t) : 0.0, x[HevModel::kSpeed],
                                 theta_ref, x[HevModel::kAngle], x[HevModel::kCurrent], e_a,
                                 x[HevModel::kForce], grade.beta(t, x[kPosition])});
  };
  // Integrate from breakpoint to breakpoint of the reference (restarting at each: the
  // reference has a kink there) with no stop at the log instants: the rows are read off the
  // solver's dense output after every internal step (a stop at every row would cut CVODE's
  // steps short). The divergence test runs on every step.
  const double dt_log = h * options.log_every;
  long next_row = 1;  // row k is at min(k dt_log, t_final)
  std::array<double, kContinuousStates> dense_state{};
  auto observe = [&](double /*t_begin*/, double t_end) {
    const std::span<const double> xs = integrator.state();
    if (diverged(xs, t_end, options.divergence_speed, result)) throw DivergedRun{};
    while (true) {
      const double t_row = std::min(static_cast<double>(next_row) * dt_log, options.t_final);
      if (t_row > t_end * (1.0 + 1e-14)) break;
      integrator.dense(std::min(t_row, t_end), dense_state);
      log_row(t_row, dense_state.data());
      result.t_end = t_row;
      if (t_row >= options.t_final) break;
      ++next_row;
    }
  };
  const auto start = std::chrono::steady_clock::now();
  log_row(0.0, integrator.state().data());
  try {
    while (integrator.time() < options.t_final) {
      const double bp = reference.next_breakpoint(integrator.time());
      const double t_stop = std::min(bp, options.t_final);
      const OdeResult step = integrator.advance_to(rhs, t_stop, observe);
      if (!step.ok()) {
        solver_failed(step, result);
        break;
      }
      if (t_stop < options.t_final) integrator.restart();  // the reference has a kink here
    }
  } catch (const DivergedRun&) {
    // diverged() has set the status and message.
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  finish(result, integrator, reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

}  // namespace hevctl::sim
