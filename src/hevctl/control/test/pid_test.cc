// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/pid.h"

#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/control/controller.h"

// Counts heap allocations, to check that update() allocates nothing.
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
std::atomic<long> g_allocations{0};
}  // namespace

// GCC pairs the std::free below with the replaced operator new only through this file, and warns
// (-Wmismatched-new-delete) that free() does not match new; here it does, by construction.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hevctl::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PidParameters params(double kp, double ki, double kd) {
  PidParameters p;
  p.gains = {kp, ki, kd};
  return p;
}

double step(PidController& c, double k, double r, double y) {
  return c.update({k * c.sample_period(), r, y, kNaN});
}

// ---- Each term against its continuous-time counterpart ------------------------------------

TEST(Pid, ProportionalOnlyIsKpTimesTheWeightedError) {
  // u = Kp (b r - y), eq (31) with Ki = Kd = 0 and setpoint weight b (Åström & Hägglund 2006,
  // Ch. 3): a static map, exact to rounding.
  PidParameters p = params(2.5, 0.0, 0.0);
  p.setpoint_weight_b = 0.6;
  PidController c(p);
  for (int k = 0; k < 50; ++k) {
    const double r = std::sin(0.3 * k);
    const double y = std::cos(0.7 * k);
    EXPECT_DOUBLE_EQ(step(c, k, r, y), 2.5 * (0.6 * r - y)) << "k = " << k;
  }
  EXPECT_EQ(c.name(), "pi");
}

TEST(Pid, IntegralOfAStepIsTheRampKiT) {
  // ∫0^t Ki·1 dτ = Ki t. Forward Euler is the ZOH equivalent of Ki/s (Franklin, Powell &
  // Workman 1998, Ch. 6), hence exact for the held step: u_k = Ki t_k. Backward Euler leads by
  // one sample, Tustin (with e_-1 = 0 from the reset at r = 0) by half a sample.
  const double ki = 3.0;
  const double h = 1e-3;
  struct Case {
    Discretization method;
    double lead;  // in samples
  };
  for (const Case& cs :
       {Case{Discretization::kForwardEuler, 0.0}, Case{Discretization::kBackwardEuler, 1.0},
        Case{Discretization::kTustin, 0.5}}) {
    PidParameters p = params(0.0, ki, 0.0);
    p.integral_method = cs.method;
    PidController c(p);
    for (int k = 0; k <= 2000; ++k) {
      const double expected = ki * (k + cs.lead) * h;
      ASSERT_NEAR(step(c, k, 1.0, 0.0), expected, 1e-12 * (1.0 + expected))
          << to_string(cs.method) << ", k = " << k;
    }
  }
}

// max over t_k in [0, horizon] of |u_k - exact(t_k)| for the law fed e(t_k).
double max_error(const PidParameters& p, const std::function<double(double)>& e,
                 const std::function<double(double)>& exact, double horizon) {
  PidController c(p);
  double worst = 0.0;
  const int n = static_cast<int>(std::lround(horizon / p.sample_period));
  for (int k = 0; k <= n; ++k) {
    const double t = k * p.sample_period;
    worst = std::max(worst, std::abs(step(c, k, e(t), 0.0) - exact(t)));
  }
  return worst;
}

TEST(Pid, IntegratorConvergenceOrders) {
  // e = sin(w t): ∫ Ki e = Ki (1 - cos w t)/w. Forward and backward Euler are first-order
  // rules, Tustin (the trapezoidal rule) second order (Franklin, Powell & Workman 1998, Ch. 6):
  // halving h divides the error by 2, resp. 4.
  const double ki = 2.0;
  const double w = 3.0;
  const auto e = [&](double t) { return std::sin(w * t); };
  const auto exact = [&](double t) { return ki * (1.0 - std::cos(w * t)) / w; };
  for (const auto& [method, order] :
       {std::pair{Discretization::kForwardEuler, 1}, std::pair{Discretization::kBackwardEuler, 1},
        std::pair{Discretization::kTustin, 2}}) {
    PidParameters p = params(0.0, ki, 0.0);
    p.integral_method = method;
    p.sample_period = 4e-3;
    const double e1 = max_error(p, e, exact, 2.0);
    p.sample_period = 2e-3;
    const double e2 = max_error(p, e, exact, 2.0);
    EXPECT_NEAR(e1 / e2, std::pow(2.0, order), 0.1 * std::pow(2.0, order)) << to_string(method);
  }
}

