// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/tuning.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/control/pid.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::control {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

lti::TransferFunction tf(std::initializer_list<double> num, std::initializer_list<double> den) {
  return lti::TransferFunction(lti::Polynomial(num), lti::Polynomial(den));
}

void print(const char* label, const PiTuning& t) {
  std::printf(
      "%s: Kp = %.6g V/rad, Ki = %.6g V/(rad s), Ti = %.6g s | wc = %.6g rad/s, PM = %.6g deg, "
      "GM = %.6g dB at %.6g rad/s | OS = %.4g %%, RT = %.4g s, ST = %.4g s | ZOH phase loss "
      "%.3g deg, largest unsaturated step %.4g rad\n",
      label, t.gains.kp, t.gains.ki, t.integral_time, t.margins.gain_crossover,
      t.margins.phase_margin_deg, t.margins.gain_margin_db, t.margins.phase_crossover,
      t.step.overshoot, t.step.rise_time, t.step.settling_time, t.sampling_phase_loss_deg,
      t.largest_unsaturated_step);
}

TEST(PaperPidGains, AreSectionSixsNumbers) {
  // Paper, Section 6: "Kp = 9, Ki = 0.1 and Kd = 0.3" (data/paper.toml [pid]).
  const PidGains g = paper_pid_gains();
  EXPECT_EQ(g.kp, 9.0);
  EXPECT_EQ(g.ki, 0.1);
  EXPECT_EQ(g.kd, 0.3);
}

TEST(PaperPidGains, OuterLoopParameters) {
  const PidParameters p = paper_pid_parameters();
  EXPECT_EQ(p.u_min, 0.0);
  EXPECT_DOUBLE_EQ(p.u_max, M_PI / 2);
  const PidController c(p);
  EXPECT_EQ(c.name(), "pid");
  EXPECT_DOUBLE_EQ(c.filter_time_constant(), 0.3 / 90.0);
  EXPECT_EQ(p.anti_windup, AntiWindup::kClamping);
  EXPECT_THROW(paper_pid_parameters(0.0), std::invalid_argument);
}

TEST(ThrottlePi, NominalDesignMeetsItsSpecification) {
  // Certificates on the continuous loop C·G with G = eq (16) at Table 1's nominal values, all
  // from hevctl::lti: the loop crosses 0 dB once, at the designed frequency, with the specified
  // phase margin; the closed loop is Hurwitz; the step response meets the limits below.
  const PiTuning t = tune_throttle_pi(plant::nominal_parameters());
  print("nominal eq (16), lambda rule, PM 70", t);
  ASSERT_EQ(t.status, TuningStatus::kOk) << t.message;
  EXPECT_EQ(t.spec.supply_voltage, 12.0);
  // The PI zero -1/Ti is a root of the plant's denominator (the lambda rule's cancellation).
  EXPECT_NEAR(t.plant.den()(-1.0 / t.integral_time), 0.0, 1e-9 * t.plant.den().coefficient(0));
  EXPECT_NEAR(t.gains.ki, t.gains.kp / t.integral_time, 1e-12 * t.gains.ki);
  ASSERT_EQ(t.margins.all_gain_crossovers.size(), 1u);
  EXPECT_NEAR(t.margins.gain_crossover, t.design_crossover, 1e-9 * t.design_crossover);
  EXPECT_NEAR(t.margins.phase_margin_deg, 70.0, 1e-7);
  EXPECT_GT(t.margins.gain_margin_db, 30.0);
  EXPECT_TRUE(t.margins.closed_loop_stable);
  for (const auto& p : t.closed_loop_poles) EXPECT_LT(p.real(), 0.0);
  ASSERT_EQ(t.step.status, lti::StepStatus::kOk) << t.step.message;
  EXPECT_NEAR(t.step.final_value, 1.0, 1e-12);  // integral action: no steady-state error
  EXPECT_LT(t.step.overshoot, 2.0);
  EXPECT_LT(t.step.rise_time, 0.2);
  EXPECT_LT(t.step.settling_time, 0.3);
  // Crossover ≈ 9 rad/s: the 1 ms ZOH costs wc h/2 ≈ 0.26 deg of the 70.
  EXPECT_NEAR(t.sampling_phase_loss_deg, t.design_crossover * 5e-4 * 180.0 / M_PI, 1e-12);
  EXPECT_LT(t.sampling_phase_loss_deg, 0.5);
  EXPECT_NEAR(t.largest_unsaturated_step, 12.0 / t.gains.kp, 1e-12);
}

