// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/erk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint/algebra/array_algebra.hpp>
#include <boost/numeric/odeint/algebra/default_operations.hpp>
#include <boost/numeric/odeint/algebra/range_algebra.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/util/resize.hpp>
#include <boost/numeric/odeint/util/same_size.hpp>

#include "hevctl/sim/ode/ode_support.h"

namespace hevctl::sim {
namespace {

// The cap on event-function evaluations of one TOMS 748 event location (hevctl's choice):
// enough for a smooth function to reach the 4-ulp bracket from any step; a function that needs
// more (discontinuous, or with a root TOMS 748 cannot refine) ends with kRootFindingFailure.
constexpr std::uintmax_t kRootEvaluations = 60;

// A state of fixed capacity and run-time size n: Odeint's range algebra works on [begin, end),
// so the stages cost n, not kMaxSize, and nothing is ever allocated. Copies copy n entries.
struct SmallState {
  // The container vocabulary Boost.Range and Odeint look for.
  using value_type = double;             // NOLINT(readability-identifier-naming)
  using iterator = double*;              // NOLINT(readability-identifier-naming)
  using const_iterator = const double*;  // NOLINT(readability-identifier-naming)

  SmallState() = default;
  SmallState(const SmallState& o) : n(o.n) { copy(o); }
  SmallState& operator=(const SmallState& o) {
    n = o.n;
    copy(o);
    return *this;
  }
  void copy(const SmallState& o) {
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = o.v[static_cast<std::size_t>(i)];
  }
  ~SmallState() = default;

  double* begin() { return v.data(); }
  double* end() { return v.data() + n; }
  const double* begin() const { return v.data(); }
  const double* end() const { return v.data() + n; }
  double* data() { return v.data(); }
  const double* data() const { return v.data(); }
  std::span<const double> view() const { return {v.data(), static_cast<std::size_t>(n)}; }

  std::array<double, ErkIntegrator::kMaxSize> v{};
  int n = 0;
};

// A state of compile-time capacity N holding n <= N entries, padded with zeros: the algebra
// (Odeint's array_algebra) runs over all N with a trip count the compiler knows. Measured with
// GCC 12 at the x86-64 baseline: the same instruction count as SmallState's run-time n (the
// stage loops stay scalar either way); kept for targets whose vector units can use it. The
// right-hand side writes only the first n entries; the padding stays 0 in every buffer.
template <typename T, std::size_t N>
struct FixedState {
  // The container vocabulary Boost.Range and Odeint look for.
  using value_type = T;             // NOLINT(readability-identifier-naming)
  using iterator = T*;              // NOLINT(readability-identifier-naming)
  using const_iterator = const T*;  // NOLINT(readability-identifier-naming)

  T* begin() { return v.data(); }
  T* end() { return v.data() + N; }
  const T* begin() const { return v.data(); }
  const T* end() const { return v.data() + N; }
  T* data() { return v.data(); }
  const T* data() const { return v.data(); }
  // Odeint's array_algebra indexes the state: its loops run over the compile-time N.
  T& operator[](std::size_t i) { return v[i]; }
  const T& operator[](std::size_t i) const { return v[i]; }
  std::span<const T> view() const { return {v.data(), static_cast<std::size_t>(n)}; }

  std::array<T, N> v{};
  int n = static_cast<int>(N);
};

// The algebra of a state type: Odeint's array_algebra (loops over a compile-time size) for the
// fixed-capacity states, its range_algebra ([begin, end)) for SmallState.
template <class State>
struct AlgebraOf {
  using type = boost::numeric::odeint::range_algebra;  // NOLINT(readability-identifier-naming)
};
template <typename T, std::size_t N>
struct AlgebraOf<FixedState<T, N>> {
  using type = boost::numeric::odeint::array_algebra;  // NOLINT(readability-identifier-naming)
};

}  // namespace
}  // namespace hevctl::sim

