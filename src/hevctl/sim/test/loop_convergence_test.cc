// SPDX-License-Identifier: GPL-3.0-or-later
// One law, two realizations: the sampled loop (ZOH, the law's difference equation) converges
// to the continuous realization (the same law's states integrated with the plant) at first
// order in the sample period h, for the PID with set-point weights and for an LTI controller,
// in the cascade and in the single loop.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/control/lti_controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/sim/closed_loop.h"

namespace hevctl::sim {
namespace {

// A step of the speed reference from the 20 m/s trim to 22 m/s at 1 s, held to 6 s.
ReferenceProfile step_profile() {
  return ReferenceProfile(PiecewiseLinear({0.0, 1.0, 1.5, 6.0}, {20.0, 20.0, 22.0, 22.0}), "step");
}

ClosedLoopOptions options(double h, LoopRealization realization = LoopRealization::kSampled) {
  ClosedLoopOptions o;
  o.realization = realization;
  o.sample_period = h;
  o.t_final = 6.0;
  o.integrator.method = IntegratorMethod::kCvodeBdf;
  o.integrator.cvode.rtol = 1e-9;
  o.log_every = 1;
  return o;
}

// A well-damped outer PID with b = 0.5 and the derivative on the measurement (c = 0), so that
// the continuous realization must honour both (the old copy of the law ignored them).
control::PidParameters weighted_pid(double h) {
  control::PidParameters p;
  p.gains = {0.2, 0.05, 0.02};
  p.sample_period = h;
  p.filter_time_constant = 0.05;
  p.derivative_on = control::DerivativeOn::kMeasurement;
  p.setpoint_weight_b = 0.5;
  p.setpoint_weight_c = 1.0;
  p.u_min = 0.0;
  p.u_max = 1.5;
  p.anti_windup = control::AntiWindup::kClamping;
  return p;
}

control::PidController inner_pi(double h) {
  control::PiTuningSpec spec;
  spec.sample_period = h;
  return control::PidController(
      control::pi_parameters(control::tune_throttle_pi(plant::nominal_parameters(), spec)));
}

// |IAE_h − IAE_continuous| and max |V_h(t_k) − V_c(t_k)| for h and h/2 and h/4.
struct Errors {
  std::vector<double> iae, speed;
};

template <class MakeLaws>
Errors convergence(MakeLaws make, const std::vector<double>& periods) {
  const plant::HevModel model(plant::nominal_parameters());
  const GradeProfile grade = GradeProfile::constant_deg(10.0);
  Errors errors;
  for (double h : periods) {
    auto [speed, throttle] = make(h);
    const ClosedLoopResult sampled =
        simulate(model, LoopLaws{speed.get(), throttle.get()}, step_profile(), grade, options(h));
    const ClosedLoopResult continuous =
        simulate(model, LoopLaws{speed.get(), throttle.get()}, step_profile(), grade,
                 options(h, LoopRealization::kContinuous));
    EXPECT_EQ(sampled.status, RunStatus::kOk) << sampled.message;
    EXPECT_EQ(continuous.status, RunStatus::kOk) << continuous.message;
    errors.iae.push_back(std::abs(sampled.integral.iae - continuous.integral.iae));
    double worst = 0.0;
    EXPECT_EQ(sampled.trajectory.size(), continuous.trajectory.size());
    for (std::size_t i = 0; i < sampled.trajectory.size() && i < continuous.trajectory.size();
         ++i) {
      worst = std::max(worst, std::abs(sampled.trajectory.v[i] - continuous.trajectory.v[i]));
    }
    errors.speed.push_back(worst);
  }
  return errors;
}

// First order: halving h halves the error (measured ratios 2.00–2.01; within [1.8, 2.2],
// allowing for the O(h²) terms at the coarsest period).
void expect_first_order(const std::vector<double>& e) {
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    ASSERT_GT(e[i + 1], 0.0);
    const double ratio = e[i] / e[i + 1];
    EXPECT_GT(ratio, 1.8) << "period index " << i;
    EXPECT_LT(ratio, 2.2) << "period index " << i;
  }
}

using Laws = std::pair<std::unique_ptr<control::Controller>, std::unique_ptr<control::Controller>>;

TEST(LoopConvergence, SampledPidCascadeConvergesAtFirstOrder) {
  const Errors e = convergence(
      [](double h) {
        return Laws{std::make_unique<control::PidController>(weighted_pid(h)),
                    std::make_unique<control::PidController>(inner_pi(h))};
      },
      {4e-3, 2e-3, 1e-3});
  expect_first_order(e.speed);
  expect_first_order(e.iae);
  EXPECT_LT(e.speed.back(), 0.05);  // m/s at h = 1 ms
}

TEST(LoopConvergence, SetpointWeightReachesTheContinuousLaw) {
  // The continuous realization with b = 0.5 differs from b = 1 (the set-point weight acts),
  // and each converges to its own sampled law: the two limits are far apart compared with the
  // sampling error at 1 ms.
  const plant::HevModel model(plant::nominal_parameters());
  const GradeProfile grade = GradeProfile::constant_deg(10.0);
  control::PidParameters unweighted = weighted_pid(1e-3);
  unweighted.setpoint_weight_b = 1.0;
  unweighted.derivative_on = control::DerivativeOn::kError;
  control::PidController weighted(weighted_pid(1e-3));
  control::PidController plain(unweighted);
  control::PidController inner = inner_pi(1e-3);
  const ClosedLoopResult a = simulate(model, LoopLaws{&weighted, &inner}, step_profile(), grade,
                                      options(1e-3, LoopRealization::kContinuous));
  const ClosedLoopResult b = simulate(model, LoopLaws{&plain, &inner}, step_profile(), grade,
                                      options(1e-3, LoopRealization::kContinuous));
  ASSERT_EQ(a.status, RunStatus::kOk) << a.message;
  ASSERT_EQ(b.status, RunStatus::kOk) << b.message;
  EXPECT_GT(std::abs(a.integral.iae - b.integral.iae), 0.05 * b.integral.iae);
}

// A first-order lag-lead speed controller e -> e_a in the single loop (V per m/s):
// C(s) = 2 (s + 0.5)/(s + 5), realized in state space, Tustin (O(h²)) for the sampled law; the
// loop error is then dominated by the zero-order hold, O(h).
std::unique_ptr<control::Controller> lti_law(double h) {
  control::LtiControllerParameters p;
  p.law = lti::balanced_realization(lti::TransferFunction::parse("2(s+0.5)/(s+5)"));
  p.sample_period = h;
  p.u_min = -12.0;
  p.u_max = 12.0;
  p.anti_windup = control::LtiAntiWindup::kHanus;
  return std::make_unique<control::LtiController>(p);
}

TEST(LoopConvergence, SampledLtiSingleLoopConvergesAtFirstOrder) {
  const Errors e = convergence(
      [](double h) {
        return Laws{lti_law(h), nullptr};
      },
      {4e-3, 2e-3, 1e-3});
  expect_first_order(e.speed);
  EXPECT_LT(e.speed.back(), 0.05);
}

TEST(LoopConvergence, SampledLtiInTheCascadeConvergesAtFirstOrder) {
  // The same LTI law as the outer controller of the cascade (θ_ref in [0, π/2] rad, here
  // rad per m/s), with clamping: both limits and the clamping surface are events.
  const Errors e = convergence(
      [](double h) {
        control::LtiControllerParameters p;
        p.law = lti::balanced_realization(lti::TransferFunction::parse("0.05(s+0.5)/(s+5)"));
        p.sample_period = h;
        p.u_min = 0.0;
        p.u_max = 1.5707963267948966;
        p.anti_windup = control::LtiAntiWindup::kClamping;
        return Laws{std::make_unique<control::LtiController>(p),
                    std::make_unique<control::PidController>(inner_pi(h))};
      },
      {4e-3, 2e-3, 1e-3});
  expect_first_order(e.speed);
}

TEST(LoopConvergence, SampledOnlyLawsAreRefusedByTheContinuousLoop) {
  const plant::HevModel model(plant::nominal_parameters());
  control::PidParameters improper = weighted_pid(1e-3);
  improper.filter_time_constant = 0.0;  // Kd > 0 with Tf = 0: no continuous realization
  control::PidController pid(improper);
  control::PidController inner = inner_pi(1e-3);
  EXPECT_THROW((void)simulate(model, LoopLaws{&pid, &inner}, step_profile(), GradeProfile::none(),
                              options(1e-3, LoopRealization::kContinuous)),
               std::invalid_argument);
  EXPECT_THROW((void)simulate(model, LoopLaws{nullptr, nullptr}, step_profile(),
                              GradeProfile::none(), options(1e-3, LoopRealization::kContinuous)),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::sim