TEST(Pid, FilteredDerivativeOfAStep) {
  // Kd s/(Tf s + 1) applied to a unit step: Kd/Tf e^{-t/Tf}. The ZOH (step-invariant)
  // equivalent reproduces it exactly at the samples (Franklin, Powell & Workman 1998, Ch. 6);
  // backward Euler is first order in h; Tustin treats the sampled step as a ramp over the
  // sample before t = 0, so it matches the response delayed by h/2, to second order.
  const double kd = 0.3;
  const double tf = 0.02;
  const auto exact = [&](double t) { return kd / tf * std::exp(-t / tf); };
  const auto unit = [](double) { return 1.0; };
  PidParameters p = params(0.0, 0.0, kd);
  p.filter_time_constant = tf;

  p.derivative_method = Discretization::kZeroOrderHold;
  EXPECT_LT(max_error(p, unit, exact, 0.2), 1e-12 * kd / tf);

  p.derivative_method = Discretization::kBackwardEuler;
  {
    // The exact difference equation: d_k = (Tf/(Tf + h))^k / (Tf + h).
    PidController c(p);
    const double h = p.sample_period;
    for (int k = 0; k < 100; ++k) {
      EXPECT_NEAR(step(c, k, 1.0, 0.0), kd * std::pow(tf / (tf + h), k) / (tf + h),
                  1e-12 * kd / tf);
    }
    p.sample_period = 1e-3;
    const double e1 = max_error(p, unit, exact, 0.2);
    p.sample_period = 5e-4;
    const double e2 = max_error(p, unit, exact, 0.2);
    EXPECT_NEAR(e1 / e2, 2.0, 0.2);
    // The largest error is at t = 0: (Kd/Tf) h/(Tf + h), 4.8 % of the peak at h/Tf = 1/20.
    EXPECT_NEAR(e1, kd / tf * 1e-3 / (tf + 1e-3), 1e-12);
  }

  p.derivative_method = Discretization::kTustin;
  {
    const auto delayed = [&](double t) { return exact(t + 0.5 * p.sample_period); };
    p.sample_period = 1e-3;
    const double e1 = max_error(p, unit, delayed, 0.2);
    p.sample_period = 5e-4;
    const double e2 = max_error(p, unit, delayed, 0.2);
    EXPECT_NEAR(e1 / e2, 4.0, 0.4);
  }
}

// The analytic response of C(s) = Kp + Ki/s + Kd s/(Tf s + 1) to e = sin(w t) from rest:
// x = sin/(Tf s + 1) = (sin wt - w Tf cos wt + w Tf e^{-t/Tf})/(1 + w² Tf²), derivative term
// Kd (e - x)/Tf.
double pid_sine_response(const PidGains& g, double tf, double w, double t) {
  const double s = std::sin(w * t);
  const double x =
      (s - w * tf * std::cos(w * t) + w * tf * std::exp(-t / tf)) / (1.0 + w * w * tf * tf);
  return g.kp * s + g.ki * (1.0 - std::cos(w * t)) / w + g.kd * (s - x) / tf;
}

