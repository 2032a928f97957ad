// SPDX-License-Identifier: GPL-3.0-or-later
// The continuous realization of the paper's cascade (`hevctl simulate --controller pid
// --params nominal --grade const:10 --realization continuous --rtol 1e-6`) against the
// independent Python/scipy implementation of the same equations,
// tools/reference/scipy_closed_loop.py, whose values are read from
// tools/reference/scipy_closed_loop.json. The reference ("tight") is scipy's Radau at
// rtol 1e-10, atol 1e-12; LSODA at the same tolerances agrees with it to 2e-9 relative. hevctl
// at rtol 1e-6 agrees to ~2e-6; the tolerance, 0.1 %, is the one the cross-check asks for and
// leaves room for the solvers' rtol 1e-6 error and the non-smooth right-hand side (saturations,
// clamping, stops).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/trim.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/test_support/source_tree.h"

namespace hevctl::sim {
namespace {

using nlohmann::json;

const json& reference() {
  return test_support::reference_json("tools/reference/scipy_closed_loop.json");
}

// The scenario of the script, wired as bench/closed_loop_bench.cc wires it (continuous = true).
ClosedLoopResult run_scenario(const IntegratorOptions* integrator = nullptr) {
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const control::PiTuning pi = control::tune_throttle_pi(p);
  const ReferenceProfile profile = paper_drive_profile();
  const GradeProfile grade = GradeProfile::constant_deg(10.0);
  ClosedLoopOptions o;
  o.realization = LoopRealization::kContinuous;
  o.integrator.method = IntegratorMethod::kCvodeBdf;
  o.integrator.cvode.rtol = 1e-6;
  if (integrator != nullptr) o.integrator = *integrator;
  control::PidController outer(control::paper_pid_parameters());
  control::PidController inner(control::pi_parameters(pi));
  return simulate(model, LoopLaws{&outer, &inner}, profile, grade, o);
}

// The script's hard-coded inputs are still hevctl's: the same trim and the same inner PI.
TEST(ScipyReference, ScriptUsesHevctlsTrimAndInnerPi) {
  const json& scenario = reference().at("scenario");
  const plant::Parameters p = plant::nominal_parameters();
  const plant::HevModel model(p);
  const plant::TrimResult trim = plant::trim(model, 20.0, scenario.at("grade_rad").get<double>());
  ASSERT_TRUE(trim.feasible()) << trim.message;
  const json& x = scenario.at("trim_state");
  const char* names[] = {"i_a", "theta", "omega", "V", "F_e"};
  for (int i = 0; i < plant::HevModel::kStateSize; ++i) {
    const double theirs = x.at(names[i]).get<double>();
    EXPECT_NEAR(trim.state[static_cast<std::size_t>(i)], theirs,
                1e-12 * std::max(1.0, std::abs(theirs)))
        << names[i];
  }
  EXPECT_NEAR(trim.input.e_a, scenario.at("trim_e_a_V").get<double>(), 1e-12);

  const control::PiTuning pi = control::tune_throttle_pi(p);
  ASSERT_EQ(pi.status, control::TuningStatus::kOk) << pi.message;
  const json& inner = scenario.at("inner_pi");
  EXPECT_NEAR(pi.gains.kp, inner.at("kp").get<double>(), 1e-12 * pi.gains.kp);
  EXPECT_NEAR(pi.gains.ki, inner.at("ki").get<double>(), 1e-12 * pi.gains.ki);
}

TEST(ScipyReference, ContinuousRealizationMatchesTightScipyReference) {
  const json& tight = reference().at("tight");
  const ClosedLoopResult r = run_scenario();
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  const double iae = tight.at("iae").get<double>();
  const double ise = tight.at("ise").get<double>();
  EXPECT_NEAR(r.integral.iae, iae, 1e-3 * iae)
      << "scipy " << tight.at("method") << " rtol " << tight.at("rtol");
  EXPECT_NEAR(r.integral.ise, ise, 1e-3 * ise)
      << "scipy " << tight.at("method") << " rtol " << tight.at("rtol");
}

TEST(ScipyReference, DefaultContinuousIntegratorIsWithinOnePpmOfScipysRadau) {
  // Issue 14's accuracy target for the continuous realization: the default (Dormand–Prince,
  // rtol 1e-7, event-located) within 1e-6 relative of the tight reference, here scipy's Radau
  // at rtol 1e-10 on an independent transcription of the equations; and Dormand–Prince at
  // rtol 1e-10 agrees with it to 1e-8 (measured 4e-9), which shows both converge to one value.
  const json& tight = reference().at("tight");
  const double iae = tight.at("iae").get<double>();
  const double ise = tight.at("ise").get<double>();
  const IntegratorOptions fast = continuous_loop_integrator();
  const ClosedLoopResult r = run_scenario(&fast);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  EXPECT_NEAR(r.integral.iae, iae, 1e-6 * iae);
  EXPECT_NEAR(r.integral.ise, ise, 1e-6 * ise);
  IntegratorOptions exact = continuous_loop_integrator();
  exact.erk.rtol = 1e-10;
  exact.erk.atol = 1e-12;
  const ClosedLoopResult e = run_scenario(&exact);
  ASSERT_EQ(e.status, RunStatus::kOk) << e.message;
  EXPECT_NEAR(e.integral.iae, iae, 1e-8 * iae);
  EXPECT_NEAR(e.integral.ise, ise, 1e-8 * ise);
  EXPECT_EQ(e.events, r.events);  // the mode sequence is the model's, not the tolerance's
  // ... nor the integrator's: the explicit pair's TOMS 748 event location finds the switches
  // CVODE's root finding finds (128 on this scenario: saturations, clamping, the stops).
  const ClosedLoopResult cvode = run_scenario();
  EXPECT_EQ(r.events, cvode.events);
  EXPECT_EQ(r.events, 128);
}

}  // namespace
}  // namespace hevctl::sim