TEST(ThrottlePi, PrintedEq17AgainstOctave) {
  // tools/reference/control_pi_tuning.m (GNU Octave 7.3, octave-control's margin and step on the
  // printed eq 17) printed: lambda PM = 70: Kp = 25.92280099, Ki = 38.32000864,
  // Ti = 0.676482128, wc = 9.043889917, GM = 37.12862388 dB at 131.0825925 rad/s; step
  // overshoot 1.28869 %, rise 0.15922 s, settling 0.24535 s (on a 1e-5 s grid).
  const PiTuning t = tune_pi(plant::paper_transfer_function("G_ETCS"));
  print("printed eq (17), lambda rule, PM 70", t);
  ASSERT_EQ(t.status, TuningStatus::kOk) << t.message;
  EXPECT_NEAR(t.gains.kp, 25.92280099, 1e-7);
  EXPECT_NEAR(t.gains.ki, 38.32000864, 1e-7);
  EXPECT_NEAR(t.integral_time, 0.676482128, 1e-9);
  EXPECT_NEAR(t.design_crossover, 9.043889917, 1e-8);
  EXPECT_NEAR(t.margins.gain_margin_db, 37.12862388, 1e-7);
  EXPECT_NEAR(t.margins.phase_crossover, 131.0825925, 1e-6);
  EXPECT_NEAR(t.step.overshoot, 1.28869, 1e-4);
  EXPECT_NEAR(t.step.rise_time, 0.15922, 2e-5);
  EXPECT_NEAR(t.step.settling_time, 0.24535, 2e-5);
}

TEST(ThrottlePi, CrossoverRuleAgainstOctave) {
  // Same script: wc = 8 rad/s, PM = 60 deg: Kp = 21.26638743, Ki = 70.95793493,
  // GM = 38.17524687 dB; overshoot 13.741 %, rise 0.15404 s, settling 0.86308 s.
  PiTuningSpec spec;
  spec.rule = PiTuningRule::kCrossover;
  spec.crossover_frequency = 8.0;
  spec.phase_margin_deg = 60.0;
  const PiTuning t = tune_pi(plant::paper_transfer_function("G_ETCS"), spec);
  print("printed eq (17), crossover rule, wc 8, PM 60", t);
  ASSERT_EQ(t.status, TuningStatus::kOk) << t.message;
  EXPECT_NEAR(t.gains.kp, 21.26638743, 1e-7);
  EXPECT_NEAR(t.gains.ki, 70.95793493, 1e-7);
  EXPECT_NEAR(t.margins.gain_crossover, 8.0, 1e-9);
  EXPECT_NEAR(t.margins.phase_margin_deg, 60.0, 1e-7);
  EXPECT_NEAR(t.margins.gain_margin_db, 38.17524687, 1e-7);
  EXPECT_NEAR(t.step.overshoot, 13.741, 1e-3);
  EXPECT_NEAR(t.step.settling_time, 0.86308, 2e-5);
}

TEST(ThrottlePi, InfeasibleCrossoverIsAStatusWithTheNumbers) {
  // At 40 rad/s eq (17)'s phase is about -148 deg: PM = 60 would need 28 deg of lead, which a
  // PI (phase in (-90, 0) deg) cannot give.
  PiTuningSpec spec;
  spec.rule = PiTuningRule::kCrossover;
  spec.crossover_frequency = 40.0;
  spec.phase_margin_deg = 60.0;
  const PiTuning t = tune_throttle_pi(plant::nominal_parameters(), spec);
  EXPECT_EQ(t.status, TuningStatus::kInfeasible);
  EXPECT_TRUE(std::isnan(t.gains.kp));
  EXPECT_THAT(t.message, HasSubstr("wc = 40 rad/s"));
  EXPECT_THAT(t.message, HasSubstr("a PI contributes between -90 and 0 deg"));
  EXPECT_THROW(pi_parameters(t), std::invalid_argument);
}

TEST(ThrottlePi, NominalDesignOnTheTable1Corners) {
  // The nominal PI on eq (16) at Table 1's lower and upper columns (eq 6 J and B): the loop stays
  // stable (certificate: stability_margins' Hurwitz test). The lower corner has 3.4 times less
  // inertia (J = 0.0062 vs 0.021 kg m^2) and crosses over at about 20 rad/s with PM about 39 deg
  // (18.6 % overshoot); the upper corner keeps PM about 71 deg at about 4.6 rad/s. The nominal
  // design is robustly stable, not robustly well damped over the box.
  const PiTuning nominal = tune_throttle_pi(plant::nominal_parameters());
  ASSERT_EQ(nominal.status, TuningStatus::kOk);
  for (const auto column : {plant::TableColumn::kLower, plant::TableColumn::kUpper}) {
    const lti::TransferFunction g = plant::etcs_transfer_function(plant::table1_parameters(column));
    const lti::TransferFunction loop = nominal.controller * g;
    const lti::StabilityMargins m = lti::stability_margins(loop);
    const lti::StepInfo s = lti::step_info(lti::feedback(loop));
    std::printf("%s: PM = %.4g deg at %.4g rad/s, GM = %.4g dB; OS %.3g %%, ST %.3g s\n",
                column == plant::TableColumn::kLower ? "lower" : "upper", m.phase_margin_deg,
                m.gain_crossover, m.gain_margin_db, s.overshoot, s.settling_time);
    EXPECT_TRUE(m.closed_loop_stable);
    EXPECT_GT(m.phase_margin_deg, 35.0);
    EXPECT_GT(m.gain_margin_db, 20.0);
  }
}