TEST(Pid, WholeLawConvergesToTheContinuousPid) {
  // The paper's gains (eq 31, Section 6: Kp = 9, Ki = 0.1, Kd = 0.3) with N = 10, Tf = 1/300 s.
  // Tustin for both parts is second order, the default (forward-Euler integral,
  // backward-Euler derivative) first order.
  const PidGains g{9.0, 0.1, 0.3};
  const double tf = g.kd / (g.kp * 10.0);
  const double w = 20.0;
  const auto e = [&](double t) { return std::sin(w * t); };
  const auto exact = [&](double t) { return pid_sine_response(g, tf, w, t); };
  PidParameters p = params(g.kp, g.ki, g.kd);
  ASSERT_NEAR(PidController(p).filter_time_constant(), tf, 1e-15);
  for (const auto& [integral, derivative, order] :
       {std::tuple{Discretization::kTustin, Discretization::kTustin, 2},
        std::tuple{Discretization::kForwardEuler, Discretization::kBackwardEuler, 1}}) {
    p.integral_method = integral;
    p.derivative_method = derivative;
    p.sample_period = 2e-4;
    const double e1 = max_error(p, e, exact, 0.5);
    p.sample_period = 1e-4;
    const double e2 = max_error(p, e, exact, 0.5);
    EXPECT_NEAR(e1 / e2, std::pow(2.0, order), 0.15 * std::pow(2.0, order))
        << to_string(integral) << " + " << to_string(derivative);
  }
}

TEST(Pid, DerivativeKickOnErrorButNotOnMeasurement) {
  // A unit reference step reaches the derivative term as Kd/(Tf + h) at the first sample with
  // derivative on error (backward Euler), and not at all with derivative on measurement; a step
  // of the measurement acts identically on both (Åström & Hägglund 2006, Ch. 3).
  PidParameters p = params(1.0, 0.0, 0.3);
  PidController on_error(p);
  p.derivative_on = DerivativeOn::kMeasurement;
  PidController on_measurement(p);
  const double tf = on_error.filter_time_constant();
  const double h = p.sample_period;
  step(on_error, 0, 1.0, 0.0);
  step(on_measurement, 0, 1.0, 0.0);
  EXPECT_NEAR(on_error.diagnostics().derivative, 0.3 / (tf + h), 1e-12);
  EXPECT_EQ(on_measurement.diagnostics().derivative, 0.0);
  on_error.reset({});
  on_measurement.reset({});
  EXPECT_DOUBLE_EQ(step(on_error, 0, 0.0, 1.0), step(on_measurement, 0, 0.0, 1.0));
}

// ---- Limits and anti-windup ---------------------------------------------------------------

TEST(Pid, OutputLimitsAreRespected) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> signal(-5.0, 5.0);
  for (const AntiWindup aw :
       {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    PidParameters p = params(3.0, 20.0, 0.05);
    p.u_min = -1.5;
    p.u_max = 0.5;
    p.anti_windup = aw;
    PidController c(p);
    for (int k = 0; k < 5000; ++k) {
      const double u = step(c, k, signal(rng), signal(rng));
      ASSERT_GE(u, p.u_min);
      ASSERT_LE(u, p.u_max);
      const Diagnostics d = c.diagnostics();
      ASSERT_EQ(d.output, u);
      ASSERT_EQ(d.saturated, d.unsaturated_output < p.u_min || d.unsaturated_output > p.u_max);
      ASSERT_NEAR(d.proportional + d.integral + d.derivative, d.unsaturated_output,
                  1e-12 * (1.0 + std::abs(d.unsaturated_output)));
    }
  }
}