// Odeint's resizing protocol for SmallState: "resizing" sets the run-time size.
namespace boost::numeric::odeint {
template <>
struct is_resizeable<hevctl::sim::SmallState> {
  using type = boost::true_type;          // NOLINT(readability-identifier-naming): Odeint's trait
  static const bool value = type::value;  // NOLINT(readability-identifier-naming)
};
template <>
struct same_size_impl<hevctl::sim::SmallState, hevctl::sim::SmallState> {
  static bool same_size(const hevctl::sim::SmallState& a, const hevctl::sim::SmallState& b) {
    return a.n == b.n;
  }
};
template <>
struct resize_impl<hevctl::sim::SmallState, hevctl::sim::SmallState> {
  static void resize(hevctl::sim::SmallState& a, const hevctl::sim::SmallState& b) { a.n = b.n; }
};
}  // namespace boost::numeric::odeint

namespace hevctl::sim {

namespace odeint = boost::numeric::odeint;

namespace {

template <class State>
using Dopri5Stepper =
    odeint::runge_kutta_dopri5<State, double, State, double, typename AlgebraOf<State>::type,
                               odeint::default_operations, odeint::initially_resizer>;
template <class State>
using ErrorChecker = odeint::default_error_checker<double, typename AlgebraOf<State>::type,
                                                   odeint::default_operations>;

// The number of entries the loops of a state run over: the compile-time capacity of a
// FixedState (a trip count the compiler knows: the stage loops of bs32_step vectorize; the
// padding stays 0), the run-time size of a SmallState.
template <class State>
int loop_size(const State& x) {
  return x.n;
}
template <typename T, std::size_t N>
constexpr int loop_size(const FixedState<T, N>& /*x*/) {
  return static_cast<int>(N);
}

// The loops of a Bogacki–Shampine step on distinct buffers (the restrict parameters let them
// vectorize without run-time alias checks): out = x0 + a k.
inline void stage_state(int n, const double* __restrict x0, double a, const double* __restrict k,
                        double* __restrict out) {
  for (int i = 0; i < n; ++i) out[i] = x0[i] + a * k[i];
}
// out = x0 + b1 k1 + b2 k2 + b3 k3, summed from the left.
inline void solution_state(int n, const double* __restrict x0, double b1,
                           const double* __restrict k1, double b2, const double* __restrict k2,
                           double b3, const double* __restrict k3, double* __restrict out) {
  for (int i = 0; i < n; ++i) out[i] = x0[i] + b1 * k1[i] + b2 * k2[i] + b3 * k3[i];
}
// out = e1 k1 + e2 k2 + e3 k3 + e4 k4, summed from the left.
inline void error_estimate(int n, double e1, const double* __restrict k1, double e2,
                           const double* __restrict k2, double e3, const double* __restrict k3,
                           double e4, const double* __restrict k4, double* __restrict out) {
  for (int i = 0; i < n; ++i) out[i] = e1 * k1[i] + e2 * k2[i] + e3 * k3[i] + e4 * k4[i];
}

template <class State>
bool all_finite(const State& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

int sign_of(double g) { return g > 0.0 ? 1 : (g < 0.0 ? -1 : 0); }

}  // namespace

// The integrator behind ErkIntegrator, for one state type.
class detail::ErkCore {
 public:
  ErkCore() = default;
  ErkCore(const ErkCore&) = delete;
  ErkCore& operator=(const ErkCore&) = delete;
  virtual ~ErkCore() = default;
  virtual OdeResult advance(RhsFunction rhs, RootFunction roots, double t_out,
                            StepObserver observer) = 0;
  virtual void reinit(double t, std::span<const double> x) = 0;
  virtual void dense(double t, std::span<double> out) const = 0;
  virtual DenseInterval dense_interval() const = 0;
  virtual double time() const = 0;
  virtual std::span<const double> state() const = 0;
  virtual ErkPair pair() const = 0;
  virtual OdeCounters counters() const = 0;
  virtual double last_step() const = 0;
  virtual std::span<const int> root_directions() const = 0;
  virtual long root_returns() const = 0;
  virtual void restart() = 0;
};

namespace {

template <class State>
struct Core final : detail::ErkCore {
  ErkOptions options;
  Dopri5Stepper<State> dopri5;
  bool is_bs32 = false;
  ErrorChecker<State> checker;

