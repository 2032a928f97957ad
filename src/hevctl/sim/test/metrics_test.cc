// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/metrics.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/lti/step_info.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/sim/ode/ode.h"

namespace hevctl::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Trajectory error_log(const std::vector<double>& t, const std::vector<double>& e) {
  Trajectory tr;
  for (std::size_t k = 0; k < t.size(); ++k) tr.push_back({.t = t[k], .v_ref = e[k], .v = 0.0});
  return tr;
}

TEST(IntegralMetrics, ExactForAPiecewiseLinearErrorWithAZeroCrossing) {
  // e(t) = 1 − 2t on [0, 1]: ∫|e| = 1/2, ∫e² = 1/3, ∫t|e| = 1/24 + 5/24 = 1/4 (by hand).
  Trajectory tr = error_log({0.0, 1.0}, {1.0, -1.0});
  tr.e_a = {2.0, 5.0};  // held: 2 V over [0, 1]
  tr.theta = {0.0, 0.3};
  const IntegralMetrics m = integral_metrics(tr);
  EXPECT_NEAR(m.iae, 0.5, 1e-15);
  EXPECT_NEAR(m.ise, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(m.itae, 0.25, 1e-15);
  EXPECT_NEAR(m.effort_abs, 2.0, 1e-15);
  EXPECT_NEAR(m.effort_sq, 4.0, 1e-15);
  EXPECT_NEAR(m.throttle_travel, 0.3, 1e-15);
}

TEST(IntegralMetrics, ConvergeOnASampledSine) {
  // e = sin t on [0, 2π]: ∫|e| = 4, ∫e² = π, ∫t|e| = π + 3π = 4π (integration by parts).
  // The piecewise-linear interpolant's error is O(Δt²) = 4e-7 here: 1e-6 tolerance.
  std::vector<double> t, e;
  const int n = 10000;
  for (int k = 0; k <= n; ++k) {
    t.push_back(2 * kPi * k / n);
    e.push_back(std::sin(t.back()));
  }
  Trajectory tr = error_log(t, e);
  tr.e_a = e;
  tr.theta = e;
  const IntegralMetrics m = integral_metrics(tr);
  EXPECT_NEAR(m.iae, 4.0, 1e-6);
  EXPECT_NEAR(m.ise, kPi, 1e-6);
  EXPECT_NEAR(m.itae, 4 * kPi, 1e-5);
  EXPECT_NEAR(m.throttle_travel, 4.0, 1e-6);  // total variation of sin over a period
  EXPECT_NEAR(m.effort_sq, kPi, 1e-3);        // left rectangles: O(Δt)
}

TEST(MetricQuadrature, StatesIntegratedByCvodeMatchTheExactIntegrals) {
  // The quadrature states with e = sin t, e_a = 2 cos t, dθ/dt = cos t, integrated by CVODE
  // over [0, 2π] (the |·| kinks at π/2, π, 3π/2 are handled by its error control):
  // IAE = 4, ISE = π, ITAE = 4π, ∫|e_a| = 8, ∫e_a² = 4π, travel = 4.
  std::array<double, MetricQuadrature::kSize> q0{};
  CvodeIntegrator cv(MetricQuadrature::kSize, 0.0, q0, {.rtol = 1e-10, .atol = 1e-12});
  const auto f = [](double t, const double*, double* dq) {
    MetricQuadrature::derivatives(t, std::sin(t), 2.0 * std::cos(t), std::cos(t), dq);
  };
  ASSERT_TRUE(cv.advance_to(f, 2 * kPi).ok());
  const IntegralMetrics m = MetricQuadrature::metrics(cv.state().data());
  EXPECT_NEAR(m.iae, 4.0, 1e-7);
  EXPECT_NEAR(m.ise, kPi, 1e-7);
  EXPECT_NEAR(m.itae, 4 * kPi, 1e-6);
  EXPECT_NEAR(m.effort_abs, 8.0, 1e-7);
  EXPECT_NEAR(m.effort_sq, 4 * kPi, 1e-7);
  EXPECT_NEAR(m.throttle_travel, 4.0, 1e-7);
}

// ---- Step metrics ------------------------------------------------------------------------

// y(t) of 1/(s² + s + 1) from rest (ζ = 0.5, ω_n = 1), sampled every dt.
void second_order_step(double dt, double t_end, std::vector<double>& t, std::vector<double>& y) {
  const double zeta = 0.5, wd = std::sqrt(1 - zeta * zeta);
  for (double s = 0.0; s <= t_end + 1e-12; s += dt) {
    t.push_back(s);
    y.push_back(1 - std::exp(-zeta * s) * (std::cos(wd * s) + zeta / wd * std::sin(wd * s)));
  }
}

TEST(StepMetrics, MatchLtiStepInfoOnASecondOrderResponse) {
  // Reference: hevctl::lti::step_info (MATLAB stepinfo definitions, crossings refined on the
  // exact response) for 1/(s² + s + 1); overshoot also in closed form, 100 e^{−πζ/√(1−ζ²)}
  // = 16.303 %. On a 1-ms log the linear interpolation errs by O(dt²) in the crossings and
  // O(dt²) in the peak: 1e-4 (s, %).
  std::vector<double> t, y;
  second_order_step(1e-3, 30.0, t, y);
  const StepMetrics m = step_metrics(t, y, {0.0, 30.0, 0.0, 1.0});
  const lti::StepInfo ref = lti::step_info(lti::TransferFunction({1.0}, {1.0, 1.0, 1.0}));
  ASSERT_EQ(m.status, StepMetricsStatus::kOk) << m.message;
  EXPECT_NEAR(m.overshoot_pct, 100 * std::exp(-kPi * 0.5 / std::sqrt(0.75)), 1e-4);
  EXPECT_NEAR(m.overshoot_pct, ref.overshoot, 1e-4);
  EXPECT_NEAR(m.rise_time, ref.rise_time, 1e-4);
  EXPECT_NEAR(m.settling_time, ref.settling_time, 1e-4);
  EXPECT_NEAR(m.peak_time, kPi / std::sqrt(0.75), 1e-3);
  EXPECT_NEAR(m.steady_state_error, 1.0 - y.back(), 1e-12);
}

TEST(StepMetrics, ShiftedAndScaledStepGivesTheSameTimes) {
  // The paper's first ramp window shape: from 20 to 32 m/s starting at t = 6 s.
  std::vector<double> t0, y0;
  second_order_step(1e-3, 6.0, t0, y0);
  std::vector<double> t, y;
  t.reserve(t0.size());
  y.reserve(t0.size());
  for (std::size_t k = 0; k < t0.size(); ++k) {
    t.push_back(6.0 + t0[k]);
    y.push_back(20.0 + 12.0 * y0[k]);
  }
  const StepMetrics base = step_metrics(t0, y0, {0.0, 6.0, 0.0, 1.0});
  const StepMetrics m = step_metrics(t, y, {6.0, 12.0, 20.0, 32.0});
  EXPECT_NEAR(m.overshoot_pct, base.overshoot_pct, 1e-9);
  EXPECT_NEAR(m.rise_time, base.rise_time, 1e-9);
  EXPECT_NEAR(m.settling_time, base.settling_time, 1e-9);
  // A downward step mirrors.
  std::vector<double> down(y0.size());
  for (std::size_t k = 0; k < y0.size(); ++k) down[k] = 32.0 - 8.0 * y0[k];
  const StepMetrics d = step_metrics(t0, down, {0.0, 6.0, 32.0, 24.0});
  EXPECT_NEAR(d.overshoot_pct, base.overshoot_pct, 1e-9);
  EXPECT_NEAR(d.settling_time, base.settling_time, 1e-9);
}

TEST(StepMetrics, StatusesForResponsesThatDoNotRiseOrSettle) {
  std::vector<double> t = {0.0, 1.0, 2.0, 3.0};
  const StepMetrics slow =
      step_metrics(t, std::vector<double>{0.0, 0.2, 0.4, 0.5}, {0.0, 3.0, 0.0, 1.0});
  EXPECT_EQ(slow.status, StepMetricsStatus::kNotRisen);
  EXPECT_TRUE(std::isnan(slow.rise_time));
  EXPECT_NEAR(slow.steady_state_error, 0.5, 1e-15);
  const StepMetrics ringing =
      step_metrics(t, std::vector<double>{0.0, 1.0, 1.5, 0.5}, {0.0, 3.0, 0.0, 1.0});
  EXPECT_EQ(ringing.status, StepMetricsStatus::kNotSettled);
  EXPECT_NEAR(ringing.overshoot_pct, 50.0, 1e-12);
  EXPECT_EQ(step_metrics(t, std::vector<double>{1, 1, 1, 1}, {0.0, 3.0, 1.0, 1.0}).status,
            StepMetricsStatus::kZeroStep);
  EXPECT_EQ(step_metrics(t, std::vector<double>{0, 1, 1, 1}, {5.0, 9.0, 0.0, 1.0}).status,
            StepMetricsStatus::kNoData);
  EXPECT_THROW(step_metrics(t, std::vector<double>{0, 1}, {0.0, 3.0, 0.0, 1.0}),
               std::invalid_argument);
  EXPECT_THROW(step_metrics(t, std::vector<double>{0, 1, 1, 1}, {2.0, 1.0, 0.0, 1.0}),
               std::invalid_argument);
}

TEST(FirstStepWindow, StandingAndSteadyStartsOnThePaperProfile) {
  const ReferenceProfile p = paper_drive_profile();
  const StepWindow standing = first_step_window(p, 0.0, 0.0);
  EXPECT_EQ(standing.t_start, 0.0);
  EXPECT_EQ(standing.t_end, 6.0);
  EXPECT_EQ(standing.y_initial, 0.0);
  EXPECT_EQ(standing.y_final, 20.0);
  const StepWindow steady = first_step_window(p, 0.0, 20.0);
  EXPECT_EQ(steady.t_start, 6.0);
  EXPECT_EQ(steady.t_end, 12.0);
  EXPECT_EQ(steady.y_initial, 20.0);
  EXPECT_EQ(steady.y_final, 32.0);
  EXPECT_THROW(first_step_window(throttle_sine_reference(), 0.0, 0.0), std::invalid_argument);
  const ReferenceProfile flat(PiecewiseLinear({0.0}, {20.0}), "flat");
  EXPECT_THROW(first_step_window(flat, 0.0, 20.0), std::invalid_argument);
  const StepWindow off = first_step_window(flat, 0.0, 15.0);  // no breakpoint: to the log's end
  EXPECT_TRUE(std::isinf(off.t_end));
}

}  // namespace
}  // namespace hevctl::sim
