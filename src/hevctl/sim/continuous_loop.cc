// SPDX-License-Identifier: GPL-3.0-or-later
// The continuous-time realization of the loop: the laws' states integrated with the plant.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/dense_quadrature.h"
#include "hevctl/sim/loop_modes.h"
#include "hevctl/sim/loop_support.h"

namespace hevctl::sim {

namespace {

using detail::kSurfaces;
using detail::LawChain;
using detail::LawValues;
using detail::LoopMode;
using plant::HevModel;

// Thrown by the step observer to stop a diverging run (the status is set before).
struct DivergedRun {};

// The loop's states: the plant's, the travelled distance, the laws' states, then (when
// integrating across the switches) the metric quadratures.
constexpr int kTravel = HevModel::kStateSize;
constexpr int kFirstLawState = kTravel + 1;
constexpr int kMaxLoopStates =
    kFirstLawState + detail::kMaxLaws * control::ContinuousLaw::kMaxStates;
constexpr int kMaxStates = kMaxLoopStates + MetricQuadrature::kSize;

const control::ContinuousLaw& continuous_law_of(const control::Controller& c) {
  const control::ContinuousLaw* law = c.continuous_law();
  if (law == nullptr) {
    throw std::invalid_argument("the " + c.name() +
                                " controller has no continuous-time realization (the "
                                "self-tuning fuzzy PID and the SM-MRAS run sampled only, and a "
                                "PID needs a derivative filter Tf > 0); use the sampled loop");
  }
  const int n = law->continuous_state_size();
  if (n < 0 || n > control::ContinuousLaw::kMaxStates) {
    throw std::invalid_argument("the " + c.name() + " controller has " + std::to_string(n) +
                                " continuous states; at most " +
                                std::to_string(control::ContinuousLaw::kMaxStates) +
                                " are supported");
  }
  return *law;
}

LawChain chain_of(const control::Controller* speed, const control::Controller* throttle,
                  LoopTopology topology) {
  LawChain chain;
  auto add = [&](const control::Controller& c, int measurement) {
    const control::ContinuousLaw& law = continuous_law_of(c);
    const auto k = static_cast<std::size_t>(chain.count);
    chain.law[k] = &law;
    chain.offset[k] = kFirstLawState + chain.states;
    chain.measurement[k] = measurement;
    chain.states += law.continuous_state_size();
    ++chain.count;
  };
  if (topology != LoopTopology::kThrottleOnly) add(*speed, HevModel::kSpeed);
  if (topology != LoopTopology::kSingle) add(*throttle, HevModel::kAngle);
  return chain;
}

}  // namespace

ClosedLoopResult detail::simulate_continuous(const plant::HevModel& model,
                                             const control::Controller* speed,
                                             const control::Controller* throttle,
                                             const ReferenceProfile& reference,
                                             const GradeProfile& grade,
                                             const ClosedLoopOptions& options) {
  detail::check_options(options);
  if (options.brake.enabled) {
    throw std::invalid_argument(
        "the friction brake runs in the sampled loop only; the continuous realization has none");
  }
  const LoopTopology topology = topology_of(speed, throttle);
  const LawChain chain = chain_of(speed, throttle, topology);
  const double h = options.sample_period;
  const bool speed_loop = topology != LoopTopology::kThrottleOnly;
  const int loop_states = kFirstLawState + chain.states;
  const int quadrature_index = loop_states;
  const int all_states = loop_states + MetricQuadrature::kSize;
  ClosedLoopResult result;

  detail::LoopStart start;
  if (!detail::initial_state(model, reference, grade, options.start, topology, start, result)) {
    return result;
  }
  std::array<double, kMaxStates> x0{};
  for (int i = 0; i < HevModel::kStateSize; ++i) x0[i] = start.plant[static_cast<std::size_t>(i)];
  try {
    for (int i = 0; i < chain.count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const bool is_speed = speed_loop && i == 0;
      chain.law[k]->continuous_initial_state(
          is_speed ? start.inits.speed : start.inits.throttle,
          std::span<double>(x0.data() + chain.offset[k],
                            static_cast<std::size_t>(chain.law[k]->continuous_state_size())));
    }
  } catch (const std::invalid_argument& e) {
    if (options.start != StartMode::kSteady) throw;  // as in the sampled loop
    detail::infeasible_law_start(e, result);
    return result;
  }
  const int output_index = speed_loop ? HevModel::kSpeed : HevModel::kAngle;
  const plant::ThrottleModel& throttle_model = model.throttle();
  const plant::VehicleModel& vehicle = model.vehicle();
  // θ_ref for the log: law 0's output in the cascade, the profile for the throttle alone.
  auto theta_ref_of = [&](const LawValues& l) {
    switch (topology) {
      case LoopTopology::kCascade:
        return l.u[0];
      case LoopTopology::kThrottleOnly:
        return l.r[0];
      case LoopTopology::kSingle:
        break;
    }
    return std::numeric_limits<double>::quiet_NaN();
  };

  plant::GradeTrig trig;  // sin β, cos β: recomputed only when the grade changes
  // The right-hand side in a frozen mode (event-located integration) or in the mode read off
  // the state (mode == nullptr); with a mode, the stops' contact and √θ are frozen too (θ
  // enters the vehicle model only through √max(θ, 0), which is 0 for θ <= 0).
  // The explicit pairs integrate the metric quadratures as states in the event-located loop
  // too (their integrands' kinks, at zero crossings of e, cost a few rejected steps); CVODE's
  // multistep history would suffer from them, so it integrates the metrics on its dense
  // output instead (detail::StepQuadrature).
  const IntegratorMethod method = options.integrator.method;
  const bool metrics_in_ode =
      method == IntegratorMethod::kDopri5 || method == IntegratorMethod::kBs32;
  // The reference on the piece being integrated: the event loop integrates from breakpoint to
  // breakpoint, where a piecewise-linear r is linear, r(t) = r_a + r'_a (t − t_a); the
  // right-hand side then does not look it up.
  struct {
    bool linear = false;
    double t_a = 0.0, r_a = 0.0, slope = 0.0;
  } piece;
  auto set_piece = [&](double t_a) {
    piece.linear = reference.piecewise_linear();
    piece.t_a = t_a;
    piece.r_a = reference.value(t_a);
    piece.slope = reference.derivative(t_a);
  };
  auto ref_at = [&](double t) {
    return piece.linear ? piece.r_a + piece.slope * (t - piece.t_a) : reference.value(t);
  };
  auto derivatives = [&](double t, const double* x, double* dx, const LoopMode* mode) {
    const double r = ref_at(t);
    const LawValues l = detail::evaluate_laws(chain, r, x, mode, dx);
    trig.set(grade.beta(t, x[kTravel]));
    if (mode) {
      throttle_model.derivatives(x, l.e_a, mode->contact, dx);
      vehicle.derivatives(x + HevModel::kSpeed, mode->angle_positive ? x[HevModel::kAngle] : 0.0,
                          trig, dx + HevModel::kSpeed);
      if (metrics_in_ode) {
        MetricQuadrature::derivatives(t, r - x[output_index], l.e_a, x[HevModel::kRate],
                                      dx + quadrature_index);
      }
    } else {
      model.derivatives(x, l.e_a, trig, dx);
      const double e = reference.value(t) - x[output_index];
      MetricQuadrature::derivatives(t, e, l.e_a, x[HevModel::kRate], dx + quadrature_index);
    }
    dx[kTravel] = x[HevModel::kSpeed];
  };
  // The laws' signals without their derivatives (logging, surfaces, metric integrands).
  std::array<double, kMaxStates> scratch{};
  auto signals = [&](double t, const double* x, const LoopMode* mode) {
    return detail::evaluate_laws(chain, ref_at(t), x, mode, scratch.data());
  };

  const long samples = std::lround(options.t_final / h);
  result.trajectory.reserve(static_cast<std::size_t>(samples / options.log_every + 2));
  auto log_row = [&](double t, const double* x) {
    const LawValues l = signals(t, x, nullptr);
    result.trajectory.push_back({t, speed_loop ? reference.value(t) : 0.0, x[HevModel::kSpeed],
                                 theta_ref_of(l), x[HevModel::kAngle], x[HevModel::kCurrent], l.e_a,
                                 x[HevModel::kForce], grade.beta(t, x[kTravel])});
  };
  // Rows are read off the solver's dense output after every internal step (a stop at every
  // row would cut CVODE's steps short). The divergence test runs on every step.
  const double dt_log = h * options.log_every;
  long next_row = 1;  // row k is at min(k dt_log, t_final)
  std::array<double, kMaxStates> dense_state{};
  auto make_observer = [&](auto& integrator) {
    return [&](double /*t_begin*/, double t_end) {
      const std::span<const double> xs = integrator.state();
      if (detail::diverged(xs, t_end, options.divergence_speed, result)) throw DivergedRun{};
      while (true) {
        const double t_row = std::min(static_cast<double>(next_row) * dt_log, options.t_final);
        if (t_row > t_end * (1.0 + 1e-14)) break;
        integrator.dense(std::min(t_row, t_end),
                         std::span<double>(dense_state.data(), integrator.size()));
        log_row(t_row, dense_state.data());
        result.t_end = t_row;
        if (t_row >= options.t_final) break;
        ++next_row;
      }
    };
  };

  const bool locate_events =
      options.locate_events && options.integrator.method != IntegratorMethod::kRk4;
  const auto clock_start = std::chrono::steady_clock::now();
  if (!locate_events) {
    // Integrate from breakpoint to breakpoint of the reference (restarting at each: the
    // reference has a kink there) across the switches of the laws and the stops.
    Integrator integrator(all_states, 0.0,
                          std::span<const double>(x0.data(), static_cast<std::size_t>(all_states)),
                          options.integrator);
    auto rhs = [&](double t, const double* x, double* dx) { derivatives(t, x, dx, nullptr); };
    auto observe = make_observer(integrator);
    log_row(0.0, integrator.state().data());
    try {
      while (integrator.time() < options.t_final) {
        const double t_stop =
            std::min(reference.next_breakpoint(integrator.time()), options.t_final);
        const OdeResult step = integrator.advance_to(rhs, t_stop, observe);
        if (!step.ok()) {
          detail::solver_failed(step, result);
          break;
        }
        if (t_stop < options.t_final) integrator.restart();  // the reference has a kink here
      }
    } catch (const DivergedRun&) {
      // diverged() has set the status and message.
    }
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    detail::finish(result, integrator.state(),
                   MetricQuadrature::metrics(integrator.state().data() + quadrature_index),
                   integrator.counters(), reference, output_index, speed_loop,
                   x0[HevModel::kSpeed]);
    return result;
  }

  // Event-located integration (docs/simulator.md): every switch of the laws and the stops is
  // a root of a surface function; between two roots the right-hand side is evaluated in the
  // mode frozen at the start of the piece, so CVODE integrates a smooth system, and it
  // restarts at each mode change and at the reference's breakpoints.
  // The same event loop runs on CVODE or on Dormand–Prince (both locate roots of the
  // surface functions on their dense output).
  // A grade by distance is kinked at its knots: one more root, x − x_next, restarts the
  // integrator where the vehicle reaches the next knot (forward travel; a vehicle rolling back
  // crosses knots without a restart, which the error control absorbs).
  const std::vector<double>& grade_knots = grade.breakpoints();
  const bool distance_knots = grade.domain() == GradeDomain::kDistance && !grade_knots.empty();
  const int root_count = kSurfaces + (distance_knots ? 1 : 0);
  auto run_events = [&](auto& integrator) {
    std::size_t next_knot = static_cast<std::size_t>(
        std::upper_bound(grade_knots.begin(), grade_knots.end(), x0[kTravel]) -
        grade_knots.begin());
    auto surfaces = [&](double t, const double* x, const LoopMode& mode, double* g) {
      const LawValues l = signals(t, x, &mode);
      detail::surface_values(chain, throttle_model, l, x, mode, g);
    };
    // Sides of the surfaces that are not tracked by the root finding (at the start, and those
    // that become tracked at an event) from their values at (t, x); a surface exactly at zero
    // takes the side it is on a moment later, after a Heun step of 1e-8 s of the unfrozen
    // system (e.g. a standing start with θ = ω = 0, which the spring pushes into the stop).
    std::array<double, kMaxStates> probe_rate{};
    std::array<double, kMaxStates> probe_state{};
    std::array<double, kMaxStates> probe_rate2{};
    auto set_sides = [&](double t, const double* x, LoopMode& m,
                         const std::array<bool, kSurfaces>& which) {
      std::array<double, kSurfaces> g{};
      LoopMode all = m;
      all.active.fill(true);
      surfaces(t, x, all, g.data());
      bool tie = false;
      for (int i = 0; i < kSurfaces; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!which[k]) continue;
        m.side[k] = g[k] >= 0.0 ? 1 : -1;
        tie = tie || g[k] == 0.0;
      }
      if (!tie) return;
      constexpr double kProbe = 1e-8;
      derivatives(t, x, probe_rate.data(), nullptr);
      for (int i = 0; i < loop_states; ++i) probe_state[i] = x[i] + kProbe * probe_rate[i];
      derivatives(t + kProbe, probe_state.data(), probe_rate2.data(), nullptr);
      for (int i = 0; i < loop_states; ++i) {
        probe_state[i] = x[i] + 0.5 * kProbe * (probe_rate[i] + probe_rate2[i]);
      }
      std::array<double, kSurfaces> later{};
      surfaces(t + kProbe, probe_state.data(), all, later.data());
      for (int i = 0; i < kSurfaces; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (which[k] && g[k] == 0.0) m.side[k] = later[k] >= 0.0 ? 1 : -1;
      }
    };
    // Newly tracked surfaces get their sides from the state; repeated because a side can
    // activate another surface (a saturation activates its clamping error surface).
    auto settle = [&](double t, const double* x, LoopMode& m, std::array<bool, kSurfaces> tracked) {
      for (int pass = 0; pass < 3; ++pass) {
        detail::derive_mode(chain, m);
        std::array<bool, kSurfaces> fresh{};
        bool any = false;
        for (int i = 0; i < kSurfaces; ++i) {
          const auto k = static_cast<std::size_t>(i);
          fresh[k] = m.active[k] && !tracked[k];
          any = any || fresh[k];
        }
        if (!any) return;
        set_sides(t, x, m, fresh);
        for (int i = 0; i < kSurfaces; ++i) {
          const auto k = static_cast<std::size_t>(i);
          tracked[k] = tracked[k] || fresh[k];
        }
      }
      detail::derive_mode(chain, m);
    };

    LoopMode mode;
    settle(0.0, x0.data(), mode, {});
    auto rhs = [&](double t, const double* x, double* dx) { derivatives(t, x, dx, &mode); };
    auto roots = [&](double t, const double* x, double* g) {
      surfaces(t, x, mode, g);
      if (distance_knots) {
        g[kSurfaces] = next_knot < grade_knots.size() ? x[kTravel] - grade_knots[next_knot] : 1.0;
      }
    };
    // The metric integrands (e, e_a, dθ/dt) at t from the dense output, in the frozen mode.
    std::array<double, kMaxStates> metric_state{};
    auto integrands_at = [&](double t, const double* x) {
      const LawValues l = signals(t, x, &mode);
      return std::array<double, 3>{reference.value(t) - x[output_index], l.e_a, x[HevModel::kRate]};
    };
    auto integrands = [&](double t) {
      integrator.dense(
          t, std::span<double>(metric_state.data(), static_cast<std::size_t>(loop_states)));
      return integrands_at(t, metric_state.data());
    };
    detail::StepQuadrature quadrature;
    auto log_step = make_observer(integrator);
    auto observe = [&](double t_begin, double t_end) {
      log_step(t_begin, t_end);
      if (!metrics_in_ode) {
        quadrature.add_step(t_begin, t_end, integrands_at(t_end, integrator.state().data()),
                            integrands);
      }
    };
    quadrature.start(0.0, integrands_at(0.0, x0.data()));
    log_row(0.0, integrator.state().data());
    try {
      while (integrator.time() < options.t_final) {
        const double t_stop =
            std::min(reference.next_breakpoint(integrator.time()), options.t_final);
        set_piece(integrator.time());
        const OdeResult step = integrator.advance_to_event(rhs, {}, roots, t_stop, observe);
        if (!step.ok()) {
          detail::solver_failed(step, result);
          break;
        }
        if (step.root_found) {
          const std::span<const int> crossed = integrator.root_directions();
          if (distance_knots && crossed[kSurfaces] != 0) {
            // A knot of the grade: restart there, and track the next knot ahead.
            const double travel = integrator.state()[kTravel];
            ++next_knot;
            while (next_knot < grade_knots.size() &&
                   grade_knots[next_knot] <= travel + 1e-9 * std::max(1.0, std::abs(travel)))
              ++next_knot;
            ++result.grade_restarts;
            integrator.restart();
          }
          // The surfaces that crossed take the side they crossed to; the mode that follows
          // holds from here, and a new piece starts where it changed.
          LoopMode next = mode;
          for (int i = 0; i < kSurfaces; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (mode.active[k] && crossed[k] != 0) next.side[k] = crossed[k] > 0 ? 1 : -1;
          }
          settle(integrator.time(), integrator.state().data(), next, mode.active);
          if (!(next == mode)) {
            mode = next;
            ++result.events;
            integrator.restart();
            // e_a can change with the mode (a saturation's output is frozen at its limit).
            if (!metrics_in_ode) {
              quadrature.start(integrator.time(),
                               integrands_at(integrator.time(), integrator.state().data()));
            }
          } else {
            mode.side = next.side;
          }
          continue;
        }
        if (t_stop < options.t_final) integrator.restart();  // the reference has a kink here
      }
    } catch (const DivergedRun&) {
      // diverged() has set the status and message.
    }
    if (!quadrature.ok() && result.status == RunStatus::kOk) {
      result.status = RunStatus::kSolverFailure;  // the |.| metric integrals are not reliable
      result.message = quadrature.failure_message();
    }
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    detail::finish(
        result, integrator.state(),
        metrics_in_ode ? MetricQuadrature::metrics(integrator.state().data() + quadrature_index)
                       : quadrature.metrics(),
        integrator.counters(), reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  };
  const std::span<const double> start_state(x0.data(), static_cast<std::size_t>(loop_states));
  if (metrics_in_ode) {
    ErkOptions erk_options = options.integrator.erk;
    erk_options.pair = method == IntegratorMethod::kBs32 ? ErkPair::kBs32 : ErkPair::kDopri5;
    erk_options.root_count = root_count;
    ErkIntegrator integrator(
        all_states, 0.0, std::span<const double>(x0.data(), static_cast<std::size_t>(all_states)),
        erk_options);
    run_events(integrator);
  } else {
    CvodeOptions cvode_options = options.integrator.cvode;
    cvode_options.root_count = root_count;
    CvodeIntegrator integrator(loop_states, 0.0, start_state, cvode_options);
    run_events(integrator);
  }
  return result;
}

}  // namespace hevctl::sim
