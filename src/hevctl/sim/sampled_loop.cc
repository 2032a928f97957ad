// SPDX-License-Identifier: GPL-3.0-or-later
// The sampled-data realization of the loop: every law updated at t_k = k h, e_a held.
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/loop_support.h"

namespace hevctl::sim {

namespace {

using plant::HevModel;

constexpr int kQuadrature = HevModel::kStateSize;                 // first quadrature index
constexpr int kPosition = kQuadrature + MetricQuadrature::kSize;  // travelled distance, m
constexpr int kStates = kPosition + 1;

// Whether the plant part of two states has the same bits (-0.0 and NaN payloads included: the
// right-hand side's memo must see the very state it was computed at).
bool same_bits(const double* a, const double* b) {
  for (int i = 0; i < HevModel::kStateSize; ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

void check_period(const control::Controller* law, double h) {
  if (law == nullptr) return;
  const double p = law->sample_period();
  if (std::abs(p - h) > 1e-12 * h) {
    throw std::invalid_argument("the " + law->name() + " controller was discretized at " +
                                std::to_string(p) + " s but the loop samples every " +
                                std::to_string(h) + " s");
  }
}

}  // namespace

ClosedLoopResult simulate_loop(const plant::HevModel& model, const LoopLaws& laws,
                               const ReferenceProfile& reference, const GradeProfile& grade,
                               const ClosedLoopOptions& options) {
  detail::check_options(options);
  const LoopTopology topology = topology_of(laws.speed, laws.throttle);
  const double h = options.sample_period;
  check_period(laws.speed, h);
  check_period(laws.throttle, h);
  const bool speed_loop = topology != LoopTopology::kThrottleOnly;
  ClosedLoopResult result;

  detail::LoopStart start;
  if (!detail::initial_state(model, reference, grade, options.start, topology, start, result)) {
    return result;
  }
  std::array<double, kStates> x0{};
  for (int i = 0; i < HevModel::kStateSize; ++i) x0[i] = start.plant[static_cast<std::size_t>(i)];
  const detail::LawInits inits = detail::law_inits(topology, reference, start, options.start);
  try {
    if (laws.speed != nullptr) laws.speed->reset(inits.speed);
    if (laws.throttle != nullptr) laws.throttle->reset(inits.throttle);
  } catch (const std::invalid_argument& e) {
    // A bumpless start at a trim whose control lies beyond a law's limits (a Table 1 corner
    // that needs more than the supply voltage to hold the speed): the run cannot start there.
    if (options.start != StartMode::kSteady) throw;
    detail::infeasible_law_start(e, result);
    return result;
  }

  const long samples = std::lround(options.t_final / h);
  result.trajectory.reserve(static_cast<std::size_t>(samples / options.log_every + 2));
  Integrator integrator(kStates, 0.0, x0, options.integrator);
  InputHold hold(2);  // e_a and the brake's a_b u_b
  double held_voltage = 0.0;
  // The friction brake (BrakeOptions): the deceleration capacity a_b u_b held over the sample
  // (0: released), and whether the standstill hold is on.
  const BrakeOptions& brake = options.brake;
  const bool brake_model = brake.enabled && speed_loop;
  double held_brake = 0.0;
  bool holding = false;
  const int output_index = speed_loop ? HevModel::kSpeed : HevModel::kAngle;

  plant::GradeTrig trig;  // sin β, cos β: recomputed only when the grade changes
  // A constant grade is set once; a piecewise-linear reference is linear inside a sample
  // interval without a breakpoint, r(t) = r_k + r'_k (t − t_k): the right-hand side then
  // looks neither up.
  const bool constant_grade = grade.knots().size() == 1;
  if (constant_grade) trig.set(grade.knot_values_rad().front());
  double r_k = 0.0;
  double slope_k = 0.0;
  double t_k = 0.0;
  bool linear_k = false;
  // Search hints of the reference's segment and next breakpoint (the sample instants increase):
  // the sample loop's lookups, the right-hand side's, and the breakpoint half a sample back.
  std::size_t sample_hint = 0;
  std::size_t rhs_hint = 0;
  std::size_t breakpoint_hint = 0;
  std::size_t breakpoint_hint_back = 0;
  // The plant's derivative at the last state the right-hand side saw, and under which e_a and
  // grade. A sample's first evaluation is at the state of the previous step's last stage,
  // under a new held e_a: the terms e_a does not enter are taken from there (copied to the
  // bit) and di_a/dt is recomputed.
  std::array<double, HevModel::kStateSize> memo_x{};
  std::array<double, HevModel::kStateSize> memo_dx{};
  double memo_e_a = 0.0;
  double memo_beta = std::numeric_limits<double>::quiet_NaN();  // no evaluation yet
  constexpr std::size_t kPlantBytes = sizeof(double) * HevModel::kStateSize;
  auto rhs = [&](double t, const double* x, double* dx) {
    if (!constant_grade) trig.set(grade.beta(t, x[kPosition]));
    if (trig.beta() == memo_beta && same_bits(x, memo_x.data())) {
      std::memcpy(dx, memo_dx.data(), kPlantBytes);
      if (held_voltage != memo_e_a) {
        dx[HevModel::kCurrent] = model.throttle().current_rate(x, held_voltage);
      }
    } else {
      model.derivatives(x, held_voltage, trig, dx);
      std::memcpy(memo_x.data(), x, kPlantBytes);
      std::memcpy(memo_dx.data(), dx, kPlantBytes);
      memo_e_a = held_voltage;
      memo_beta = trig.beta();
    }
    if (held_brake > 0.0) {
      dx[HevModel::kSpeed] -= brake_deceleration(dx[HevModel::kSpeed], x[HevModel::kSpeed],
                                                 held_brake, brake.stiction_time);
    }
    const double r = linear_k ? r_k + slope_k * (t - t_k) : reference.value(t, rhs_hint);
    const double e = r - x[output_index];
    MetricQuadrature::derivatives(t, e, held_voltage, x[HevModel::kRate], dx + kQuadrature);
    dx[kPosition] = x[HevModel::kSpeed];
  };

  const auto clock_start = std::chrono::steady_clock::now();
  for (long k = 0; k <= samples; ++k) {
    const double tk = static_cast<double>(k) * h;
    const std::span<const double> x = integrator.state();
    const double v = x[HevModel::kSpeed];
    const double theta = x[HevModel::kAngle];
    const double r = reference.value(tk, sample_hint);
    double theta_ref = std::numeric_limits<double>::quiet_NaN();
    double e_a = 0.0;
    double brake_use = 0.0;  // u_b
    if (brake_model) {
      const bool hold_now = r <= 0.0 && std::abs(v) < brake.hold_speed;
      if (hold_now && !holding) ++result.brake_holds;
      // Drive-off: the speed law starts afresh, as from a standing start.
      if (!hold_now && holding) laws.speed->reset({tk, r, v, 0.0, false});
      holding = hold_now;
    }
    switch (topology) {
      case LoopTopology::kCascade:
        if (holding) {
          theta_ref = -brake.demand_span;
          e_a = laws.throttle->update({tk, 0.0, theta});
        } else {
          theta_ref = laws.speed->update({tk, r, v, reference.derivative(tk, sample_hint)});
          e_a = laws.throttle->update(
              {tk, brake_model ? std::max(theta_ref, 0.0) : theta_ref, theta});
        }
        if (brake_model) brake_use = std::clamp(-theta_ref / brake.demand_span, 0.0, 1.0);
        break;
      case LoopTopology::kSingle:
        if (holding) {
          brake_use = 1.0;  // e_a = 0: the return spring holds the throttle on its closed stop
        } else {
          e_a = laws.speed->update({tk, r, v, reference.derivative(tk, sample_hint)});
        }
        break;
      case LoopTopology::kThrottleOnly:
        theta_ref = r;
        e_a = laws.throttle->update({tk, r, theta});
        break;
    }
    if (options.on_sample) options.on_sample(tk, x, holding ? nullptr : laws.speed);
    if (k % options.log_every == 0 || k == samples) {
      result.trajectory.push_back({tk, speed_loop ? r : 0.0, v, theta_ref, theta,
                                   x[HevModel::kCurrent], e_a, x[HevModel::kForce],
                                   grade.beta(tk, x[kPosition])});
    }
    result.t_end = tk;
    if (k == samples) break;
    held_brake = brake_use * brake.max_deceleration;
    if (brake_use > 0.0) result.braking_time_s += h;
    const std::array<double, 2> held{e_a, held_brake};
    const bool changed = hold.update(held);
    held_voltage = e_a;
    const double t_next = static_cast<double>(k + 1) * h;
    linear_k =
        reference.piecewise_linear() && reference.next_breakpoint(tk, breakpoint_hint) >= t_next;
    if (linear_k) {
      t_k = tk;
      r_k = r;
      slope_k = reference.derivative(tk, sample_hint);
    }
    // A kink of the reference at t_k (within half a sample): restart so no step spans it.
    const bool at_breakpoint =
        reference.next_breakpoint(tk - 0.5 * h, breakpoint_hint_back) <= tk + 0.5 * h;
    if (k > 0 && (InputHold::needs_restart(options.restart, changed) || at_breakpoint)) {
      integrator.restart();
    }
    const OdeResult step = integrator.advance_to(rhs, t_next);
    if (!step.ok()) {
      detail::solver_failed(step, result);
      break;
    }
    if (detail::diverged(integrator.state(), t_next, options.divergence_speed, result)) break;
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  detail::finish(result, integrator.state(),
                 MetricQuadrature::metrics(integrator.state().data() + kQuadrature),
                 integrator.counters(), reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

}  // namespace hevctl::sim