  // Six state buffers, reached through pointers that an accepted step rotates (no copies):
  // the current point x and f there (dxdt), the trial step's result (x_new, dxdt_new), and the
  // start of the last accepted step (x_begin, dxdt_begin). After an accepted step, dxdt is f
  // at its end, which the dense output needs with the start's pair.
  std::array<State, 6> buffers{};
  State* x = &buffers[0];
  State* dxdt = &buffers[1];
  State* x_new = &buffers[2];
  State* dxdt_new = &buffers[3];
  State* x_begin = &buffers[4];
  State* dxdt_begin = &buffers[5];
  State x_err, scratch;
  std::array<State, 2> bs32_stage{};  // k2, k3 of a Bogacki–Shampine step
  mutable State dense_out;            // dense()'s interpolant, written by a const member
  double t = 0.0;
  // The last accepted step [t_begin, t_end] and how far the dense output is valid in it
  // (t_end, or a root inside the step).
  double t_begin = 0.0;
  double t_end = 0.0;
  double dense_end = 0.0;
  bool have_step = false;
  // The last accepted step's end: *x_end (x itself, unless a root cut the step short and x
  // moved to the root) and f there, *dxdt, until the next advance overwrites them.
  const State* x_end = x;
  double dt = 0.0;  // the next step's proposal
  double last_h = 0.0;
  OdeCounters work;

  std::array<double, ErkIntegrator::kMaxRoots> g_begin{}, g_end{}, g_root{};
  std::array<int, ErkIntegrator::kMaxRoots> directions{};
  long root_return_count = 0;

  Core(const ErkOptions& o, double t0, std::span<const double> x0)
      : options(o),
        is_bs32(o.pair == ErkPair::kBs32),
        checker(o.atol, o.rtol, 1.0, 0.0),
        exponent(1.0 / (is_bs32 ? 3.0 : 5.0)),
        max_growth_error(std::pow(kSafety / kMaxGrowth, 1.0 / exponent)) {
    const int n = static_cast<int>(x0.size());
    t = t_begin = t_end = dense_end = t0;
    for (State& b : buffers) b.n = n;
    x_err.n = scratch.n = dense_out.n = n;
    for (State& k : bs32_stage) k.n = n;
    std::copy(x0.begin(), x0.end(), x->v.begin());
    dt = o.initial_step;
    if (o.max_step > 0.0 && dt > o.max_step) dt = o.max_step;
    // Odeint's steppers size their stage vectors on the first step: do it now, not in the loop.
    dopri5.adjust_size(*x);
  }

  OdeResult advance(RhsFunction rhs, RootFunction roots, double t_out,
                    StepObserver observer) override;
  void reinit(double t_new, std::span<const double> x_new_state) override;
  void dense(double at, std::span<double> out) const override;
  DenseInterval dense_interval() const override {
    return have_step ? DenseInterval{t_begin, dense_end} : DenseInterval{t, t};
  }
  double time() const override { return t; }
  std::span<const double> state() const override { return x->view(); }
  ErkPair pair() const override { return options.pair; }
  OdeCounters counters() const override { return work; }
  double last_step() const override { return last_h; }
  std::span<const int> root_directions() const override {
    return {directions.data(), static_cast<std::size_t>(options.root_count)};
  }
  long root_returns() const override { return root_return_count; }
  void restart() override { ++work.restarts; }

