// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hevctl/core/format.h"

namespace hevctl::sim {
namespace {

void check_increasing(std::span<const double> t, const char* who) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw std::invalid_argument(std::string(who) + ": t[" + std::to_string(i) +
                                  "] = " + core::format_value(t[i]) + " is not finite");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(std::string(who) + ": t is not strictly increasing: t[" +
                                  std::to_string(i) + "] = " + core::format_value(t[i]) +
                                  " after " + core::format_value(t[i - 1]));
    }
  }
}

// Linear interpolation of the log at tau (clamped to its span).
double interpolate(std::span<const double> t, std::span<const double> y, double tau) {
  if (tau <= t.front()) return y.front();
  if (tau >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tau);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double w = (tau - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

// ∫_a^b (t − t0)|e| dt with |e| linear from p (at a) to q (at b): Simpson, exact here.
double weighted_abs(double a, double b, double p, double q, double t0) {
  return (b - a) / 6.0 * ((a - t0) * (2.0 * p + q) + (b - t0) * (p + 2.0 * q));
}

}  // namespace

IntegralMetrics MetricQuadrature::metrics(const double* q) noexcept {
  return {q[kIae], q[kIse], q[kItae], q[kEffortAbs], q[kEffortSq], q[kThrottleTravel]};
}

IntegralMetrics integral_metrics(const Trajectory& tr) {
  const std::size_t n = tr.size();
  if (tr.v_ref.size() != n || tr.v.size() != n || tr.e_a.size() != n || tr.theta.size() != n) {
    throw std::invalid_argument(
        "integral_metrics: the columns t, v_ref, v, e_a, theta differ in "
        "length (" +
        std::to_string(n) + ", " + std::to_string(tr.v_ref.size()) + ", " +
        std::to_string(tr.v.size()) + ", " + std::to_string(tr.e_a.size()) + ", " +
        std::to_string(tr.theta.size()) + ")");
  }
  check_increasing(tr.t, "integral_metrics");
  IntegralMetrics m;
  if (n < 2) return m;
  const double t0 = tr.t.front();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = tr.t[k];
    const double b = tr.t[k + 1];
    const double h = b - a;
    const double e0 = tr.v_ref[k] - tr.v[k];
    const double e1 = tr.v_ref[k + 1] - tr.v[k + 1];
    m.ise += h * (e0 * e0 + e0 * e1 + e1 * e1) / 3.0;
    if (e0 * e1 >= 0.0) {
      m.iae += 0.5 * h * (std::abs(e0) + std::abs(e1));
      m.itae += weighted_abs(a, b, std::abs(e0), std::abs(e1), t0);
    } else {
      const double c = a + h * e0 / (e0 - e1);  // the zero crossing
      m.iae += 0.5 * ((c - a) * std::abs(e0) + (b - c) * std::abs(e1));
      m.itae +=
          weighted_abs(a, c, std::abs(e0), 0.0, t0) + weighted_abs(c, b, 0.0, std::abs(e1), t0);
    }
    m.effort_abs += h * std::abs(tr.e_a[k]);
    m.effort_sq += h * tr.e_a[k] * tr.e_a[k];
    m.throttle_travel += std::abs(tr.theta[k + 1] - tr.theta[k]);
  }
  return m;
}

StepWindow first_step_window(const ReferenceProfile& reference, double t0, double y0) {
  if (!std::holds_alternative<PiecewiseLinear>(reference.shape())) {
    throw std::invalid_argument("first_step_window: the reference '" + reference.name() +
                                "' is a sine: it has no step");
  }
  if (!std::isfinite(t0) || !std::isfinite(y0)) {
    throw std::invalid_argument("first_step_window: t0 = " + core::format_value(t0) +
                                ", y0 = " + core::format_value(y0) + " must be finite");
  }
  const double r0 = reference.value(t0);
  if (std::abs(y0 - r0) > 1e-9 * std::max(1.0, std::abs(r0))) {
    if (reference.derivative(t0) != 0.0) {
      throw std::invalid_argument(
          "first_step_window: the start is off the reference (y0 = " + core::format_value(y0) +
          ", r(t0) = " + core::format_value(r0) +
          ") but the reference is moving at t0 = " + core::format_value(t0));
    }
    return {t0, reference.next_breakpoint(t0), y0, r0};
  }
  const double t_start = reference.next_breakpoint(t0);
  if (!std::isfinite(t_start)) {
    throw std::invalid_argument("first_step_window: the reference '" + reference.name() +
                                "' never changes after t0 = " + core::format_value(t0));
  }
  const double t_reach = reference.next_breakpoint(t_start);
  if (!std::isfinite(t_reach)) {
    throw std::invalid_argument(
        "first_step_window: the reference '" + reference.name() +
        "' does not settle after its change at t = " + core::format_value(t_start));
  }
  return {t_start, reference.next_breakpoint(t_reach), reference.value(t_start),
          reference.value(t_reach)};
}

std::string_view to_string(StepMetricsStatus status) {
  return core::name_of(kStepMetricsStatusNames, status);
}