TEST(Pid, WhileSaturatedClampingHoldsAndBackCalculationTracks) {
  // Open loop: y = 0, r = 1, Kp = 2 puts v above u_max = 1 for good.
  //  none:             I_k = Ki t_k grows without bound;
  //  clamping:         I stays at its initial 0 (every step would push v further out);
  //  back-calculation: I_k+1 = I_k + Ki h e + (h/Tt)(u_max - P - I_k) has the fixed point
  //                    I* = u_max - P + Ki Tt e, i.e. v* - u_max = Ki Tt e (Åström & Hägglund
  //                    2006, Ch. 3), approached with the factor 1 - h/Tt per sample.
  const double ki = 4.0;
  PidParameters p = params(2.0, ki, 0.0);
  p.u_max = 1.0;
  const double tt = 2.0 / ki;  // the PI default Tt = Ti
  const int n = 10000;         // 10 s = 20 Tt
  for (const AntiWindup aw :
       {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    p.anti_windup = aw;
    PidController c(p);
    ASSERT_DOUBLE_EQ(c.tracking_time_constant(), tt);
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(step(c, k, 1.0, 0.0), 1.0);
      ASSERT_TRUE(c.diagnostics().saturated);
      if (aw == AntiWindup::kClamping) {
        ASSERT_EQ(c.integrator(), 0.0);
        ASSERT_TRUE(c.diagnostics().integration_stopped);
      }
    }
    const double h = p.sample_period;
    switch (aw) {
      case AntiWindup::kNone:
        EXPECT_NEAR(c.integrator(), ki * n * h, 1e-9);
        break;
      case AntiWindup::kClamping:
        EXPECT_EQ(c.integrator(), 0.0);
        break;
      case AntiWindup::kBackCalculation:
        EXPECT_NEAR(c.integrator(), 1.0 - 2.0 + ki * tt * 1.0, 1e-7);
        EXPECT_NEAR(c.diagnostics().unsaturated_output - 1.0, ki * tt, 1e-7);
        break;
    }
  }
}

struct Recovery {
  double overshoot = 0.0;      // max(y) - r
  double settling_time = 0.0;  // last time |y - r| > 2 % r
  double peak_integrator = 0.0;
};

// A PI with |u| <= 1 on the plant dy/dt = -y + u, discretized exactly (ZOH), asked for r = 0.95
// from rest: the output stays at the limit for ~3 s, long enough to wind a plain integrator up.
Recovery recovery(AntiWindup aw) {
  PidParameters p = params(2.0, 4.0, 0.0);
  p.u_min = -1.0;
  p.u_max = 1.0;
  p.anti_windup = aw;
  PidController c(p);
  const double r = 0.95;
  const double a = std::exp(-p.sample_period);
  double y = 0.0;
  Recovery out;
  for (int k = 0; k < 20000; ++k) {
    const double u = step(c, k, r, y);
    out.peak_integrator = std::max(out.peak_integrator, c.diagnostics().integral);
    y = a * y + (1.0 - a) * u;
    out.overshoot = std::max(out.overshoot, y - r);
    if (std::abs(y - r) > 0.02 * r) out.settling_time = (k + 1) * p.sample_period;
  }
  return out;
}

TEST(Pid, AntiWindupRecoversFasterThanNone) {
  // Reference: the plain integrator ("none") winds up while u = u_max, then overshoots and
  // settles late; both anti-windup schemes must beat it (Åström & Hägglund 2006, Ch. 3).
  const Recovery none = recovery(AntiWindup::kNone);
  const Recovery clamp = recovery(AntiWindup::kClamping);
  const Recovery back = recovery(AntiWindup::kBackCalculation);
  EXPECT_GT(none.overshoot, 0.02);
  EXPECT_LT(clamp.overshoot, 0.5 * none.overshoot);
  EXPECT_LT(back.overshoot, 0.5 * none.overshoot);
  EXPECT_LT(clamp.settling_time, 0.8 * none.settling_time);
  EXPECT_LT(back.settling_time, 0.8 * none.settling_time);
  EXPECT_LT(clamp.peak_integrator, none.peak_integrator);
  EXPECT_LT(back.peak_integrator, none.peak_integrator);
  std::printf(
      "recovery: overshoot none %.4f clamping %.4f back-calc %.4f; settling %.3f %.3f %.3f s\n",
      none.overshoot, clamp.overshoot, back.overshoot, none.settling_time, clamp.settling_time,
      back.settling_time);
}

// ---- Reset, gains, copies ------------------------------------------------------------------

std::vector<double> run_sequence(PidController& c, int n) {
  std::vector<double> u(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) u[k] = step(c, k, std::sin(0.01 * k), 0.3 * std::cos(0.02 * k));
  return u;
}