TEST(ThrottlePi, SampledLoopFollowsTheContinuousDesign) {
  // The sampled PI (h = 1 ms, pi_parameters()) on eq (16) discretized exactly for the held
  // voltage (x_k+1 = Φ x_k + Γ u_k, [Φ Γ; 0 I] = exp([A B; 0 0] h); Franklin, Powell & Workman
  // 1998, Ch. 4): a 0.1 rad step (Kp · 0.1 ≈ 2.6 V, below the 12 V supply) has the continuous
  // loop's overshoot and settling time up to the ~h/2 delay of the hold.
  const PiTuning t = tune_throttle_pi(plant::nominal_parameters());
  ASSERT_EQ(t.status, TuningStatus::kOk);
  const PidParameters p = pi_parameters(t);
  EXPECT_EQ(p.u_min, -12.0);
  EXPECT_EQ(p.u_max, 12.0);
  EXPECT_EQ(p.anti_windup, AntiWindup::kBackCalculation);
  const lti::StateSpace g = lti::ss(t.plant);
  const int n = g.nstates();
  const double h = p.sample_period;
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + 1, n + 1);
  big.topLeftCorner(n, n) = g.a() * h;
  big.topRightCorner(n, 1) = g.b() * h;
  const Eigen::MatrixXd e = big.exp();
  const Eigen::MatrixXd phi = e.topLeftCorner(n, n);
  const Eigen::VectorXd gamma = e.topRightCorner(n, 1);

  const auto run = [&](double reference, AntiWindup aw, double* max_voltage) {
    PidParameters q = p;
    q.anti_windup = aw;
    PidController c(q);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    double peak = 0.0;
    double settling = 0.0;
    *max_voltage = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double y = (g.c() * x)(0, 0);
      peak = std::max(peak, y);
      if (std::abs(y - reference) > 0.02 * reference) settling = k * h;
      const double u = c.update({k * h, reference, y, kNaN});
      *max_voltage = std::max(*max_voltage, std::abs(u));
      x = phi * x + gamma * u;
    }
    return std::pair{100.0 * (peak - reference) / reference, settling};
  };
  double vmax = 0.0;
  const auto [overshoot, settling] = run(0.1, AntiWindup::kBackCalculation, &vmax);
  std::printf(
      "sampled 0.1 rad step: OS %.4g %% (continuous %.4g), ST %.4g s (continuous %.4g), "
      "peak |e_a| %.3g V\n",
      overshoot, t.step.overshoot, settling, t.step.settling_time, vmax);
  EXPECT_LT(vmax, 12.0);
  EXPECT_NEAR(overshoot, t.step.overshoot, 0.3);
  EXPECT_NEAR(settling, t.step.settling_time, 0.01);
  // A 1.2 rad step saturates the supply; back-calculation keeps the overshoot near the linear
  // one, the plain integrator does not.
  const auto [os_back, st_back] = run(1.2, AntiWindup::kBackCalculation, &vmax);
  EXPECT_EQ(vmax, 12.0);
  const auto [os_none, st_none] = run(1.2, AntiWindup::kNone, &vmax);
  std::printf(
      "sampled 1.2 rad step (saturating): OS %.4g %% / ST %.4g s with back-calculation, "
      "%.4g %% / %.4g s without anti-windup\n",
      os_back, st_back, os_none, st_none);
  EXPECT_LT(os_back, os_none);
  EXPECT_LE(st_back, st_none);
}