StepMetrics step_metrics(std::span<const double> t, std::span<const double> y, const StepWindow& w,
                         const StepMetricsOptions& o) {
  if (t.size() != y.size()) {
    throw std::invalid_argument("step_metrics: t has " + std::to_string(t.size()) +
                                " samples, y has " + std::to_string(y.size()));
  }
  check_increasing(t, "step_metrics");
  if (!std::isfinite(w.t_start) || !(w.t_end > w.t_start) || !std::isfinite(w.y_initial) ||
      !std::isfinite(w.y_final)) {
    throw std::invalid_argument(
        "step_metrics: bad window t_start = " + core::format_value(w.t_start) + ", t_end = " +
        core::format_value(w.t_end) + ", y_initial = " + core::format_value(w.y_initial) +
        ", y_final = " + core::format_value(w.y_final));
  }
  if (!(o.rise_low > 0.0 && o.rise_low < o.rise_high && o.rise_high < 1.0) ||
      !(o.settling_threshold > 0.0 && o.settling_threshold < 1.0)) {
    throw std::invalid_argument(
        "step_metrics: options rise_low = " + core::format_value(o.rise_low) +
        ", rise_high = " + core::format_value(o.rise_high) +
        ", settling_threshold = " + core::format_value(o.settling_threshold) +
        " must satisfy 0 < rise_low < rise_high < 1, 0 < threshold < 1");
  }
  StepMetrics m;
  m.window = w;
  const double t_end = std::min(w.t_end, t.empty() ? w.t_end : t.back());
  if (t.size() < 2 || w.t_start < t.front() || !(t_end > w.t_start)) {
    m.status = StepMetricsStatus::kNoData;
    m.message = "the log does not cover the window [" + core::format_value(w.t_start) + ", " +
                core::format_value(w.t_end) + "]";
    return m;
  }
  const double delta = w.y_final - w.y_initial;
  m.steady_state_error = w.y_final - interpolate(t, y, t_end);
  if (delta == 0.0) {
    m.status = StepMetricsStatus::kZeroStep;
    m.message = "y_final = y_initial = " + core::format_value(w.y_final) + ": no step to measure";
    return m;
  }
  // The window's samples, with interpolated end points.
  std::vector<double> tw;
  std::vector<double> yw;
  tw.push_back(w.t_start);
  yw.push_back(interpolate(t, y, w.t_start));
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > w.t_start && t[k] < t_end) {
      tw.push_back(t[k]);
      yw.push_back(y[k]);
    }
  }
  tw.push_back(t_end);
  yw.push_back(interpolate(t, y, t_end));
  const double sg = delta > 0.0 ? 1.0 : -1.0;
  const std::size_t n = tw.size();

  std::size_t ipeak = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (sg * yw[k] > sg * yw[ipeak]) ipeak = k;
  }
  m.peak = yw[ipeak];
  m.peak_time = tw[ipeak];
  m.overshoot_pct = 100.0 * std::max(0.0, sg * (yw[ipeak] - w.y_final)) / std::abs(delta);

  // First time sg (y − level) >= 0, interpolated; NaN if never.
  const auto first_crossing = [&](double level) {
    if (sg * (yw[0] - level) >= 0.0) return tw[0];
    for (std::size_t k = 1; k < n; ++k) {
      if (sg * (yw[k] - level) >= 0.0) {
        const double f = (level - yw[k - 1]) / (yw[k] - yw[k - 1]);
        return tw[k - 1] + f * (tw[k] - tw[k - 1]);
      }
    }
    return StepMetrics::kNaN;
  };
  const double t_low = first_crossing(w.y_initial + o.rise_low * delta);
  const double t_high = first_crossing(w.y_initial + o.rise_high * delta);
  m.rise_time = t_high - t_low;  // NaN when not risen

  const double band = o.settling_threshold * std::abs(delta);
  std::size_t last_out = n;  // none
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(yw[k] - w.y_final) > band) last_out = k;
  }
  if (last_out == n) {
    m.settling_time = 0.0;
  } else if (last_out + 1 < n) {
    const double edge = w.y_final + (yw[last_out] > w.y_final ? band : -band);
    const double f = (edge - yw[last_out]) / (yw[last_out + 1] - yw[last_out]);
    m.settling_time = tw[last_out] + f * (tw[last_out + 1] - tw[last_out]) - w.t_start;
  }
  if (std::isnan(m.rise_time)) {
    m.status = StepMetricsStatus::kNotRisen;
    m.message = "the output never reached " +
                core::format_value(w.y_initial + o.rise_high * delta) + " (" +
                core::format_value(100.0 * o.rise_high) +
                " % of the step) by t = " + core::format_value(t_end);
  } else if (std::isnan(m.settling_time)) {
    m.status = StepMetricsStatus::kNotSettled;
    m.message = "the output is outside the " + core::format_value(100.0 * o.settling_threshold) +
                " % band around " + core::format_value(w.y_final) +
                " at the window's end t = " + core::format_value(t_end);
  }
  return m;
}

StepMetrics step_metrics(const Trajectory& tr, const StepWindow& window,
                         const StepMetricsOptions& options) {
  return step_metrics(tr.t, tr.v, window, options);
}

}  // namespace hevctl::sim