  // The step-size controller of HNW I, Section II.4 (eq 4.13), as in Hairer's DOPRI5 and
  // MATLAB's ode23: h_new = h · min(5, max(0.2, 0.9 err^(−1/(q+1)))) with q + 1 the order of
  // the error estimate's leading term (3 for Bogacki–Shampine, 5 for Dormand–Prince). Odeint's
  // default_step_adjuster computes the same with two pow() calls a step; here an accepted
  // step whose error is small enough to reach the growth cap costs none (most steps of a
  // sampled loop, whose sample period caps the step).
  static constexpr double kSafety = 0.9;
  static constexpr double kMaxGrowth = 5.0;
  static constexpr double kMaxShrink = 0.2;
  double exponent;          // 1/(q+1)
  double max_growth_error;  // err at or below which the factor is kMaxGrowth
  double step_factor(double err) const {
    if (err <= max_growth_error) return kMaxGrowth;
    // A heuristic factor: single precision is plenty (powf is about twice as fast as pow).
    const double f =
        kSafety * (is_bs32 ? 1.0 / std::cbrt(err)
                           : static_cast<double>(std::pow(static_cast<float>(err), -0.2F)));
    return std::clamp(f, kMaxShrink, kMaxGrowth);
  }
  // One Bogacki–Shampine step of size h from (t, x, k1 = dxdt): x_new, the error estimate
  // x_err and the last stage k4 = f(t + h, x_new) into dxdt_new; returns the error norm
  // max |x_err_i| / (atol + rtol |x_i|) (Odeint's default_error_checker).
  // The tableau of Bogacki & Shampine (1989): c = (0, 1/2, 3/4, 1), a_21 = 1/2, a_32 = 3/4,
  // the third-order weights b = (2/9, 1/3, 4/9) (a_4j = b_j: the fourth stage is f at the
  // solution), and the error estimate from b − b̂ with the second-order b̂ = (7/24, 1/4, 1/3,
  // 1/8). The arithmetic is that of Odeint's explicit_error_generic_rk with this tableau,
  // operation for operation (coefficients a_ij h, sums from the left; its zero terms, exact for
  // finite stages, left out), so the results are the same to the bit; what Odeint keeps to
  // itself is k4, f at the step's end, which here becomes the next step's first stage.
  double bs32_step(RhsFunction rhs, double h) {
    const int n = loop_size(*x);
    const double* x0 = x->data();
    const double* k1 = dxdt->data();
    double* k2 = bs32_stage[0].data();
    double* k3 = bs32_stage[1].data();
    double* k4 = dxdt_new->data();
    double* xs = x_new->data();  // the stage states, then the solution
    stage_state(n, x0, (1.0 / 2.0) * h, k1, xs);
    rhs(t + (1.0 / 2.0) * h, xs, k2);
    stage_state(n, x0, (3.0 / 4.0) * h, k2, xs);
    rhs(t + (3.0 / 4.0) * h, xs, k3);
    solution_state(n, x0, (2.0 / 9.0) * h, k1, (1.0 / 3.0) * h, k2, (4.0 / 9.0) * h, k3, xs);
    rhs(t + 1.0 * h, xs, k4);
    double* xe = x_err.data();
    error_estimate(n, (2.0 / 9.0 - 7.0 / 24.0) * h, k1, (1.0 / 3.0 - 1.0 / 4.0) * h, k2,
                   (4.0 / 9.0 - 1.0 / 3.0) * h, k3, (-1.0 / 8.0) * h, k4, xe);
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
      err = std::max(err, std::abs(xe[i]) / (options.atol + options.rtol * std::abs(x0[i])));
    }
    return err;
  }
  double capped(double h) const {
    return options.max_step > 0.0 ? std::min(h, options.max_step) : h;
  }

  void interpolate(double at, State& out) const {
    if (!is_bs32) {
      dopri5.calc_state(at, out, *x_begin, *dxdt_begin, t_begin, *x_end, *dxdt, t_end);
      return;
    }
    // The cubic Hermite interpolant of (x_0, f_0) and (x_1, f_1) on [t_0, t_0 + h].
    const double h = t_end - t_begin;
    const double th = (at - t_begin) / h;
    const double th2 = th * th;
    const double th3 = th2 * th;
    const double h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
    const double h10 = (th3 - 2.0 * th2 + th) * h;
    const double h01 = -2.0 * th3 + 3.0 * th2;
    const double h11 = (th3 - th2) * h;
    for (int i = 0; i < out.n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      out.v[k] =
          h00 * x_begin->v[k] + h10 * dxdt_begin->v[k] + h01 * x_end->v[k] + h11 * dxdt->v[k];
    }
  }