TEST(Pid, ResetRestartsTheSameTrajectory) {
  PidParameters p = params(1.5, 2.0, 0.1);
  p.u_min = -1.0;
  p.u_max = 1.0;
  PidController c(p);
  const std::vector<double> first = run_sequence(c, 3000);
  c.reset({});
  EXPECT_EQ(run_sequence(c, 3000), first);
  PidController fresh(p);
  EXPECT_EQ(run_sequence(fresh, 3000), first);
}

TEST(Pid, BumplessStartAtTrim) {
  // At an equilibrium (r0 = y0) the first output equals the trim output, for every integrator
  // discretization (e = 0, so no integration step changes it) and for a P law (a bias).
  for (const Discretization m :
       {Discretization::kForwardEuler, Discretization::kBackwardEuler, Discretization::kTustin}) {
    PidParameters p = params(9.0, 0.1, 0.3);
    p.integral_method = m;
    p.u_min = 0.0;
    p.u_max = 1.5707963267948966;
    PidController c(p);
    c.reset({2.0, 20.0, 20.0, 0.4});
    EXPECT_NEAR(c.update({2.0, 20.0, 20.0, kNaN}), 0.4, 1e-15) << to_string(m);
    EXPECT_NEAR(c.update({2.001, 20.0, 20.0, kNaN}), 0.4, 1e-15) << to_string(m);
  }
  PidController p_only(params(2.0, 0.0, 0.0));
  p_only.reset({0.0, 1.0, 0.5, 3.0});
  EXPECT_DOUBLE_EQ(p_only.update({0.0, 1.0, 0.5, kNaN}), 3.0);
}