TEST(TunePi, UnsupportedPlantsComeBackAsStatus) {
  struct Case {
    const char* what;
    lti::TransferFunction g;
    PiTuningRule rule;
    const char* message_part;
  };
  const std::vector<Case> cases = {
      {"unstable", tf({1.0}, {1.0, -1.0}), PiTuningRule::kLambda, "has a pole at 1"},
      {"right-half-plane zero", tf({-1.0, 1.0}, {1.0, 3.0, 2.0}), PiTuningRule::kLambda,
       "minimum-phase"},
      {"negative gain", tf({-1.0}, {1.0, 3.0, 2.0}), PiTuningRule::kLambda, "G(0) = -0.5"},
      {"complex slowest pole", tf({10.0}, {1.0, 10.2, 3.0, 10.0}), PiTuningRule::kLambda,
       "is complex"},
      {"static gain", tf({2.0}, {1.0}), PiTuningRule::kLambda, "static gain"},
  };
  for (const Case& cs : cases) {
    PiTuningSpec spec;
    spec.rule = cs.rule;
    const PiTuning t = tune_pi(cs.g, spec);
    EXPECT_EQ(t.status, TuningStatus::kUnsupportedPlant) << cs.what;
    EXPECT_THAT(t.message, HasSubstr(cs.message_part)) << cs.what << ": " << t.message;
  }
  // A first-order plant under the lambda rule is L = Kp/(Ti s) · k: phase -90 deg at every
  // frequency, so no Kp gives PM = 70 deg exactly.
  const PiTuning first = tune_pi(tf({2.0}, {1.0, 4.0}));
  EXPECT_EQ(first.status, TuningStatus::kInfeasible);
  EXPECT_THAT(first.message, HasSubstr("never reaches"));
}

TEST(TunePi, BadSpecificationsThrowQuotingTheValue) {
  struct Case {
    std::function<void(PiTuningSpec&)> edit;
    const char* message_part;
  };
  const std::vector<Case> cases = {
      {[](PiTuningSpec& s) { s.phase_margin_deg = 0.0; }, "phase_margin_deg = 0;"},
      {[](PiTuningSpec& s) { s.phase_margin_deg = 95.0; }, "phase_margin_deg = 95;"},
      {[](PiTuningSpec& s) { s.phase_margin_deg = kNaN; }, "phase_margin_deg = nan;"},
      {[](PiTuningSpec& s) { s.supply_voltage = -12.0; }, "supply_voltage = -12 V"},
      {[](PiTuningSpec& s) { s.sample_period = 0.0; }, "sample_period = 0 s"},
      {[](PiTuningSpec& s) { s.rule = PiTuningRule::kCrossover; },
       "crossover_frequency = nan rad/s"},
      {[](PiTuningSpec& s) { s.crossover_frequency = 10.0; },
       "crossover_frequency = 10 rad/s is chosen by the lambda rule"},
      {[](PiTuningSpec& s) {
         s.rule = PiTuningRule::kCrossover;
         s.crossover_frequency = -1.0;
       },
       "crossover_frequency = -1 rad/s"},
  };
  for (const Case& cs : cases) {
    PiTuningSpec spec;
    cs.edit(spec);
    EXPECT_THAT([&] { tune_throttle_pi(plant::nominal_parameters(), spec); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(cs.message_part)));
  }
  EXPECT_EQ(parse_pi_tuning_rule(to_string(PiTuningRule::kCrossover)), PiTuningRule::kCrossover);
  EXPECT_THROW(parse_pi_tuning_rule("simc"), std::invalid_argument);
}

TEST(TunePi, UnconvergedSearchesAreNumericalFailures) {
  // One evaluation cannot take TOMS 748 from the scan's bracket to the crossover at machine
  // precision: the lambda rule reports it rather than tune on the unconverged estimate.
  PiTuningSpec spec;
  spec.max_iterations = 1;
  const PiTuning lambda = tune_pi(plant::paper_transfer_function("G_ETCS"), spec);
  EXPECT_EQ(lambda.status, TuningStatus::kNumericalFailure);
  EXPECT_TRUE(std::isnan(lambda.gains.kp));
  EXPECT_NE(lambda.message.find("crossover"), std::string::npos) << lambda.message;
  EXPECT_NE(lambda.message.find("did not converge: max_iterations after 1 evaluations"),
            std::string::npos)
      << lambda.message;
  EXPECT_THROW(pi_parameters(lambda), std::invalid_argument);
  // The crossover rule needs no search; the cap then reaches the certificate's step_info,
  // whose solver failure becomes the tuning's.
  spec.rule = PiTuningRule::kCrossover;
  spec.crossover_frequency = 8.0;
  spec.phase_margin_deg = 60.0;
  const PiTuning crossover = tune_pi(plant::paper_transfer_function("G_ETCS"), spec);
  EXPECT_EQ(crossover.status, TuningStatus::kNumericalFailure);
  EXPECT_NE(crossover.message.find("the step response of the tuned loop"), std::string::npos)
      << crossover.message;
  EXPECT_EQ(crossover.step.status, lti::StepStatus::kSolverFailure);
  spec.max_iterations = 0;
  EXPECT_THROW(tune_pi(plant::paper_transfer_function("G_ETCS"), spec), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::control