  // The starting step (HNW I, Section II.4, with the RMS norm over sc_i = atol + rtol |x_i|):
  // h0 from |x| and |f|, one explicit Euler step to estimate |f'|, and h = min(100 h0, h1)
  // with h1^(p+1) max(|f|, |f'|) = 0.01 (p = 4, the order of the error estimate).
  double starting_step(RhsFunction rhs, double span) {
    const int n = x->n;
    double d0 = 0.0;
    double d1 = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double sc = options.atol + options.rtol * std::abs(x->v[k]);
      d0 += (x->v[k] / sc) * (x->v[k] / sc);
      d1 += (dxdt->v[k] / sc) * (dxdt->v[k] / sc);
    }
    d0 = std::sqrt(d0 / n);
    d1 = std::sqrt(d1 / n);
    double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, span);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      scratch.v[k] = x->v[k] + h0 * dxdt->v[k];
    }
    rhs(t + h0, scratch.data(), dxdt_new->data());
    ++work.rhs_evals;
    double d2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double sc = options.atol + options.rtol * std::abs(x->v[k]);
      const double d = (dxdt_new->v[k] - dxdt->v[k]) / sc;
      d2 += d * d;
    }
    d2 = std::sqrt(d2 / n) / h0;
    const double dmax = std::max(d1, d2);
    const double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 0.2);
    double h = std::min(100.0 * h0, h1);
    if (!std::isfinite(h) || !(h > 0.0)) h = h0;
    if (options.max_step > 0.0) h = std::min(h, options.max_step);
    return h;
  }
};

}  // namespace

ErkIntegrator::ErkIntegrator(int n, double t0, std::span<const double> x0,
                             const ErkOptions& options)
    : n_(n) {
  detail::check_state("ErkIntegrator", n, x0);
  detail::check_time("ErkIntegrator", t0);
  if (n > kMaxSize) {
    throw std::invalid_argument("ErkIntegrator: n = " + std::to_string(n) + " states, at most " +
                                std::to_string(kMaxSize));
  }
  if (!(options.rtol >= 0.0) || !(options.atol >= 0.0) ||
      (options.rtol == 0.0 && options.atol == 0.0) || !std::isfinite(options.rtol) ||
      !std::isfinite(options.atol)) {
    throw std::invalid_argument("ErkIntegrator: rtol = " + detail::number(options.rtol) +
                                " and atol = " + detail::number(options.atol) +
                                " must be finite, >= 0 and not both 0");
  }
  if (options.max_steps < 1) {
    throw std::invalid_argument("ErkIntegrator: max_steps = " + std::to_string(options.max_steps) +
                                " < 1");
  }
  if (!(options.max_step >= 0.0) || !(options.initial_step >= 0.0)) {
    throw std::invalid_argument("ErkIntegrator: max_step = " + detail::number(options.max_step) +
                                " and initial_step = " + detail::number(options.initial_step) +
                                " must be >= 0");
  }
  if (!(options.state_limit > 0.0)) {
    throw std::invalid_argument(
        "ErkIntegrator: state_limit = " + detail::number(options.state_limit) + " must be > 0");
  }
  if (options.root_count < 0 || options.root_count > kMaxRoots) {
    throw std::invalid_argument(
        "ErkIntegrator: root_count = " + std::to_string(options.root_count) + " must be in 0.." +
        std::to_string(kMaxRoots));
  }
  // The exact size of the sampled loop (12) and a padded 16 get compile-time loops.
  if (n <= 12) {
    impl_ = std::make_unique<Core<FixedState<double, 12>>>(options, t0, x0);
  } else if (n <= 16) {
    impl_ = std::make_unique<Core<FixedState<double, 16>>>(options, t0, x0);
  } else {
    impl_ = std::make_unique<Core<SmallState>>(options, t0, x0);
  }
}

ErkIntegrator::~ErkIntegrator() = default;
ErkIntegrator::ErkIntegrator(ErkIntegrator&&) noexcept = default;
ErkIntegrator& ErkIntegrator::operator=(ErkIntegrator&&) noexcept = default;

OdeResult ErkIntegrator::advance_to(RhsFunction rhs, double t_out, StepObserver observer) {
  return advance(rhs, {}, t_out, observer);
}

OdeResult ErkIntegrator::advance_to(RhsFunction rhs, JacobianFunction /*jacobian*/, double t_out,
                                    StepObserver observer) {
  return advance(rhs, {}, t_out, observer);
}

OdeResult ErkIntegrator::advance_to_event(RhsFunction rhs, JacobianFunction /*jacobian*/,
                                          RootFunction roots, double t_out, StepObserver observer) {
  if (impl_->root_directions().empty()) {
    throw std::invalid_argument(
        "ErkIntegrator::advance_to_event: no root functions (root_count = 0)");
  }
  if (!roots) {
    throw std::invalid_argument("ErkIntegrator::advance_to_event: empty root function");
  }
  return advance(rhs, roots, t_out, observer);
}

