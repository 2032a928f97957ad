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
#include <optional>
#include <stdexcept>
#include <string>

#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/exponential_step.h"
#include "hevctl/sim/loop_support.h"

namespace hevctl::sim {

namespace {

using plant::HevModel;

constexpr int kQuadrature = HevModel::kStateSize;                 // first quadrature index
constexpr int kPosition = kQuadrature + MetricQuadrature::kSize;  // travelled distance, m
constexpr int kStates = kPosition + 1;
constexpr double kTwelfth = 1.0 / 12.0;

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

// A cubic c0 + c1 s + c2 s² + c3 s³ on s ∈ [0, 1]: the Hermite interpolant of (y0, d0) and
// (y1, d1), d the derivative times the sample period.
struct Cubic {
  double c0, c1, c2, c3;
  static Cubic hermite(double y0, double d0, double y1, double d1) {
    return {y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1};
  }
  double operator()(double s) const { return ((c3 * s + c2) * s + c1) * s + c0; }
  double slope(double s) const { return (3.0 * c3 * s + 2.0 * c2) * s + c1; }
};

// Whether the cubic reaches `level` on [0, 1]: at an end or at an interior extremum on the
// other side of it from c(0).
bool reaches(const Cubic& c, double level) {
  const double y0 = c.c0 - level;
  // |c(s) − c(0)| <= |c1| + |c2| + |c3| on [0, 1]: most samples are far from both faces.
  if (std::abs(y0) > std::abs(c.c1) + std::abs(c.c2) + std::abs(c.c3)) return false;
  const auto other_side = [&](double y) { return y == 0.0 || (y < 0.0) != (y0 < 0.0); };
  if (y0 == 0.0 || other_side(c(1.0) - level)) return true;
  // c'(s) = c1 + 2 c2 s + 3 c3 s² = 0.
  const double a = 3.0 * c.c3;
  const double b = 2.0 * c.c2;
  const double d = b * b - 4.0 * a * c.c1;
  if (a == 0.0) {
    if (b == 0.0) return false;
    const double s = -c.c1 / b;
    return s > 0.0 && s < 1.0 && other_side(c(s) - level);
  }
  if (d < 0.0) return false;
  const double q = -0.5 * (b + std::copysign(std::sqrt(d), b));
  for (const double s : {q / a, q != 0.0 ? c.c1 / q : -1.0}) {
    if (s > 0.0 && s < 1.0 && other_side(c(s) - level)) return true;
  }
  return false;
}

// The root in (0, 1) of f, given f(0) f(1) < 0: bisection to the last bit (a zero crossing
// inside a sample is rare enough).
template <class F>
double bracketed_root(const F& f, double f0) {
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 60 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if ((fm < 0.0) == (f0 < 0.0)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// ∫|e|, ∫e², ∫t|e| over the sample [t_k, t_k + h] for e(s) a cubic: exact from its moments
// when e keeps its sign at the ends, else 3-point Gauss–Legendre on each piece between the
// zero crossing (exact for |e| and t|e|, O(h^7) for e²). (Two crossings inside one sample
// are not seen.)
void error_integrals(const Cubic& e, double t_k, double h, double* q) {
  const auto piece = [&](double a, double b) {
    constexpr double kNode = 0.77459666924148337704;  // √(3/5)
    const double mid = 0.5 * (a + b);
    const double half = 0.5 * (b - a);
    const std::array<double, 3> s = {mid - half * kNode, mid, mid + half * kNode};
    const std::array<double, 3> w = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    for (std::size_t i = 0; i < 3; ++i) {
      const double v = e(s[i]);
      const double wh = w[i] * half * h;
      q[MetricQuadrature::kIae] += wh * std::abs(v);
      q[MetricQuadrature::kIse] += wh * v * v;
      q[MetricQuadrature::kItae] += wh * (t_k + s[i] * h) * std::abs(v);
    }
  };
  const double e0 = e.c0;
  const double e1 = e(1.0);
  if (e0 * e1 < 0.0) {
    const double root = bracketed_root(e, e0);
    piece(0.0, root);
    piece(root, 1.0);
  } else {
    // One sign: the moments of the cubic in closed form, ∫|e| = |∫e|, ∫t|e| = |∫t e| (t >= 0).
    // (Reciprocals as constants: a division costs several multiplications' time, and this runs
    // at every sample.)
    constexpr double kThird = 1.0 / 3.0;
    constexpr double kFifth = 1.0 / 5.0;
    constexpr double kSeventh = 1.0 / 7.0;
    const double m0 = e.c0 + 0.5 * e.c1 + kThird * e.c2 + 0.25 * e.c3;
    const double m1 = 0.5 * e.c0 + kThird * e.c1 + 0.25 * e.c2 + kFifth * e.c3;
    const double sq = e.c0 * e.c0 + e.c0 * e.c1 + kThird * (2.0 * e.c0 * e.c2 + e.c1 * e.c1) +
                      0.5 * (e.c0 * e.c3 + e.c1 * e.c2) +
                      kFifth * (2.0 * e.c1 * e.c3 + e.c2 * e.c2) + kThird * (e.c2 * e.c3) +
                      kSeventh * (e.c3 * e.c3);
    q[MetricQuadrature::kIae] += h * std::abs(m0);
    q[MetricQuadrature::kIse] += h * sq;
    q[MetricQuadrature::kItae] += h * std::abs(t_k * m0 + h * m1);
  }
}

}  // namespace

ClosedLoopResult detail::simulate_sampled(const plant::HevModel& model, const LoopLaws& laws,
                                          const ReferenceProfile& reference,
                                          const GradeProfile& grade,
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
  try {
    if (laws.speed != nullptr) laws.speed->reset(start.inits.speed);
    if (laws.throttle != nullptr) laws.throttle->reset(start.inits.throttle);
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

  // ClosedLoopOptions::exponential_plant: the state lives here; the integrator takes the
  // samples the exponential step leaves to it (reinit at each).
  const bool exp_path = options.exponential_plant && speed_loop && constant_grade;
  std::optional<detail::ExponentialPlantStep> expo;
  if (exp_path) expo.emplace(model, h, brake.stiction_time);
  std::array<double, kStates> xs = x0;
  // The plant at the last three sample instants, newest at hist[head].
  std::array<detail::ExponentialPlantStep::Sample, 3> hist{};
  int head = 0;
  int hist_count = 0;
  const auto push_history = [&](const detail::ExponentialPlantStep::Sample& sample) {
    head = head == 0 ? 2 : head - 1;
    hist[static_cast<std::size_t>(head)] = sample;
    hist_count = std::min(hist_count + 1, 3);
  };
  OdeCounters exp_work;
  if (exp_path) push_history(expo->evaluate(xs.data(), trig));

  // Samples to the next logged one: k % log_every == 0, without a division each sample.
  int log_countdown = 1;
  const auto clock_start = std::chrono::steady_clock::now();
  for (long k = 0; k <= samples; ++k) {
    const double tk = static_cast<double>(k) * h;
    const std::span<const double> x =
        exp_path ? std::span<const double>(xs.data(), kStates) : integrator.state();
    const double v = x[HevModel::kSpeed];
    const double theta = x[HevModel::kAngle];
    const double r = reference.value(tk, sample_hint);
    const double r_rate = reference.derivative(tk, sample_hint);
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
          theta_ref = laws.speed->update({tk, r, v, r_rate});
          e_a = laws.throttle->update(
              {tk, brake_model ? std::max(theta_ref, 0.0) : theta_ref, theta});
        }
        if (brake_model) brake_use = std::clamp(-theta_ref / brake.demand_span, 0.0, 1.0);
        break;
      case LoopTopology::kSingle:
        if (holding) {
          brake_use = 1.0;  // e_a = 0: the return spring holds the throttle on its closed stop
        } else {
          e_a = laws.speed->update({tk, r, v, r_rate});
        }
        break;
      case LoopTopology::kThrottleOnly:
        theta_ref = r;
        e_a = laws.throttle->update({tk, r, theta});
        break;
    }
    if (options.on_sample) options.on_sample(tk, x, holding ? nullptr : laws.speed);
    if (--log_countdown == 0 || k == samples) {
      log_countdown = options.log_every;
      result.trajectory.push_back({tk, speed_loop ? r : 0.0, v, theta_ref, theta,
                                   x[HevModel::kCurrent], e_a, x[HevModel::kForce],
                                   grade.beta(tk, x[kPosition])});
    }
    result.t_end = tk;
    if (k == samples) break;
    held_brake = brake_use * brake.max_deceleration;
    if (brake_use > 0.0) result.braking_time_s += h;
    const std::array<double, 2> held{e_a, held_brake};
    const bool changed = !exp_path && hold.update(held);
    held_voltage = e_a;
    const double t_next = static_cast<double>(k + 1) * h;
    linear_k =
        reference.piecewise_linear() && reference.next_breakpoint(tk, breakpoint_hint) >= t_next;
    if (linear_k) {
      t_k = tk;
      r_k = r;
      slope_k = r_rate;
    }
    // A kink of the reference at t_k (within half a sample): restart so no step spans it.
    // (The exponential path reinitializes the integrator for each sample it leaves to it.)
    const bool at_breakpoint =
        !exp_path && reference.next_breakpoint(tk - 0.5 * h, breakpoint_hint_back) <= tk + 0.5 * h;
    bool stepped = false;
    if (exp_path && hist_count == 3 && linear_k) {
      using Step = detail::ExponentialPlantStep;
      const int mode = static_cast<int>(
          model.throttle().stop_contact(xs[HevModel::kAngle], xs[HevModel::kRate]));
      const auto older = [](int i) { return i == 2 ? 0 : i + 1; };
      const Step::Sample& s0 = hist[static_cast<std::size_t>(head)];
      const Step::Sample& s1 = hist[static_cast<std::size_t>(older(head))];
      const Step::Sample& s2 = hist[static_cast<std::size_t>(older(older(head)))];
      std::array<double, HevModel::kStateSize> xn{};
      const bool within = expo->step(s0, s1, s2, mode, e_a, held_brake, options.integrator.erk.rtol,
                                     options.integrator.erk.atol, xn.data());
      // θ's cubic Hermite interpolant over the sample must not reach a stop's face (0, where
      // also √θ has its kink, or π/2) unless it stays in the same contact: a contact that
      // begins or ends inside the sample, or √θ's kink, is the integrator's.
      const Cubic angle = Cubic::hermite(xs[HevModel::kAngle], h * xs[HevModel::kRate],
                                         xn[HevModel::kAngle], h * xn[HevModel::kRate]);
      // (reaches()'s own first test, for both faces at once: most samples are far from both.)
      const double reach = std::abs(angle.c1) + std::abs(angle.c2) + std::abs(angle.c3);
      const bool near_face = std::abs(angle.c0 - plant::ThrottleModel::kClosedAngle) <= reach ||
                             std::abs(angle.c0 - plant::ThrottleModel::kOpenAngle) <= reach;
      bool accept = within &&
                    static_cast<int>(model.throttle().stop_contact(xn[HevModel::kAngle],
                                                                   xn[HevModel::kRate])) == mode &&
                    !(near_face && (reaches(angle, plant::ThrottleModel::kClosedAngle) ||
                                    reaches(angle, plant::ThrottleModel::kOpenAngle)));
      Step::Sample s_end;
      if (accept) {
        // The brake's clamp (a kink of N) on one side over the history and the step.
        s_end = expo->evaluate(xn.data(), trig);
        const int side = Step::brake_side(s0, held_brake);
        accept = Step::brake_side(s1, held_brake) == side &&
                 Step::brake_side(s2, held_brake) == side &&
                 Step::brake_side(s_end, held_brake) == side;
      }
      if (accept) {
        const double a0 = Step::speed_rate(s0, held_brake);
        const double a1 = Step::speed_rate(s_end, held_brake);
        push_history(s_end);
        double* q = xs.data() + kQuadrature;
        const Cubic speed =
            Cubic::hermite(xs[HevModel::kSpeed], h * a0, xn[HevModel::kSpeed], h * a1);
        // e = r − V with r linear over the sample.
        const Cubic e{r - speed.c0, slope_k * h - speed.c1, -speed.c2, -speed.c3};
        error_integrals(e, tk, h, q);
        q[MetricQuadrature::kEffortAbs] += h * std::abs(e_a);
        q[MetricQuadrature::kEffortSq] += h * e_a * e_a;
        const double th0 = xs[HevModel::kAngle];
        const double th1 = xn[HevModel::kAngle];
        if (xs[HevModel::kRate] * xn[HevModel::kRate] < 0.0) {
          const double s = bracketed_root([&](double u) { return angle.slope(u); }, angle.c1);
          const double th_turn = angle(s);
          q[MetricQuadrature::kThrottleTravel] += std::abs(th_turn - th0) + std::abs(th1 - th_turn);
        } else {
          q[MetricQuadrature::kThrottleTravel] += std::abs(th1 - th0);
        }
        xs[kPosition] +=
            h * 0.5 * (xs[HevModel::kSpeed] + xn[HevModel::kSpeed]) + h * h * (a0 - a1) * kTwelfth;
        std::copy(xn.begin(), xn.end(), xs.begin());
        ++exp_work.steps;
        ++exp_work.rhs_evals;
        stepped = true;
      }
    }
    if (!stepped) {
      if (exp_path) {
        integrator.reinit(tk, xs);
      } else if (k > 0 && (InputHold::needs_restart(options.restart, changed) || at_breakpoint)) {
        integrator.restart();
      }
      const OdeResult step = integrator.advance_to(rhs, t_next);
      if (!step.ok()) {
        detail::solver_failed(step, result);
        break;
      }
      if (exp_path) {
        const std::span<const double> xi = integrator.state();
        std::copy(xi.begin(), xi.end(), xs.begin());
        push_history(expo->evaluate(xs.data(), trig));
        ++exp_work.rhs_evals;
      }
    }
    // On the exponential path the plant's states decide (the quadratures and the distance
    // are sums of their finite functions): a step it took has them finite (step() tests
    // that); after the integrator's, they are tested inline first (v − v is 0 for a finite v).
    if (stepped && std::abs(xs[HevModel::kSpeed]) <= options.divergence_speed) continue;
    if (exp_path) {
      double zero = 0.0;
      for (int i = 0; i < HevModel::kStateSize; ++i) zero += xs[i] - xs[i];
      if (zero == 0.0 && std::abs(xs[HevModel::kSpeed]) <= options.divergence_speed) continue;
    }
    if (detail::diverged(exp_path ? std::span<const double>(xs.data(), HevModel::kStateSize)
                                  : integrator.state(),
                         t_next, options.divergence_speed, result)) {
      break;
    }
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  result.exponential_steps = exp_work.steps;
  OdeCounters counters = integrator.counters();
  counters.steps += exp_work.steps;
  counters.rhs_evals += exp_work.rhs_evals;
  const std::span<const double> x_end =
      exp_path ? std::span<const double>(xs.data(), kStates) : integrator.state();
  detail::finish(result, x_end, MetricQuadrature::metrics(x_end.data() + kQuadrature), counters,
                 reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

}  // namespace hevctl::sim
