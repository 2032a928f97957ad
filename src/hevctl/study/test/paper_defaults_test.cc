// SPDX-License-Identifier: GPL-3.0-or-later
// Numbers that come from the paper come from data/paper.toml only: the defaults and constants
// that repeat a paper.toml entry (struct defaults kept as plain aggregates, compile-time
// constants) are checked here against the entry, exactly (the same decimal gives the same
// double).
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/reference_model.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/throttle_model.h"
#include "hevctl/sim/closed_loop.h"
#include "hevctl/sim/profiles.h"
#include "hevctl/study/fuzzy_tables.h"
#include "hevctl/study/mras_tables.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {
namespace {

using plant::paper_array;
using plant::paper_value;

TEST(PaperDefaults, SmMrasOptionsDefaultsAreThePapersOptions) {
  const control::SmMrasOptions d;
  const control::SmMrasOptions p = control::paper_sm_mras_options();
  EXPECT_EQ(d.k, paper_value("sm_mras.k"));
  EXPECT_EQ(d.hitting_gain, paper_value("sm_mras.M"));
  EXPECT_EQ(d.model_denominator, paper_array("tf.G_N.den"));
  EXPECT_EQ(d.model_gain, paper_value("tf.G_N.num[0]"));
  EXPECT_EQ(d.model_denominator, p.model_denominator);
  EXPECT_EQ(d.model_gain, p.model_gain);
  EXPECT_EQ(d.reference_model.zeta, p.reference_model.zeta);
  EXPECT_EQ(d.reference_model.omega_n, p.reference_model.omega_n);
  EXPECT_EQ(d.u_max, paper_value("etcs.theta_range[1]"));
}

TEST(PaperDefaults, ReferenceModelDefaultIsRm1) {
  const control::ReferenceModelSpec d;
  EXPECT_EQ(d.zeta, paper_value("table3.RM1.zeta"));
  EXPECT_EQ(d.omega_n, paper_value("table3.RM1.omega_n"));
  const control::ReferenceModelSpec rm1 = control::paper_reference_model("rm1");
  EXPECT_EQ(d.zeta, rm1.zeta);
  EXPECT_EQ(d.omega_n, rm1.omega_n);
}

TEST(PaperDefaults, FuzzyPidGainRangeIsEq32s) {
  const control::FuzzyPidOptions d;
  EXPECT_EQ(d.gain_min, paper_value("stf_pid.gain_range[0]"));
  EXPECT_EQ(d.gain_max, paper_value("stf_pid.gain_range[1]"));
}

TEST(PaperDefaults, ThrottleStopsAreTheValvesTravel) {
  EXPECT_EQ(plant::ThrottleModel::kClosedAngle, paper_value("etcs.theta_range[0]"));
  EXPECT_EQ(plant::ThrottleModel::kOpenAngle, paper_value("etcs.theta_range[1]"));
  EXPECT_EQ(plant::ThrottleModel::kOpenAngle, paper_value("table1.theta_0.nominal"));
}

TEST(PaperDefaults, GradeAndHorizonDefaults) {
  EXPECT_EQ(sim::kTable1GradeDeg, paper_value("table1.beta.magnitude_hi_deg"));
  const sim::RandomGradeOptions g;
  EXPECT_EQ(g.variance_rad2, paper_value("road.random_variance_rad"));
  EXPECT_EQ(g.clip_deg, paper_value("table1.beta.magnitude_hi_deg"));
  EXPECT_EQ(g.duration_s, paper_value("drive_profile.duration"));
  EXPECT_EQ(sim::ClosedLoopOptions{}.t_final, paper_value("drive_profile.duration"));
  EXPECT_EQ(FuzzyScenario{}.t_final, paper_value("drive_profile.duration"));
  EXPECT_EQ(FuzzyScenario{}.grade_deg, paper_value("road.beta_deg"));
  EXPECT_EQ(MrasScenario{}.t_final, paper_value("drive_profile.duration"));
  EXPECT_EQ(Scenario{}.t_final, paper_value("drive_profile.duration"));
  // `hevctl simulate`'s default grade is Fig. 2's 10 deg, spelled as the flag takes it.
  EXPECT_EQ(paper_value("road.beta_deg"), 10.0);
  EXPECT_EQ(Scenario{}.grade.text(), "const:10");
}

TEST(PaperDefaults, DriveProfileIsSection6s) {
  const sim::ReferenceProfile r = sim::paper_drive_profile();
  const std::vector<double> t = paper_array("drive_profile.times");
  const std::vector<double> v = paper_array("drive_profile.speeds");
  ASSERT_EQ(t.size(), v.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(r.value(t[i]), v[i]) << "t = " << t[i];
}

}  // namespace
}  // namespace hevctl::study
