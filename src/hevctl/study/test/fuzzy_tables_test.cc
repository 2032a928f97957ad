// SPDX-License-Identifier: GPL-3.0-or-later
// The STF-PID in the paper's closed loop (Section 6 scenario) and the Table 4/5 rows.
#include "hevctl/study/fuzzy_tables.h"

#include <cmath>
#include <span>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hevctl/plant/paper_data.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {
namespace {

// A sensible run: the nominal STF-PID completes the 20-s drive profile, its gains stay in
// eq (33)'s [0.1, 10] (K′ in [0, 1]) and move with the error, the speed ends near the reference
// (the last hold is 24 m/s from 14 s on) and the throttle reference stays in [0, π/2].
TEST(FuzzyTables, StfPidClosedLoopIsSensible) {
  const FuzzyRun f = run_stf_pid(plant::nominal_parameters());
  ASSERT_EQ(f.result.status, sim::RunStatus::kOk) << f.result.message;
  ASSERT_EQ(f.t.size(), 2001u);  // every 10th of 20,001 samples
  double kp_min = 1.0;
  double kp_max = 0.0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    for (const double g : {f.kp[k], f.ki[k], f.kd[k]}) {
      EXPECT_GE(g, 0.1);
      EXPECT_LE(g, 10.0);
    }
    EXPECT_NEAR(f.kp[k], 0.1 + 9.9 * f.kp_normalized[k], 1e-9);
    kp_min = std::min(kp_min, f.kp_normalized[k]);
    kp_max = std::max(kp_max, f.kp_normalized[k]);
  }
  EXPECT_GT(kp_max - kp_min, 0.3);  // the gains are tuned, not constant
  const sim::Trajectory& tr = f.result.trajectory;
  EXPECT_LT(std::abs(f.result.final_error), 1.0);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    EXPECT_GE(tr.theta_ref[k], 0.0);
    EXPECT_LE(tr.theta_ref[k], 1.5708);
  }
  // Same order of magnitude as the PID on the same scenario (docs/fuzzy_pid.md).
  const FuzzyRun p = run_pid(plant::nominal_parameters());
  ASSERT_EQ(p.result.status, sim::RunStatus::kOk);
  EXPECT_LT(f.result.integral.iae, 3.0 * p.result.integral.iae);
  EXPECT_DOUBLE_EQ(p.kp.front(), 9.0);  // the paper's PID gains, constant
  EXPECT_DOUBLE_EQ(p.ki.back(), 0.1);
}

TEST(FuzzyTables, Table4And5RowsCarryThePapersNumbers) {
  const std::vector<FuzzyTableRow> t4 = fuzzy_table4();
  ASSERT_EQ(t4.size(), 12u);
  EXPECT_EQ(t4[0].controller, "PID");
  EXPECT_EQ(t4[0].index, "IAE");
  EXPECT_EQ(t4[0].parameters, "lower");
  EXPECT_DOUBLE_EQ(t4[0].paper, 12.51);   // Table 4
  EXPECT_DOUBLE_EQ(t4[11].paper, 165.0);  // Table 4, STF-PID ISE upper
  for (const FuzzyTableRow& r : t4) {
    EXPECT_TRUE(std::isfinite(r.ours))
        << r.controller << " " << r.index << " " << r.parameters << ": " << r.note;
    EXPECT_GT(r.ours, 0.0);
  }
  const std::vector<FuzzyTableRow> t5 = fuzzy_table5();
  ASSERT_EQ(t5.size(), 10u);
  EXPECT_DOUBLE_EQ(t5[2].paper, 34.83);  // Table 5, PID OS
  EXPECT_DOUBLE_EQ(t5[9].paper, 1.43);   // Table 5, STF-PID ST
  // Table 5's IAE/ISE are Table 4's nominal column, in the paper and here.
  EXPECT_DOUBLE_EQ(t5[0].ours, t4[1].ours);
  EXPECT_DOUBLE_EQ(t5[6].ours, t4[10].ours);
}

TEST(FuzzyTables, ScalingSensitivityGridAndSetter) {
  const std::vector<double> factors = {0.5, 2.0};
  const std::vector<ScalingSensitivityRow> rows =
      fuzzy_scaling_sensitivity(FuzzyScenario{}, factors);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[0].error_scale, 0.025);
  EXPECT_DOUBLE_EQ(rows[1].error_rate_scale, 0.04);
  for (const ScalingSensitivityRow& r : rows) {
    EXPECT_EQ(r.status, sim::RunStatus::kOk);
    EXPECT_GE(r.clamped_fraction, 0.0);
    EXPECT_LE(r.clamped_fraction, 1.0);
  }
}

// The sensitivity's runs go through PreparedScenario::run_with (the prototype's clone with new
// scales), the tables' through PreparedScenario::run: at factor 1 the two are the same run,
// to the last bit.
TEST(FuzzyTables, ScalingSensitivityAtFactorOneIsTheTablesRun) {
  const std::vector<double> one = {1.0};
  const std::vector<ScalingSensitivityRow> rows = fuzzy_scaling_sensitivity(FuzzyScenario{}, one);
  ASSERT_EQ(rows.size(), 1u);
  const FuzzyRun f = run_stf_pid(plant::nominal_parameters());
  EXPECT_EQ(rows[0].iae, f.result.integral.iae);
  EXPECT_EQ(rows[0].ise, f.result.integral.ise);
  EXPECT_EQ(rows[0].overshoot_pct, f.result.step.overshoot_pct);
}

// PreparedScenario's observer (what the tables record with) is called at every sample of the
// sampled realization with the speed law in use: 1,001 samples t = 0, 1 ms, ..., 1 s; with
// ScenarioOverrides::log_every = 1 the trajectory has a row at each of them. The continuous
// realization has no samples and refuses an observer.
TEST(FuzzyTables, TheRunnersObserverSeesEverySample) {
  Scenario sc;
  sc.t_final = 1.0;
  ScenarioOverrides overrides;
  overrides.log_every = 1;
  const PreparedScenario prepared(sc, sc.controller, overrides);
  long samples = 0;
  long without_law = 0;
  const SampleObserver observer = [&](double, std::span<const double> x,
                                      const control::Controller* law) {
    ++samples;
    if (law == nullptr) ++without_law;
    EXPECT_GE(x.size(), 5u);  // HevModel's five states first
  };
  const ScenarioRun run = prepared.run(prepared.parameters(), nullptr, observer);
  ASSERT_EQ(run.result.status, sim::RunStatus::kOk) << run.result.message;
  EXPECT_EQ(samples, 1001);
  EXPECT_EQ(without_law, 0);
  EXPECT_EQ(run.result.trajectory.size(), 1001u);
  sc.realization = Realization::kContinuous;
  const PreparedScenario continuous(sc);
  EXPECT_THROW((void)continuous.run(continuous.parameters(), nullptr, observer),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::study
