// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/closed_loop.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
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
void finish(ClosedLoopResult& result, std::span<const double> xf, const IntegralMetrics& integral,
            const OdeCounters& counters, const ReferenceProfile& reference, int output_index,
            bool speed_loop, double v0) {
  result.integral = integral;
  result.final_error = reference.value(result.t_end) - xf[static_cast<std::size_t>(output_index)];
  result.counters = counters;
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
  finish(result, integrator.state(),
         MetricQuadrature::metrics(integrator.state().data() + kQuadrature), integrator.counters(),
         reference, output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

namespace {

// The mode of a PID law's output switches, frozen between events: which limit the output is
// held at (−1 lower, +1 upper, 0 none), and whether clamping anti-windup has stopped the
// integrator.
struct PidMode {
  int saturation = 0;
  bool holding = false;
};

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
  bool has_derivative() const { return kd > 0.0 && tf > 0.0; }
  bool clamping() const { return anti_windup == control::AntiWindup::kClamping; }
  // The unsaturated output v.
  double unsaturated(double e, double integral, double filter) const {
    const double derivative = has_derivative() ? kd / tf * (e - filter) : 0.0;
    return kp * e + integral + derivative;
  }
  // The mode the state (v, e) is in: clamping stops dI/dt while saturated and the error
  // drives the output further out (conditional integration).
  PidMode mode_of(double v, double e) const {
    PidMode m;
    m.saturation = v > hi ? 1 : (v < lo ? -1 : 0);
    m.holding = clamping() && ((m.saturation > 0 && e > 0.0) || (m.saturation < 0 && e < 0.0));
    return m;
  }
  // The law in a frozen mode: returns the output, writes dI and dx_f. Smooth in (e, I, x_f).
  double evaluate(double e, double v, double filter, PidMode mode, double* d_integral,
                  double* d_filter) const {
    const double u = mode.saturation > 0 ? hi : (mode.saturation < 0 ? lo : v);
    if (clamping()) {
      *d_integral = mode.holding ? 0.0 : ki * e;
    } else if (anti_windup == control::AntiWindup::kBackCalculation && std::isfinite(tt) &&
               tt > 0.0) {
      *d_integral = ki * e + (u - v) / tt;
    } else {
      *d_integral = ki * e;
    }
    *d_filter = has_derivative() ? (e - filter) / tf : 0.0;
    return u;
  }
  // Returns the saturated output; writes dI and dx_f (the mode read off the state).
  double evaluate(double e, double integral, double filter, double* d_integral,
                  double* d_filter) const {
    const double v = unsaturated(e, integral, filter);
    return evaluate(e, v, filter, mode_of(v, e), d_integral, d_filter);
  }
};

// Thrown by the step observer to stop a diverging run (the status is set before).
struct DivergedRun {};

// The continuous realization's states: the plant's, the travelled distance, the laws'
// integrators and derivative filter, then (when integrating across the switches) the metric
// quadratures.
constexpr int kTravel = HevModel::kStateSize;
constexpr int kOuterI = kTravel + 1;
constexpr int kOuterF = kTravel + 2;
constexpr int kInnerI = kTravel + 3;
constexpr int kLoopStates = kTravel + 4;
constexpr int kLoopQuadrature = kLoopStates;
constexpr int kContinuousStates = kLoopStates + MetricQuadrature::kSize;

// The switching surfaces of the continuous cascade, as root functions: the outer and inner
// laws' unsaturated outputs minus their limits and their errors (clamping switches at e = 0
// while saturated), and the stops' contact boundaries (ThrottleModel::stop_surfaces; θ = 0
// is also where √max(θ, 0) of eq 20 is not smooth).
enum Surface : int {
  kOuterHigh,
  kOuterLow,
  kOuterError,
  kInnerHigh,
  kInnerLow,
  kInnerError,
  kClosedAngle,
  kClosedPush,
  kOpenAngle,
  kOpenPush,
  kSurfaces
};

// The cascade's modes between two events: the side (+1/−1) of each surface, and the modes
// of the laws and the plant that follow from them.
struct CascadeMode {
  std::array<int, kSurfaces> side{};
  std::array<bool, kSurfaces> active{};
  PidMode outer, inner;
  plant::StopContact contact = plant::StopContact::kNone;
  bool angle_positive = true;  // √θ on (θ > 0) or frozen at 0 (θ <= 0)

  bool operator==(const CascadeMode& o) const {
    return outer.saturation == o.outer.saturation && outer.holding == o.outer.holding &&
           inner.saturation == o.inner.saturation && inner.holding == o.inner.holding &&
           contact == o.contact && angle_positive == o.angle_positive && active == o.active;
  }
};

// The signals of the laws at (t, x) in a frozen mode.
struct LawValues {
  double e_o, v_o, theta_ref, e_i, v_i, e_a;
  double d_outer_i, d_outer_f, d_inner_i;
};

// The integrals of sim::MetricQuadrature for the event-located run, by quadrature of the
// solver's dense output over each internal step instead of six more ODE states (which would
// enlarge CVODE's Newton system from 9 to 15 unknowns). Over a step the dense output is a
// polynomial of degree q <= 5 in t, and so are e = r − V (r is linear inside a step: the
// integration restarts at its breakpoints), e_a (linear in the state, or frozen at a limit)
// and dθ/dt: 3-point Gauss–Legendre integrates them exactly, and e², e_a², t|e| (degree <= 10)
// to far below the interpolation error. The kinks of |e|, |e_a|, |dθ/dt| are located on the
// dense output (Illinois method, Dahlquist & Björck, "Numerical Methods", 1974, §6.2.2) and
// each piece between them integrated separately, so they cost the solver nothing. A zero
// crossing is detected as a sign change among the step's end points and Gauss nodes: a pair
// of crossings between two of these samples, an area of the order of the interpolation
// error, is not split.
class StepQuadrature {
 public:
  using Values = std::array<double, 3>;  // e, e_a, dθ/dt
  enum : int { kError = 0, kVoltage, kRate };

  // The integrands at the start, or after a mode change at t (e_a can jump there).
  void start(double t, const Values& v) {
    t_ = t;
    v_ = v;
  }

  // Adds the integrals over the step [a, b]; vb: the integrands at b; at(t): the integrands
  // from the dense output, for t in [a, b].
  template <class At>
  void add_step(double a, double b, const Values& vb, At&& at) {
    if (!(b > a)) {
      start(b, vb);
      return;
    }
    const std::array<double, 3> tn = gauss_nodes(a, b);
    const std::array<Values, 3> vn = {at(tn[0]), at(tn[1]), at(tn[2])};
    const double half = 0.5 * (b - a);
    for (int i = 0; i < 3; ++i) {
      const double w = kWeights[static_cast<std::size_t>(i)] * half;
      const Values& v = vn[static_cast<std::size_t>(i)];
      ise_ += w * v[kError] * v[kError];
      effort_sq_ += w * v[kVoltage] * v[kVoltage];
    }
    const std::array<double, 5> ts = {a, tn[0], tn[1], tn[2], b};
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::array<double, 5> samples = {v_[kk], vn[0][kk], vn[1][kk], vn[2][kk], vb[kk]};
      double abs_integral = 0.0;
      double weighted = 0.0;  // ∫ t |s| dt, for ITAE
      if (!changes_sign(samples)) {
        double sum = 0.0;
        double sum_t = 0.0;
        for (int i = 0; i < 3; ++i) {
          const double w = kWeights[static_cast<std::size_t>(i)] * half;
          sum += w * vn[static_cast<std::size_t>(i)][kk];
          sum_t += w * tn[static_cast<std::size_t>(i)] * vn[static_cast<std::size_t>(i)][kk];
        }
        abs_integral = std::abs(sum);
        weighted = std::abs(sum_t);
      } else {
        // Split at the crossings and integrate each piece.
        double piece_start = a;
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
          double crossing = std::numeric_limits<double>::quiet_NaN();
          if (samples[i + 1] == 0.0 && i + 2 < samples.size()) {
            crossing = ts[i + 1];
          } else if (samples[i] * samples[i + 1] < 0.0) {
            crossing = find_zero(ts[i], samples[i], ts[i + 1], samples[i + 1], k, at);
          }
          if (std::isnan(crossing) || !(crossing > piece_start)) continue;
          add_piece(piece_start, crossing, k, at, abs_integral, weighted);
          piece_start = crossing;
        }
        if (b > piece_start) add_piece(piece_start, b, k, at, abs_integral, weighted);
      }
      if (k == kError) {
        iae_ += abs_integral;
        itae_ += weighted;
      } else if (k == kVoltage) {
        effort_abs_ += abs_integral;
      } else {
        travel_ += abs_integral;
      }
    }
    start(b, vb);
  }

  IntegralMetrics metrics() const { return {iae_, ise_, itae_, effort_abs_, effort_sq_, travel_}; }

 private:
  static constexpr std::array<double, 3> kWeights = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

  static std::array<double, 3> gauss_nodes(double a, double b) {
    const double mid = 0.5 * (a + b);
    const double offset = 0.5 * (b - a) * 0.77459666924148337704;  // √(3/5)
    return {mid - offset, mid, mid + offset};
  }

  static bool changes_sign(const std::array<double, 5>& s) {
    bool positive = false;
    bool negative = false;
    for (double v : s) {
      positive = positive || v > 0.0;
      negative = negative || v < 0.0;
    }
    return positive && negative;
  }

  // ∫|s_k| and ∫ t |s_k| over [a, b], where s_k keeps its sign.
  template <class At>
  static void add_piece(double a, double b, int k, At& at, double& abs_integral, double& weighted) {
    const std::array<double, 3> tn = gauss_nodes(a, b);
    const double half = 0.5 * (b - a);
    double sum = 0.0;
    double sum_t = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double w = kWeights[static_cast<std::size_t>(i)] * half;
      const double v = at(tn[static_cast<std::size_t>(i)])[static_cast<std::size_t>(k)];
      sum += w * v;
      sum_t += w * tn[static_cast<std::size_t>(i)] * v;
    }
    abs_integral += std::abs(sum);
    weighted += std::abs(sum_t);
  }

  // The zero of s_k in [tl, tr], where it changes sign (Illinois: regula falsi that halves
  // the retained end's value when the same end is kept twice).
  template <class At>
  static double find_zero(double tl, double sl, double tr, double sr, int k, At& at) {
    const double tolerance = 1e-12 * (tr - tl) + 4.0 * std::numeric_limits<double>::epsilon() *
                                                     std::max(std::abs(tl), std::abs(tr));
    int kept = 0;  // −1: the left end was kept last time, +1: the right end
    double t = 0.5 * (tl + tr);
    for (int iteration = 0; iteration < 60 && tr - tl > tolerance; ++iteration) {
      t = tr - sr * (tr - tl) / (sr - sl);
      if (!(t > tl && t < tr)) t = 0.5 * (tl + tr);
      const double st = at(t)[static_cast<std::size_t>(k)];
      if (st == 0.0) return t;
      if ((st < 0.0) == (sl < 0.0)) {
        tl = t;
        sl = st;
        if (kept == 1) sr *= 0.5;
        kept = 1;
      } else {
        tr = t;
        sr = st;
        if (kept == -1) sl *= 0.5;
        kept = -1;
      }
    }
    return t;
  }

  double t_ = 0.0;
  Values v_{};
  double iae_ = 0.0, ise_ = 0.0, itae_ = 0.0, effort_abs_ = 0.0, effort_sq_ = 0.0, travel_ = 0.0;
};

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
  const plant::ThrottleModel& throttle = model.throttle();
  const plant::VehicleModel& vehicle = model.vehicle();

  // The control laws as functions of the state (no hidden state: the controllers' integrators
  // are ODE states), in a frozen mode (event-located integration) or in the mode read off
  // the state (mode == nullptr).
  auto laws = [&](double t, const double* x, const CascadeMode* mode) {
    LawValues l{};
    const double r = reference.value(t);
    l.theta_ref = r;
    if (speed_loop) {
      l.e_o = r - x[HevModel::kSpeed];
      l.v_o = outer_law.unsaturated(l.e_o, x[kOuterI], x[kOuterF]);
      const PidMode m = mode ? mode->outer : outer_law.mode_of(l.v_o, l.e_o);
      l.theta_ref = outer_law.evaluate(l.e_o, l.v_o, x[kOuterF], m, &l.d_outer_i, &l.d_outer_f);
    }
    l.e_i = l.theta_ref - x[HevModel::kAngle];
    l.v_i = inner_law.unsaturated(l.e_i, x[kInnerI], 0.0);  // the inner PI has no D term
    const PidMode m = mode ? mode->inner : inner_law.mode_of(l.v_i, l.e_i);
    double inner_filter_rate = 0.0;
    l.e_a = inner_law.evaluate(l.e_i, l.v_i, 0.0, m, &l.d_inner_i, &inner_filter_rate);
    return l;
  };
  // The right-hand side; with a mode, the stops' contact and √θ are frozen too (θ enters the
  // vehicle model only through √max(θ, 0), which is 0 for θ <= 0).
  auto derivatives = [&](double t, const double* x, double* dx, const CascadeMode* mode) {
    const LawValues l = laws(t, x, mode);
    dx[kOuterI] = l.d_outer_i;
    dx[kOuterF] = l.d_outer_f;
    dx[kInnerI] = l.d_inner_i;
    const double beta = grade.beta(t, x[kTravel]);
    if (mode) {
      throttle.derivatives(x, l.e_a, mode->contact, dx);
      vehicle.derivatives(x + HevModel::kSpeed, mode->angle_positive ? x[HevModel::kAngle] : 0.0,
                          beta, dx + HevModel::kSpeed);
    } else {
      model.derivatives(x, plant::HevInput{l.e_a, beta}, dx);
    }
    dx[kTravel] = x[HevModel::kSpeed];
    if (!mode) {
      const double e = reference.value(t) - x[output_index];
      MetricQuadrature::derivatives(t, e, l.e_a, x[HevModel::kRate], dx + kLoopQuadrature);
    }
  };

  const long samples = std::lround(options.t_final / h);
  result.trajectory.reserve(static_cast<std::size_t>(samples / options.log_every + 2));
  auto log_row = [&](double t, const double* x) {
    const LawValues l = laws(t, x, nullptr);
    result.trajectory.push_back({t, speed_loop ? reference.value(t) : 0.0, x[HevModel::kSpeed],
                                 l.theta_ref, x[HevModel::kAngle], x[HevModel::kCurrent], l.e_a,
                                 x[HevModel::kForce], grade.beta(t, x[kTravel])});
  };
  // Rows are read off the solver's dense output after every internal step (a stop at every
  // row would cut CVODE's steps short). The divergence test runs on every step.
  const double dt_log = h * options.log_every;
  long next_row = 1;  // row k is at min(k dt_log, t_final)
  std::array<double, kContinuousStates> dense_state{};
  auto make_observer = [&](auto& integrator) {
    return [&](double /*t_begin*/, double t_end) {
      const std::span<const double> xs = integrator.state();
      if (diverged(xs, t_end, options.divergence_speed, result)) throw DivergedRun{};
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
      options.locate_events && options.integrator.method == IntegratorMethod::kCvodeBdf;
  const auto start = std::chrono::steady_clock::now();
  if (!locate_events) {
    // Integrate from breakpoint to breakpoint of the reference (restarting at each: the
    // reference has a kink there) across the switches of the laws and the stops.
    Integrator integrator(kContinuousStates, 0.0, x0, options.integrator);
    auto rhs = [&](double t, const double* x, double* dx) { derivatives(t, x, dx, nullptr); };
    auto observe = make_observer(integrator);
    log_row(0.0, integrator.state().data());
    try {
      while (integrator.time() < options.t_final) {
        const double t_stop =
            std::min(reference.next_breakpoint(integrator.time()), options.t_final);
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
    finish(result, integrator.state(),
           MetricQuadrature::metrics(integrator.state().data() + kLoopQuadrature),
           integrator.counters(), reference, output_index, speed_loop, x0[HevModel::kSpeed]);
    return result;
  }

  // Event-located integration (docs/simulator.md): every switch of the laws and the stops is
  // a root of a surface function; between two roots the right-hand side is evaluated in the
  // mode frozen at the start of the piece, so CVODE integrates a smooth system, and it
  // restarts at each mode change and at the reference's breakpoints.
  CvodeOptions cvode_options = options.integrator.cvode;
  cvode_options.root_count = kSurfaces;
  CvodeIntegrator integrator(kLoopStates, 0.0, std::span<const double>(x0.data(), kLoopStates),
                             cvode_options);
  const bool outer_limits =
      speed_loop && std::isfinite(outer_law.hi) && std::isfinite(outer_law.lo);
  const bool inner_limits = std::isfinite(inner_law.hi) && std::isfinite(inner_law.lo);
  auto surfaces = [&](double t, const double* x, const CascadeMode& mode, double* g) {
    const LawValues l = laws(t, x, &mode);
    const std::array<double, 4> stops =
        throttle.stop_surfaces(x[HevModel::kAngle], x[HevModel::kRate]);
    g[kOuterHigh] = l.v_o - outer_law.hi;
    g[kOuterLow] = l.v_o - outer_law.lo;
    g[kOuterError] = l.e_o;
    g[kInnerHigh] = l.v_i - inner_law.hi;
    g[kInnerLow] = l.v_i - inner_law.lo;
    g[kInnerError] = l.e_i;
    g[kClosedAngle] = stops[0];
    g[kClosedPush] = stops[1];
    g[kOpenAngle] = stops[2];
    g[kOpenPush] = stops[3];
    for (int i = 0; i < kSurfaces; ++i) {
      if (!mode.active[static_cast<std::size_t>(i)]) g[i] = 1.0;
    }
  };
  // The modes from the sides, and which surfaces matter in them.
  auto derive = [&](CascadeMode& m) {
    const auto& side = m.side;
    m.active.fill(false);
    m.active[kOuterHigh] = m.active[kOuterLow] = outer_limits;
    m.active[kInnerHigh] = m.active[kInnerLow] = inner_limits;
    m.outer.saturation = !outer_limits          ? 0
                         : side[kOuterHigh] > 0 ? 1
                         : side[kOuterLow] < 0  ? -1
                                                : 0;
    m.inner.saturation = !inner_limits          ? 0
                         : side[kInnerHigh] > 0 ? 1
                         : side[kInnerLow] < 0  ? -1
                                                : 0;
    m.active[kOuterError] = outer_law.clamping() && m.outer.saturation != 0;
    m.active[kInnerError] = inner_law.clamping() && m.inner.saturation != 0;
    m.outer.holding = m.active[kOuterError] && m.outer.saturation * side[kOuterError] > 0;
    m.inner.holding = m.active[kInnerError] && m.inner.saturation * side[kInnerError] > 0;
    m.active[kClosedAngle] = m.active[kOpenAngle] = true;
    m.active[kClosedPush] = side[kClosedAngle] < 0;
    m.active[kOpenPush] = side[kOpenAngle] > 0;
    m.angle_positive = side[kClosedAngle] > 0;
    m.contact = side[kClosedAngle] < 0 && side[kClosedPush] > 0 ? plant::StopContact::kClosed
                : side[kOpenAngle] > 0 && side[kOpenPush] > 0   ? plant::StopContact::kOpen
                                                                : plant::StopContact::kNone;
  };
  // Sides of the surfaces that are not tracked by the root finding (at the start, and those
  // that become active at an event) from their values at (t, x); a surface exactly at zero
  // takes the side it is on a moment later, after a Heun step of 1e-8 s of the unfrozen
  // system (e.g. a standing start with θ = ω = 0, which the spring pushes into the stop).
  std::array<double, kContinuousStates> probe_rate{};
  std::array<double, kContinuousStates> probe_state{};
  std::array<double, kContinuousStates> probe_rate2{};
  auto set_sides = [&](double t, const double* x, CascadeMode& m,
                       const std::array<bool, kSurfaces>& which) {
    std::array<double, kSurfaces> g{};
    CascadeMode all = m;
    all.active.fill(true);
    surfaces(t, x, all, g.data());
    bool tie = false;
    for (int i = 0; i < kSurfaces; ++i) {
      if (!which[static_cast<std::size_t>(i)]) continue;
      m.side[static_cast<std::size_t>(i)] = g[static_cast<std::size_t>(i)] >= 0.0 ? 1 : -1;
      tie = tie || g[static_cast<std::size_t>(i)] == 0.0;
    }
    if (!tie) return;
    constexpr double kProbe = 1e-8;
    derivatives(t, x, probe_rate.data(), nullptr);
    for (int i = 0; i < kLoopStates; ++i) probe_state[i] = x[i] + kProbe * probe_rate[i];
    derivatives(t + kProbe, probe_state.data(), probe_rate2.data(), nullptr);
    for (int i = 0; i < kLoopStates; ++i) {
      probe_state[i] = x[i] + 0.5 * kProbe * (probe_rate[i] + probe_rate2[i]);
    }
    std::array<double, kSurfaces> later{};
    surfaces(t + kProbe, probe_state.data(), all, later.data());
    for (int i = 0; i < kSurfaces; ++i) {
      if (which[static_cast<std::size_t>(i)] && g[static_cast<std::size_t>(i)] == 0.0) {
        m.side[static_cast<std::size_t>(i)] = later[static_cast<std::size_t>(i)] >= 0.0 ? 1 : -1;
      }
    }
  };
  // Newly active surfaces get their sides from the state; repeated because a side can
  // activate another surface (a saturation activates its clamping error surface).
  auto settle = [&](double t, const double* x, CascadeMode& m,
                    std::array<bool, kSurfaces> tracked) {
    for (int pass = 0; pass < 3; ++pass) {
      derive(m);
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
    derive(m);
  };

  CascadeMode mode;
  settle(0.0, x0.data(), mode, {});
  auto rhs = [&](double t, const double* x, double* dx) { derivatives(t, x, dx, &mode); };
  auto roots = [&](double t, const double* x, double* g) { surfaces(t, x, mode, g); };
  // The metric integrands (e, e_a, dθ/dt) at t from the dense output, in the frozen mode.
  std::array<double, kContinuousStates> metric_state{};
  auto integrands_at = [&](double t, const double* x) {
    const LawValues l = laws(t, x, &mode);
    return std::array<double, 3>{reference.value(t) - x[output_index], l.e_a, x[HevModel::kRate]};
  };
  auto integrands = [&](double t) {
    integrator.dense(t, std::span<double>(metric_state.data(), kLoopStates));
    return integrands_at(t, metric_state.data());
  };
  StepQuadrature quadrature;
  auto log_step = make_observer(integrator);
  auto observe = [&](double t_begin, double t_end) {
    log_step(t_begin, t_end);
    quadrature.add_step(t_begin, t_end, integrands_at(t_end, integrator.state().data()),
                        integrands);
  };
  quadrature.start(0.0, integrands_at(0.0, x0.data()));
  log_row(0.0, integrator.state().data());
  try {
    while (integrator.time() < options.t_final) {
      const double t_stop = std::min(reference.next_breakpoint(integrator.time()), options.t_final);
      const OdeResult step = integrator.advance_to_event(rhs, {}, roots, t_stop, observe);
      if (!step.ok()) {
        solver_failed(step, result);
        break;
      }
      if (step.root_found) {
        // The surfaces that crossed take the side they crossed to; the mode that follows
        // holds from here, and a new piece starts where it changed.
        CascadeMode next = mode;
        const std::span<const int> crossed = integrator.root_directions();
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
          quadrature.start(integrator.time(),
                           integrands_at(integrator.time(), integrator.state().data()));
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
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  finish(result, integrator.state(), quadrature.metrics(), integrator.counters(), reference,
         output_index, speed_loop, x0[HevModel::kSpeed]);
  return result;
}

}  // namespace hevctl::sim