namespace {

template <class State>
OdeResult Core<State>::advance(RhsFunction rhs, RootFunction roots, double t_out,
                               StepObserver observer) {
  if (!rhs) throw std::invalid_argument("ErkIntegrator::advance_to: empty right-hand side");
  Core& m = *this;
  detail::check_forward("ErkIntegrator::advance_to", m.t, t_out);
  const int nr = roots ? m.options.root_count : 0;
  const auto fail = [&](OdeStatus status, std::string_view flag, std::string message) {
    // The stages may have been overwritten by a rejected trial: the dense output is the
    // current point only.
    m.t_begin = m.t_end = m.dense_end = m.t;
    m.have_step = false;
    OdeResult r;
    r.status = status;
    r.flag_name = flag;
    r.t = m.t;
    const std::span<const double> now = m.x->view();
    r.state.assign(now.begin(), now.end());
    r.message = std::move(message);
    return r;
  };
  if (t_out == m.t) return {.t = m.t};

  auto system = [&rhs](const State& xs, State& dx, double ts) { rhs(ts, xs.data(), dx.data()); };
  // f at the start, for this call's right-hand side. The trial steps overwrite the stages
  // the dense output of the last step needs: from here it is the current point only.
  m.have_step = false;
  rhs(m.t, m.x->data(), m.dxdt->data());
  ++m.work.rhs_evals;
  if (!all_finite(*m.dxdt)) {
    return fail(OdeStatus::kRhsFailure, "DOPRI5_RHS_NON_FINITE",
                "the right-hand side is not finite at t = " + detail::number(m.t) +
                    ", state: " + detail::format_state(m.x->view()));
  }
  if (nr > 0) roots(m.t, m.x->data(), m.g_begin.data());
  if (!(m.dt > 0.0)) m.dt = m.starting_step(rhs, t_out - m.t);

  long trials = 0;
  while (m.t < t_out) {
    if (++trials > m.options.max_steps) {
      return fail(OdeStatus::kTooMuchWork, "DOPRI5_TOO_MUCH_WORK",
                  "Dormand-Prince took max_steps = " + std::to_string(m.options.max_steps) +
                      " steps between t = " + detail::number(m.t) +
                      " and t_out = " + detail::number(t_out) + " without reaching it");
    }
    // The last step of the interval is stretched (by up to 1 %) rather than leave a sliver
    // (as Hairer's DOPRI5 does).
    const double remaining = t_out - m.t;
    const bool last = m.dt * 1.01 >= remaining;
    const double h = last ? remaining : m.dt;
    const double t_next = last ? t_out : m.t + h;
    double err = 0.0;
    if (m.is_bs32) {
      err = m.bs32_step(rhs, h);
      m.work.rhs_evals += 3;
    } else {
      m.dopri5.do_step(system, *m.x, *m.dxdt, m.t, *m.x_new, *m.dxdt_new, h, m.x_err);
      m.work.rhs_evals += 6;
      err = m.checker.error(m.dopri5.algebra(), *m.x, *m.dxdt, m.x_err, h);
    }
    // A non-finite stage makes the error estimate NaN or infinite: rejected like a large one.
    // (Odeint's maximum norm drops a NaN — max(0, NaN) is 0 — so the estimate itself, which
    // every stage enters for both pairs, is checked.)
    if (!all_finite(m.x_err)) err = std::numeric_limits<double>::infinity();
    if (!(err <= 1.0)) {
      ++m.work.error_test_failures;
      m.dt = h * (std::isfinite(err) ? std::min(1.0, m.step_factor(err)) : 0.25);
      if (m.dt < 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(m.t))) {
        return fail(OdeStatus::kErrorTestFailure, "DOPRI5_ERR_FAILURE",
                    "the Dormand-Prince step fell to " + detail::number(m.dt) +
                        " s at t = " + detail::number(m.t) +
                        (std::isfinite(err) ? " (the error test keeps failing)"
                                            : " (the stages are not finite)") +
                        "; state: " + detail::format_state(m.x->view()));
      }
      continue;
    }
    // (A non-finite state has failed the error test already: only a finite limit is left.)
    const int bad = std::isfinite(m.options.state_limit)
                        ? detail::first_bad_entry(m.x_new->view(), m.options.state_limit)
                        : -1;
    if (bad >= 0) {
      const double v = m.x_new->v[static_cast<std::size_t>(bad)];
      return fail(
          std::isfinite(v) ? OdeStatus::kStateLimit : OdeStatus::kNonFiniteState,
          std::isfinite(v) ? "STATE_LIMIT" : "DOPRI5_NON_FINITE",
          "the Dormand-Prince step from t = " + detail::number(m.t) + " to " +
              detail::number(t_next) + " gave x[" + std::to_string(bad) +
              "] = " + detail::number(v) +
              (std::isfinite(v) ? " beyond state_limit = " + detail::number(m.options.state_limit)
                                : std::string(" (not finite)")) +
              "; state at t = " + detail::number(m.t) + ": " + detail::format_state(m.x->view()));
    }
    // Accepted: rotate the buffers (the start pair becomes x_begin/dxdt_begin, the new pair
    // the current point).
    ++m.work.steps;
    m.last_h = h;
    if (last && h < m.dt) {
      // A step cut short to land on t_out says nothing against the longer one: keep dt unless
      // the error allows more than dt, i.e. 0.9 err^(−1/(q+1)) h > dt, i.e. err < (0.9 h/dt)^(q+1)
      // (tested without the root: most steps of a sampled loop end here).
      const double ratio = Core::kSafety * h / m.dt;
      const double r2 = ratio * ratio;
      const double bound = m.is_bs32 ? r2 * ratio : r2 * r2 * ratio;
      if (err < bound) m.dt = std::max(m.dt, m.capped(h * m.step_factor(err)));
    } else {
      m.dt = m.capped(h * m.step_factor(err));
    }
    std::swap(m.x_begin, m.x);
    std::swap(m.dxdt_begin, m.dxdt);
    std::swap(m.x, m.x_new);
    std::swap(m.dxdt, m.dxdt_new);
    m.x_end = m.x;
    m.t_begin = m.t;
    m.t_end = t_next;
    m.dense_end = t_next;
    m.t = t_next;
    m.have_step = true;
    if (m.is_bs32 && m.t_begin + h != t_next) {
      // The last stage k4 = f(t + h, x_new) is f at the step's end unless t + h rounds
      // differently from t_out (a step stretched to land on it): then evaluate f at t_out
      // when a next step, the observer, the event functions or the dense output need it.
      if (m.t < t_out || observer || nr > 0) {
        rhs(m.t, m.x->data(), m.dxdt->data());
        ++m.work.rhs_evals;
      } else {
        m.have_step = false;  // no dense output past this call
      }
    }

    if (nr > 0) {
      roots(m.t_end, m.x->data(), m.g_end.data());
      // The earliest root among the functions that changed sign over the step.
      double t_root = std::numeric_limits<double>::infinity();
      for (int i = 0; i < nr; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const int s0 = sign_of(m.g_begin[k]);
        if (s0 == 0 || sign_of(m.g_end[k]) == s0) continue;
        if (m.g_end[k] == 0.0) {
          t_root = std::min(t_root, m.t_end);
          continue;
        }
        auto g_at = [&](double ts) {
          m.interpolate(ts, m.scratch);
          roots(ts, m.scratch.data(), m.g_root.data());
          return m.g_root[k];
        };
        const double tol_t = 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(m.t_end) + h);
        std::uintmax_t iterations = kRootEvaluations;
        const auto bracket = boost::math::tools::toms748_solve(
            g_at, m.t_begin, m.t_end, m.g_begin[k], m.g_end[k],
            [tol_t](double a, double b) { return std::abs(b - a) <= tol_t; }, iterations);
        // toms748_solve stops at the cap with whatever bracket it has: a root known only to
        // that bracket is a failure, not a best guess.
        if (!(std::abs(bracket.second - bracket.first) <= tol_t)) {
          return fail(OdeStatus::kRootFindingFailure, "DOPRI5_ROOT_NOT_CONVERGED",
                      "event function " + std::to_string(i) +
                          " changed sign between t = " + detail::number(m.t_begin) + " and " +
                          detail::number(m.t_end) + " but TOMS 748 left the bracket [" +
                          detail::number(bracket.first) + ", " + detail::number(bracket.second) +
                          "] after " + std::to_string(iterations) + " evaluations (tolerance " +
                          detail::number(tol_t) + " s); state at t = " + detail::number(m.t) +
                          ": " + detail::format_state(m.x->view()));
        }
        t_root = std::min(t_root, bracket.second);
      }
      if (std::isfinite(t_root)) {
        // Stop at the root: the state there from the dense output (into x_new, so that the
        // step's end stays for the dense output), and the functions that changed sign up to it.
        if (t_root < m.t_end) {
          m.interpolate(t_root, *m.x_new);
          std::swap(m.x, m.x_new);  // x_new keeps the step's end for the interpolant
          m.x_end = m.x_new;
        }
        m.t = t_root;
        m.dense_end = t_root;
        roots(t_root, m.x->data(), m.g_root.data());
        for (int i = 0; i < nr; ++i) {
          const auto k = static_cast<std::size_t>(i);
          const int s0 = sign_of(m.g_begin[k]);
          const int s1 = sign_of(m.g_root[k]);
          m.directions[k] = s0 != 0 && s1 != s0 ? -s0 : 0;
        }
        ++m.root_return_count;
        if (observer) observer(m.t_begin, t_root);
        OdeResult r{.t = m.t};
        r.root_found = true;
        return r;
      }
      m.g_begin = m.g_end;
    }
    if (observer) observer(m.t_begin, m.t_end);
  }
  return {.t = m.t};
}

