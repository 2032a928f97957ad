// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/step_info.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "hevctl/test_support/bisect.h"

namespace hevctl::lti {
namespace {

// Independent reference: bisection on a closed-form response (no matrix exponential).
using test_support::bisect;

// Closed-form unit-step response of wn^2/(s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1.
double underdamped(double zeta, double wn, double t) {
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * wn * t) *
                 (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

TEST(StepInfo, FirstOrderHasClosedFormTimes) {
  // 1/(tau s + 1): RT = tau ln 9, ST = tau ln 50, no overshoot (analytic).
  const double tau = 2.0;
  const StepInfo i = step_info(TransferFunction(Polynomial{1.0}, Polynomial{tau, 1.0}));
  ASSERT_EQ(i.status, StepStatus::kOk) << i.message;
  EXPECT_NEAR(i.rise_time, tau * std::log(9.0), 1e-9);
  EXPECT_NEAR(i.settling_time, tau * std::log(50.0), 1e-9);
  EXPECT_EQ(i.overshoot, 0.0);
  EXPECT_DOUBLE_EQ(i.final_value, 1.0);
  EXPECT_DOUBLE_EQ(i.peak, 1.0);
  EXPECT_TRUE(std::isinf(i.peak_time));  // supremum approached, never attained
}

// Paper Table 3, RM-1 = 4/(s^2 + 2.8 s + 4): zeta = 0.7, wn = 2. The overshoot formula
// exp(-pi zeta / sqrt(1 - zeta^2)) is exact (Table 3 prints 4.6 %); Table 3's ST 2.86 s and RT
// 0.7 s are the textbook estimates 4/(zeta wn) and 1/(zeta wn), not MATLAB's exact definitions,
// so the exact times come from the closed-form response here.
TEST(StepInfo, ReferenceModelRm1AgainstClosedForm) {
  const double zeta = 0.7, wn = 2.0;
  const StepInfo i = step_info(TransferFunction(Polynomial{4.0}, Polynomial{1.0, 2.8, 4.0}));
  ASSERT_EQ(i.status, StepStatus::kOk) << i.message;
  const double os = 100.0 * std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(i.overshoot, os, 1e-7);
  EXPECT_NEAR(std::round(i.overshoot * 10) / 10, 4.6, 1e-12);  // Table 3
  const double tp = M_PI / (wn * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(i.peak_time, tp, 1e-6);
  EXPECT_NEAR(i.peak, 1.0 + os / 100, 1e-9);
  auto y = [&](double t) { return underdamped(zeta, wn, t); };
  const double t10 = bisect([&](double t) { return y(t) - 0.1; }, 0.0, tp);
  const double t90 = bisect([&](double t) { return y(t) - 0.9; }, 0.0, tp);
  EXPECT_NEAR(i.rise_time, t90 - t10, 1e-8);
  // Overshoot 4.6 % > 2 %: the last exit from the band is on the way down after the peak.
  const double ts = bisect([&](double t) { return y(t) - 1.02; }, tp, 2 * tp);
  EXPECT_NEAR(i.settling_time, ts, 1e-8);
  // Versus Table 3's estimates: RT 0.7 = 1/(zeta wn), ST 2.86 = 4/(zeta wn).
  EXPECT_NEAR(1.0 / (zeta * wn), 0.714, 1e-3);
  EXPECT_NEAR(4.0 / (zeta * wn), 2.857, 1e-3);
  EXPECT_GT(std::abs(i.rise_time - 0.7), 0.05);
}

TEST(StepInfo, ReferenceModelRm2IsCriticallyDamped) {
  // RM-2 = 4/(s+2)^2: y = 1 - e^{-2t}(1 + 2t), no overshoot (Table 3: OS 0.0).
  const StepInfo i = step_info(TransferFunction(Polynomial{4.0}, Polynomial{1.0, 4.0, 4.0}));
  ASSERT_EQ(i.status, StepStatus::kOk);
  auto y = [](double t) { return 1 - std::exp(-2 * t) * (1 + 2 * t); };
  const double t10 = bisect([&](double t) { return y(t) - 0.1; }, 0.0, 10.0);
  const double t90 = bisect([&](double t) { return y(t) - 0.9; }, 0.0, 10.0);
  const double ts = bisect([&](double t) { return y(t) - 0.98; }, 0.0, 10.0);
  EXPECT_NEAR(i.rise_time, t90 - t10, 1e-8);
  EXPECT_NEAR(i.settling_time, ts, 1e-8);
  EXPECT_EQ(i.overshoot, 0.0);
}

TEST(StepInfo, NegativeGainAndUndershoot) {
  // -2/(s+1): final -2, times as for 1/(s+1).
  const StepInfo n = step_info(TransferFunction(Polynomial{-2.0}, Polynomial{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(n.final_value, -2.0);
  EXPECT_NEAR(n.rise_time, std::log(9.0), 1e-9);
  EXPECT_DOUBLE_EQ(n.peak, 2.0);
  // Non-minimum phase (1 - s)/(s + 1)^2 dips below zero first: undershoot > 0.
  // y(t) = 1 - e^{-t}(1 + 2t)... min at t = 0.5 with value 1 - 2 e^{-0.5}... analytic:
  // Y = (1-s)/(s (s+1)^2) -> y = 1 - e^{-t} - 2 t e^{-t}; y' = e^{-t}(2t - 1) -> min at t = 1/2.
  const StepInfo u = step_info(TransferFunction(Polynomial{-1.0, 1.0}, Polynomial{1.0, 2.0, 1.0}));
  ASSERT_EQ(u.status, StepStatus::kOk);
  EXPECT_NEAR(u.undershoot, -100.0 * (1.0 - std::exp(-0.5) - std::exp(-0.5)), 1e-7);
}

// MATLAB stepinfo's definitions on the normalized response z = y / yfinal: Overshoot
// 100 max(0, max z - 1), Undershoot 100 max(0, -min z), Peak max |y|. Each case below has a
// closed form; the three extremes are independent, so a deep undershoot must not be reported
// as overshoot (issue 28: max |z| was taken as the overshoot).
TEST(StepInfo, NonMinimumPhaseDipIsUndershootNotOvershoot) {
  // (-5s + 1)/(s + 1)^2: Y = (-5s+1)/(s (s+1)^2) -> y = 1 - e^{-t} - 6 t e^{-t} (partial
  // fractions), y' = e^{-t}(6t - 5): one minimum at t = 5/6, y = 1 - 6 e^{-5/6}, then a
  // monotone rise to 1 from below: no overshoot, undershoot 100 (6 e^{-5/6} - 1) = 160.76 %.
  const StepInfo i = step_info(TransferFunction(Polynomial{-5.0, 1.0}, Polynomial{1.0, 2.0, 1.0}));
  ASSERT_EQ(i.status, StepStatus::kOk) << i.message;
  EXPECT_EQ(i.overshoot, 0.0);
  const double ymin = 1.0 - 6.0 * std::exp(-5.0 / 6.0);
  EXPECT_NEAR(i.undershoot, -100.0 * ymin, 1e-7);
  EXPECT_NEAR(i.peak, -ymin, 1e-9);
  EXPECT_NEAR(i.peak_time, 5.0 / 6.0, 1e-6);
  EXPECT_LE(i.settling_max, 1.0);
}

TEST(StepInfo, FeedthroughJumpBelowZeroIsUndershootAtTimeZero) {
  // (-2s + 1)/(s + 1) = -2 + 3/(s + 1): y = 1 - 3 e^{-t}, y(0+) = -2 (the feedthrough), then
  // monotone to 1: undershoot 200 %, overshoot 0, peak |y(0)| = 2 at t = 0.
  const StepInfo i = step_info(TransferFunction(Polynomial{-2.0, 1.0}, Polynomial{1.0, 1.0}));
  ASSERT_EQ(i.status, StepStatus::kOk) << i.message;
  EXPECT_EQ(i.overshoot, 0.0);
  EXPECT_NEAR(i.undershoot, 200.0, 1e-9);
  EXPECT_NEAR(i.peak, 2.0, 1e-12);
  EXPECT_EQ(i.peak_time, 0.0);
  // Rise from 10 % to 90 %: 1 - 3 e^{-t} = level -> t = ln(3 / (1 - level)).
  EXPECT_NEAR(i.rise_time, std::log(3.0 / 0.1) - std::log(3.0 / 0.9), 1e-9);
}

TEST(StepInfo, NonMinimumPhaseLoopUndershootsThenOvershoots) {
  // The loop: 0.1 (-5s+1)/(s+1)^2 under unity feedback, T = (-0.5 s + 0.1)/(s^2 +
  // 1.5 s + 1.1): poles -a +- jw, a = 0.75, w = sqrt(1.1 - a^2); yfinal = 0.1/1.1. With
  // y = yf + e^{-at}(c1 cos wt + c2 sin wt), y(0) = 0 and y'(0) = D-free impulse h(0) = -0.5:
  // c1 = -yf, c2 = (-0.5 + a c1)/w. y' = 0 where tan(wt) = (w c1 ... ) solved by bisection
  // on the closed form; the first extremum (the dip) is the undershoot, the second the
  // overshoot (12.31 %, the 0.102104 against 0.090909).
  const TransferFunction t(Polynomial{-0.5, 0.1}, Polynomial{1.0, 1.5, 1.1});
  const double a = 0.75;
  const double w = std::sqrt(1.1 - a * a);
  const double yf = 0.1 / 1.1;
  const double c1 = -yf;
  const double c2 = (-0.5 + a * c1) / w;
  auto y = [&](double tt) {
    return yf + std::exp(-a * tt) * (c1 * std::cos(w * tt) + c2 * std::sin(w * tt));
  };
  auto dy = [&](double tt) {
    return std::exp(-a * tt) *
           ((-a * c1 + w * c2) * std::cos(w * tt) + (-a * c2 - w * c1) * std::sin(w * tt));
  };
  const double half = M_PI / w;  // extrema of y are pi/w apart
  const double t_dip = bisect(dy, 1e-9, half);
  const double t_top = bisect(dy, t_dip + 1e-9, t_dip + half);
  const StepInfo i = step_info(t);
  ASSERT_EQ(i.status, StepStatus::kOk) << i.message;
  EXPECT_NEAR(i.final_value, yf, 1e-15);
  EXPECT_NEAR(i.overshoot, 100.0 * (y(t_top) / yf - 1.0), 1e-6);
  EXPECT_NEAR(i.overshoot, 12.31, 0.005);  // the 0.102104 / 0.090909
  EXPECT_NEAR(i.undershoot, -100.0 * y(t_dip) / yf, 1e-6);
  // The dip is deeper than the top is high: Peak = max |y| is the dip.
  ASSERT_GT(-y(t_dip), y(t_top));
  EXPECT_NEAR(i.peak, -y(t_dip), 1e-9);
  EXPECT_NEAR(i.peak_time, t_dip, 1e-6);
}

TEST(StepInfo, NegativeFinalValueMirrorsOvershootAndUndershoot) {
  // -1/(s^2 + s + 1) and (5s - 1)/(s + 1)^2 are the mirror images of 1/(s^2 + s + 1) and the
  // non-minimum-phase case above: the percentages are those of the positive responses
  // (zeta = 0.5: overshoot 100 exp(-pi zeta / sqrt(1 - zeta^2)) = 16.303 %).
  const StepInfo n = step_info(TransferFunction(Polynomial{-1.0}, Polynomial{1.0, 1.0, 1.0}));
  ASSERT_EQ(n.status, StepStatus::kOk) << n.message;
  EXPECT_NEAR(n.overshoot, 100.0 * std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 1e-7);
  EXPECT_EQ(n.undershoot, 0.0);
  EXPECT_NEAR(n.peak, 1.0 + std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 1e-9);
  EXPECT_LT(n.settling_min, n.settling_max);
  EXPECT_NEAR(n.settling_min, -n.peak, 1e-9);  // the most negative y is the mirrored peak
  const StepInfo m = step_info(TransferFunction(Polynomial{5.0, -1.0}, Polynomial{1.0, 2.0, 1.0}));
  ASSERT_EQ(m.status, StepStatus::kOk) << m.message;
  EXPECT_EQ(m.overshoot, 0.0);
  EXPECT_NEAR(m.undershoot, 100.0 * (6.0 * std::exp(-5.0 / 6.0) - 1.0), 1e-7);
}

TEST(StepInfo, UnstableAndZeroFinalValueGiveStatuses) {
  const StepInfo i = step_info(TransferFunction(Polynomial{1.0}, Polynomial{1.0, -1.0}));
  EXPECT_EQ(i.status, StepStatus::kUnstable);
  EXPECT_TRUE(std::isnan(i.rise_time));
  EXPECT_TRUE(std::isnan(i.settling_time));
  EXPECT_NE(i.message.find("unstable"), std::string::npos);
  const StepInfo integ = step_info(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 0.0}));
  EXPECT_EQ(integ.status, StepStatus::kUnstable);
  const StepInfo zero = step_info(TransferFunction(Polynomial{1.0, 0.0}, Polynomial{1.0, 1.0}));
  EXPECT_EQ(zero.status, StepStatus::kZeroFinalValue);
}

TEST(StepInfo, ShortExplicitHorizonIsNotSettled) {
  StepInfoOptions o;
  o.tfinal = 1.0;
  const StepInfo i = step_info(TransferFunction(Polynomial{1.0}, Polynomial{10.0, 1.0}), o);
  EXPECT_EQ(i.status, StepStatus::kNotSettled);
  EXPECT_TRUE(std::isnan(i.settling_time));
}

TEST(StepInfo, RejectsBadThresholds) {
  StepInfoOptions o;
  o.settling_threshold = 0.0;
  EXPECT_THROW(step_info(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}), o),
               std::invalid_argument);
  o.settling_threshold = 0.02;
  o.rise_low = 0.9;
  o.rise_high = 0.1;
  EXPECT_THROW(step_info(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}), o),
               std::invalid_argument);
}

TEST(StepInfo, UnconvergedRefinementIsASolverFailure) {
  // One evaluation per refinement cannot locate RM-1's 10 % crossing to 1e-13: the status says
  // so, instead of times from an unconverged estimate.
  StepInfoOptions o;
  o.max_iterations = 1;
  const StepInfo i = step_info(TransferFunction(Polynomial{4.0}, Polynomial{1.0, 2.8, 4.0}), o);
  EXPECT_EQ(i.status, StepStatus::kSolverFailure);
  EXPECT_EQ(to_string(i.status), "solver_failure");
  EXPECT_NE(i.message.find("rise-threshold crossing"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("max_iterations after 1 evaluations"), std::string::npos) << i.message;
  EXPECT_TRUE(std::isnan(i.rise_time));
  EXPECT_TRUE(std::isnan(i.peak_time));
  EXPECT_DOUBLE_EQ(i.final_value, 1.0);  // still meaningful
  o.max_iterations = 0;
  EXPECT_THROW(step_info(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}), o),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::lti
