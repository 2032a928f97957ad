// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/rk4.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/sim/ode/ode_support.h"

namespace hevctl::sim {

Rk4Integrator::Rk4Integrator(int n, double t0, std::span<const double> x0,
                             const Rk4Options& options)
    : n_(n), options_(options), t_(t0), t_last_(t0) {
  detail::check_state("Rk4Integrator", n, x0);
  detail::check_time("Rk4Integrator", t0);
  if (!(options.step > 0.0) || !std::isfinite(options.step)) {
    throw std::invalid_argument("Rk4Integrator: step = " + detail::number(options.step) +
                                " s must be finite and > 0");
  }
  if (options.max_steps < 1) {
    throw std::invalid_argument("Rk4Integrator: max_steps = " + std::to_string(options.max_steps) +
                                " < 1");
  }
  if (!(options.state_limit > 0.0)) {
    throw std::invalid_argument(
        "Rk4Integrator: state_limit = " + detail::number(options.state_limit) + " must be > 0");
  }
  x_.assign(x0.begin(), x0.end());
  x_last_ = x_;
  k_.assign(4 * static_cast<std::size_t>(n), 0.0);
  tmp_.assign(static_cast<std::size_t>(n), 0.0);
}

OdeResult Rk4Integrator::fail(OdeStatus status, std::string_view flag_name,
                              std::string message) const {
  OdeResult r;
  r.status = status;
  r.flag_name = flag_name;
  r.t = t_;
  r.state = x_;
  r.message = std::move(message);
  return r;
}

OdeResult Rk4Integrator::advance_to(RhsFunction rhs, JacobianFunction /*jacobian*/, double t_out,
                                    StepObserver observer) {
  return advance_to(rhs, t_out, observer);
}

OdeResult Rk4Integrator::advance_to(RhsFunction rhs, double t_out, StepObserver observer) {
  if (!rhs) throw std::invalid_argument("Rk4Integrator::advance_to: empty right-hand side");
  detail::check_forward("Rk4Integrator::advance_to", t_, t_out);
  if (t_out == t_) return {.t = t_};
  const double t0 = t_;
  const double span = t_out - t0;
  // Equal steps no longer than options_.step; the 1e-9 keeps roundoff in span/step (e.g.
  // 0.001/0.001 evaluated as 1.0000000000000002) from adding a step.
  const double ratio = std::ceil(span / options_.step - 1e-9);
  if (ratio > static_cast<double>(options_.max_steps)) {
    return fail(OdeStatus::kTooMuchWork, "RK4_TOO_MUCH_WORK",
                "RK4 would need " + detail::number(ratio) + " steps of at most " +
                    detail::number(options_.step) + " s from t = " + detail::number(t0) +
                    " to t_out = " + detail::number(t_out) +
                    ", more than max_steps = " + std::to_string(options_.max_steps));
  }
  const long steps = std::max(1L, static_cast<long>(ratio));
  const double h = span / static_cast<double>(steps);
  const std::size_t n = x_.size();
  double* k1 = k_.data();
  double* k2 = k1 + n;
  double* k3 = k2 + n;
  double* k4 = k3 + n;
  double* tmp = tmp_.data();
  for (long s = 0; s < steps; ++s) {
    const double ts = s == 0 ? t0 : t0 + static_cast<double>(s) * h;
    const double te = s + 1 == steps ? t_out : t0 + static_cast<double>(s + 1) * h;
    const double hs = te - ts;
    rhs(ts, x_.data(), k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x_[i] + 0.5 * hs * k1[i];
    rhs(ts + 0.5 * hs, tmp, k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x_[i] + 0.5 * hs * k2[i];
    rhs(ts + 0.5 * hs, tmp, k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x_[i] + hs * k3[i];
    rhs(te, tmp, k4);
    counters_.rhs_evals += 4;
    for (std::size_t i = 0; i < n; ++i) {
      tmp[i] = x_[i] + hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    const int bad = detail::first_bad_entry(std::span<const double>(tmp, n), options_.state_limit);
    if (bad >= 0) {
      const double v = tmp[bad];
      const bool finite = std::isfinite(v);
      return fail(finite ? OdeStatus::kStateLimit : OdeStatus::kNonFiniteState,
                  finite ? "STATE_LIMIT" : "RK4_NON_FINITE",
                  "the RK4 step from t = " + detail::number(ts) + " to " + detail::number(te) +
                      " gave x[" + std::to_string(bad) + "] = " + detail::number(v) +
                      (finite ? " beyond state_limit = " + detail::number(options_.state_limit)
                              : std::string(" (not finite)")) +
                      "; state at t = " + detail::number(ts) + ": " + detail::format_state(x_));
    }
    std::copy(x_.begin(), x_.end(), x_last_.begin());
    std::copy(tmp, tmp + n, x_.begin());
    t_last_ = ts;
    t_ = te;
    ++counters_.steps;
    if (observer) observer(ts, te);
  }
  return {.t = t_};
}

void Rk4Integrator::restart() { ++counters_.restarts; }

void Rk4Integrator::reinit(double t, std::span<const double> x) {
  detail::check_state("Rk4Integrator::reinit", n_, x);
  detail::check_time("Rk4Integrator::reinit", t);
  std::copy(x.begin(), x.end(), x_.begin());
  std::copy(x.begin(), x.end(), x_last_.begin());
  t_ = t;
  t_last_ = t;
  ++counters_.restarts;
}

void Rk4Integrator::dense(double t, std::span<double> out, int k) const {
  if (out.size() != x_.size()) {
    throw std::invalid_argument("Rk4Integrator::dense: output has " + std::to_string(out.size()) +
                                " entries, expected n = " + std::to_string(n_));
  }
  if (k != 0 && k != 1) {
    throw std::invalid_argument("Rk4Integrator::dense: derivative order k = " + std::to_string(k) +
                                " must be 0 or 1");
  }
  const double h = t_ - t_last_;
  if (h == 0.0) {
    if (t != t_) {
      throw std::invalid_argument("Rk4Integrator::dense: t = " + detail::number(t) +
                                  " but no step has been taken since t = " + detail::number(t_));
    }
    if (k == 0) {
      std::copy(x_.begin(), x_.end(), out.begin());
      return;
    }
    throw std::invalid_argument("Rk4Integrator::dense: no step taken yet, no derivative");
  }
  const double fuzz = 1e-12 * std::max(std::abs(t_), std::abs(h));
  if (t < t_last_ - fuzz || t > t_ + fuzz) {
    throw std::invalid_argument("Rk4Integrator::dense: t = " + detail::number(t) +
                                " is outside the last step [" + detail::number(t_last_) + ", " +
                                detail::number(t_) + "]");
  }
  const double th = (t - t_last_) / h;
  const double th2 = th * th;
  const double th3 = th2 * th;
  const std::size_t n = x_.size();
  const double* k1 = k_.data();
  const double* k2 = k1 + n;
  const double* k3 = k2 + n;
  const double* k4 = k3 + n;
  if (k == 0) {
    const double b1 = th - 1.5 * th2 + 2.0 / 3.0 * th3;
    const double b23 = th2 - 2.0 / 3.0 * th3;
    const double b4 = -0.5 * th2 + 2.0 / 3.0 * th3;
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = x_last_[i] + h * (b1 * k1[i] + b23 * (k2[i] + k3[i]) + b4 * k4[i]);
    }
  } else {
    // d/dt = (1/h) d/dθ, and the h in front cancels.
    const double d1 = 1.0 - 3.0 * th + 2.0 * th2;
    const double d23 = 2.0 * th - 2.0 * th2;
    const double d4 = -th + 2.0 * th2;
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = d1 * k1[i] + d23 * (k2[i] + k3[i]) + d4 * k4[i];
    }
  }
}

}  // namespace hevctl::sim