template <class State>
void Core<State>::reinit(double t_new, std::span<const double> x_new_state) {
  std::copy(x_new_state.begin(), x_new_state.end(), x->v.begin());
  t = t_begin = t_end = dense_end = t_new;
  have_step = false;
  ++work.restarts;
}

template <class State>
void Core<State>::dense(double at, std::span<double> out) const {
  if (!have_step || at == t) {
    if (at != t) {
      throw std::invalid_argument("ErkIntegrator::dense: t = " + detail::number(at) +
                                  " but no step has been taken since t = " + detail::number(t));
    }
    const std::span<const double> now = x->view();
    std::copy(now.begin(), now.end(), out.begin());
    return;
  }
  const double fuzz = 1e-12 * std::max(std::abs(t_end), std::abs(t_end - t_begin));
  if (at < t_begin - fuzz || at > dense_end + fuzz) {
    throw std::invalid_argument("ErkIntegrator::dense: t = " + detail::number(at) +
                                " is outside the last step [" + detail::number(t_begin) + ", " +
                                detail::number(dense_end) + "]");
  }
  interpolate(at, dense_out);
  const std::span<const double> v = dense_out.view();
  std::copy(v.begin(), v.end(), out.begin());
}

}  // namespace

OdeResult ErkIntegrator::advance(RhsFunction rhs, RootFunction roots, double t_out,
                                 StepObserver observer) {
  return impl_->advance(rhs, roots, t_out, observer);
}