TEST(Pid, ResetAndUpdateRejectBadValues) {
  PidParameters p = params(1.0, 1.0, 0.0);
  p.u_min = -12.0;
  p.u_max = 12.0;
  PidController c(p);
  EXPECT_THAT(
      [&] {
        c.reset({0.0, 0.0, 0.0, 20.0});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("20 outside the limits [-12, 12]")));
  EXPECT_THROW(c.reset({0.0, kNaN, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THAT(
      [&] {
        c.update({0.25, 1.0, kNaN, kNaN});
      },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("t = 0.25 s"), HasSubstr("measurement = nan"))));
}

TEST(Pid, GainChangesKeepTheIntegratorAndRederiveTimeConstants) {
  PidController c(params(2.0, 5.0, 0.0));
  for (int k = 0; k < 100; ++k) step(c, k, 1.0, 0.0);
  const double u_before = step(c, 100, 1.0, 0.0);
  // A Ki change: the I term is kept, so with forward Euler the output moves by exactly one
  // increment of the old gain, Ki h e (Åström & Hägglund 2006, Ch. 3, bumpless parameter changes).
  c.set_gains({2.0, 50.0, 0.0});
  const double u_after = step(c, 101, 1.0, 0.0);
  EXPECT_NEAR(u_after - u_before, 5.0 * c.sample_period(), 1e-12);
  // Tf = Kd/(Kp N) and Tt = sqrt(Kd/Ki) follow the new gains.
  c.set_gains({4.0, 1.0, 0.4});
  EXPECT_DOUBLE_EQ(c.filter_time_constant(), 0.4 / (4.0 * 10.0));
  EXPECT_DOUBLE_EQ(c.tracking_time_constant(), std::sqrt(0.4 / 1.0));
  // An invalid change throws and leaves everything as it was.
  const PidController copy = c;
  EXPECT_THROW(c.set_gains({-1.0, 1.0, 0.4}), std::invalid_argument);
  EXPECT_THROW(c.set_gains({0.0, 1.0, 0.4}), std::invalid_argument);  // Tf = Kd/(0 N)
  EXPECT_EQ(c.gains().kp, copy.gains().kp);
  EXPECT_EQ(c.filter_time_constant(), copy.filter_time_constant());
}

TEST(Pid, DefaultTrackingTimeConstants) {
  // Åström & Hägglund (2006, Ch. 3): Tt = sqrt(Ti Td) = sqrt(Kd/Ki) for a PID, Ti for a PI,
  // floored at h; no integral action: no tracking.
  EXPECT_DOUBLE_EQ(PidController(params(9.0, 0.1, 0.3)).tracking_time_constant(), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(PidController(params(2.0, 4.0, 0.0)).tracking_time_constant(), 0.5);
  EXPECT_DOUBLE_EQ(PidController(params(0.0, 4.0, 0.0)).tracking_time_constant(), 1e-3);
  EXPECT_EQ(PidController(params(2.0, 0.0, 0.1)).tracking_time_constant(), kInf);
}

TEST(Pid, CloneAndCopyCarryTheState) {
  PidController c(params(1.0, 3.0, 0.05));
  run_sequence(c, 500);
  std::unique_ptr<Controller> clone = c.clone();
  PidController copy = c;
  for (int k = 500; k < 800; ++k) {
    const double r = std::sin(0.01 * k);
    const double u = step(c, k, r, 0.0);
    EXPECT_EQ(clone->update({k * 1e-3, r, 0.0, kNaN}), u);
    EXPECT_EQ(step(copy, k, r, 0.0), u);
  }
  EXPECT_EQ(clone->name(), "pid");
  EXPECT_EQ(clone->sample_period(), 1e-3);
}

TEST(Pid, UpdateDoesNotAllocate) {
  PidParameters p = params(9.0, 0.1, 0.3);
  p.u_min = 0.0;
  p.u_max = 1.57;
  PidController c(p);
  Controller& law = c;
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int k = 0; k < 100000; ++k) {
    sum += law.update({k * 1e-3, 20.0 + std::sin(1e-3 * k), 19.0, kNaN});
    sum += law.diagnostics().integral;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // A self-tuning law changes the gains every sample: set_gains() must not allocate either.
  const long before_gains = g_allocations.load();
  for (int k = 0; k < 10000; ++k) {
    c.set_gains({9.0 + 1e-4 * k, 0.1, 0.3 - 1e-5 * k});
    sum += c.update({k * 1e-3, 20.0, 19.5, kNaN});
  }
  EXPECT_EQ(g_allocations.load() - before_gains, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

// ---- Validation ----------------------------------------------------------------------------

TEST(Pid, BadParametersThrowQuotingTheValues) {
  struct Case {
    const char* what;
    std::function<void(PidParameters&)> edit;
    const char* message_part;
  };
  const std::vector<Case> cases = {
      {"negative kp", [](PidParameters& p) { p.gains.kp = -1.0; }, "kp = -1;"},
      {"negative ki", [](PidParameters& p) { p.gains.ki = -0.5; }, "ki = -0.5;"},
      {"NaN kd", [](PidParameters& p) { p.gains.kd = kNaN; }, "kd = nan;"},
      {"infinite kp", [](PidParameters& p) { p.gains.kp = kInf; }, "kp = inf;"},
      {"zero h", [](PidParameters& p) { p.sample_period = 0.0; }, "h = 0 s"},
      {"negative h", [](PidParameters& p) { p.sample_period = -1e-3; }, "h = -0.001 s"},
      {"N = 0", [](PidParameters& p) { p.filter_n = 0.0; }, "N = 0;"},
      {"negative N", [](PidParameters& p) { p.filter_n = -5.0; }, "N = -5;"},
      {"negative Tf", [](PidParameters& p) { p.filter_time_constant = -0.1; }, "Tf = -0.1 s"},
      {"u_min > u_max",
       [](PidParameters& p) {
         p.u_min = 2.0;
         p.u_max = 1.0;
       },
       "u_min = 2, u_max = 1"},
      {"NaN u_max", [](PidParameters& p) { p.u_max = kNaN; }, "u_max = nan"},
      {"infinite b", [](PidParameters& p) { p.setpoint_weight_b = kInf; },
       "setpoint_weight_b = inf"},
      {"Tt below h", [](PidParameters& p) { p.tracking_time_constant = 5e-4; },
       "Tt = 0.0005 s is below the sample period h = 0.001 s"},
      {"Tf undefined for kp = 0",
       [](PidParameters& p) {
         p.gains.kp = 0.0;
         p.gains.kd = 0.3;
       },
       "undefined for kp = 0 (kd = 0.3)"},
      {"forward-Euler derivative",
       [](PidParameters& p) { p.derivative_method = Discretization::kForwardEuler; },
       "derivative_method = forward-euler"},
      {"Tustin without filter",
       [](PidParameters& p) {
         p.filter_n = kInf;
         p.derivative_method = Discretization::kTustin;
       },
       "tustin needs Tf > 0, got Tf = 0 (kd = 0.3, filter_n = inf)"},
      {"c with derivative on measurement",
       [](PidParameters& p) {
         p.derivative_on = DerivativeOn::kMeasurement;
         p.setpoint_weight_c = 0.5;
       },
       "setpoint_weight_c = 0.5"},
      {"out-of-range enum", [](PidParameters& p) { p.anti_windup = static_cast<AntiWindup>(7); },
       "anti_windup = 7"},
  };
  ASSERT_GE(cases.size(), 8u);
  for (const Case& cs : cases) {
    PidParameters p = params(9.0, 0.1, 0.3);
    cs.edit(p);
    EXPECT_THAT([&] { PidController c(p); },
                ThrowsMessage<std::invalid_argument>(
                    AllOf(HasSubstr("PidParameters: "), HasSubstr(cs.message_part))))
        << cs.what;
  }
  // The unfiltered backward difference (N = inf) and Tf = 0 are legal with backward Euler.
  PidParameters unfiltered = params(9.0, 0.1, 0.3);
  unfiltered.filter_n = kInf;
  EXPECT_EQ(PidController(unfiltered).filter_time_constant(), 0.0);
}

TEST(Pid, NamesRoundTripAndUnknownNamesAreListed) {
  for (const AntiWindup a :
       {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    EXPECT_EQ(parse_anti_windup(to_string(a)), a);
  }
  for (const Discretization d : {Discretization::kForwardEuler, Discretization::kBackwardEuler,
                                 Discretization::kTustin, Discretization::kZeroOrderHold}) {
    EXPECT_EQ(parse_discretization(to_string(d)), d);
  }
  EXPECT_EQ(parse_derivative_on("measurement"), DerivativeOn::kMeasurement);
  EXPECT_EQ(to_string(AntiWindup::kBackCalculation), "back-calculation");
  EXPECT_THAT([&] { parse_anti_windup("tracking"); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("'tracking'"), HasSubstr("none, clamping, back-calculation"))));
}

// ---- Continuous-time realization ------------------------------------------------------------

std::complex<double> pid_formula(const PidGains& g, double tf, std::complex<double> s) {
  return g.kp + g.ki / s + g.kd * s / (tf * s + 1.0);
}

TEST(Pid, ContinuousStateSpaceMatchesTheTransferFunction) {
  // C(jw) = Kp + Ki/(jw) + Kd jw/(Tf jw + 1) (eq 31 with the first-order derivative filter),
  // at frequencies from well below the PI zero to well above the filter pole.
  struct Case {
    PidGains g;
    int states;
  };
  for (const Case& cs :
       {Case{{9.0, 0.1, 0.3}, 2}, Case{{26.0, 38.0, 0.0}, 1}, Case{{2.0, 0.0, 0.5}, 1},
        Case{{0.0, 3.0, 0.0}, 1}, Case{{4.0, 0.0, 0.0}, 0}}) {
    PidController c(params(cs.g.kp, cs.g.ki, cs.g.kd));
    const double tf = c.filter_time_constant();
    const std::optional<lti::StateSpace> ss = c.continuous_state_space();
    ASSERT_TRUE(ss.has_value());
    EXPECT_EQ(ss->nstates(), cs.states);
    const lti::TransferFunction tfun = c.continuous_transfer_function();
    for (const double w : {1e-3, 0.01, 0.1, 1.0, 10.0, 300.0, 1e4}) {
      const std::complex<double> s(0.0, w);
      const std::complex<double> expected = pid_formula(cs.g, tf, s);
      EXPECT_NEAR(std::abs((*ss)(s)(0, 0) - expected), 0.0, 1e-12 * std::abs(expected))
          << "Kp " << cs.g.kp << " Ki " << cs.g.ki << " Kd " << cs.g.kd << " w " << w;
      EXPECT_NEAR(std::abs(tfun(s) - expected), 0.0, 1e-12 * std::abs(expected));
    }
  }
}

TEST(Pid, TwoDofRealizationWithSetpointWeights) {
  // u = [b Kp + Ki/s + c Kd s/(Tf s+1)] r - [Kp + Ki/s + Kd s/(Tf s+1)] y
  // (Åström & Hägglund 2006, Ch. 3, set-point weighting); derivative on measurement is c = 0.
  const PidGains g{9.0, 0.1, 0.3};
  for (const DerivativeOn on : {DerivativeOn::kError, DerivativeOn::kMeasurement}) {
    PidParameters p = params(g.kp, g.ki, g.kd);
    p.setpoint_weight_b = 0.5;
    p.setpoint_weight_c = on == DerivativeOn::kError ? 0.2 : 1.0;
    p.derivative_on = on;
    const double c_eff = on == DerivativeOn::kError ? 0.2 : 0.0;
    PidController c(p);
    const double tf = c.filter_time_constant();
    const lti::StateSpace ss = c.continuous_state_space_two_dof();
    ASSERT_EQ(ss.ninputs(), 2);
    for (const double w : {0.01, 1.0, 100.0, 1e4}) {
      const std::complex<double> s(0.0, w);
      const Eigen::MatrixXcd value = ss(s);
      const std::complex<double> cr = 0.5 * g.kp + g.ki / s + c_eff * g.kd * s / (tf * s + 1.0);
      EXPECT_NEAR(std::abs(value(0, 0) - cr), 0.0, 1e-12 * std::abs(cr));
      EXPECT_NEAR(std::abs(value(0, 1) + pid_formula(g, tf, s)), 0.0,
                  1e-12 * std::abs(pid_formula(g, tf, s)));
    }
  }
}

TEST(Pid, UnfilteredDerivativeHasNoStateSpace) {
  PidParameters p = params(9.0, 0.1, 0.3);
  p.filter_time_constant = 0.0;
  PidController c(p);
  EXPECT_THROW(c.continuous_state_space(), std::domain_error);
  // Its transfer function is the improper Kp + Ki/s + Kd s = (Kd s² + Kp s + Ki)/s.
  const lti::TransferFunction tfun = c.continuous_transfer_function();
  EXPECT_FALSE(tfun.is_proper());
  EXPECT_EQ(tfun.num(), (lti::Polynomial{0.3, 9.0, 0.1}));
  EXPECT_EQ(tfun.den(), (lti::Polynomial{1.0, 0.0}));
}

TEST(Pid, InterfaceDefaultsAndPiFactory) {
  const PidParameters p = pi_parameters({26.0, 38.0}, -12.0, 12.0);
  EXPECT_EQ(p.gains.kd, 0.0);
  EXPECT_EQ(p.anti_windup, AntiWindup::kBackCalculation);
  EXPECT_THROW(pi_parameters({26.0, 38.0}, 12.0, -12.0), std::invalid_argument);
  PidController c(p);
  const Diagnostics before = c.diagnostics();
  EXPECT_TRUE(std::isnan(before.output));
  EXPECT_TRUE(std::isnan(before.sliding_variable));
  c.update({0.0, 0.1, 0.0, kNaN});
  const Diagnostics after = c.diagnostics();
  EXPECT_DOUBLE_EQ(after.output, 26.0 * 0.1);
  EXPECT_EQ(after.kp, 26.0);
  EXPECT_TRUE(std::isnan(after.model_output));  // a PID has no reference model
}

}  // namespace
}  // namespace hevctl::control