std::span<const int> ErkIntegrator::root_directions() const { return impl_->root_directions(); }

long ErkIntegrator::root_returns() const { return impl_->root_returns(); }

void ErkIntegrator::restart() { impl_->restart(); }

void ErkIntegrator::reinit(double t, std::span<const double> x) {
  detail::check_state("ErkIntegrator::reinit", n_, x);
  detail::check_time("ErkIntegrator::reinit", t);
  impl_->reinit(t, x);
}

void ErkIntegrator::dense(double t, std::span<double> out, int k) const {
  if (out.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("ErkIntegrator::dense: output has " + std::to_string(out.size()) +
                                " entries, expected n = " + std::to_string(n_));
  }
  if (k != 0) {
    throw std::invalid_argument("ErkIntegrator::dense: derivative order k = " + std::to_string(k) +
                                "; only k = 0 is available");
  }
  impl_->dense(t, out);
}

DenseInterval ErkIntegrator::dense_interval() const { return impl_->dense_interval(); }

double ErkIntegrator::time() const { return impl_->time(); }

std::span<const double> ErkIntegrator::state() const { return impl_->state(); }

ErkPair ErkIntegrator::pair() const { return impl_->pair(); }

OdeCounters ErkIntegrator::counters() const { return impl_->counters(); }

double ErkIntegrator::last_step() const { return impl_->last_step(); }

}  // namespace hevctl::sim
