// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/mras_tables.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/study/scenario.h"

namespace hevctl::study {
namespace {

const Table3Row& find(const std::vector<Table3Row>& rows, const std::string& model,
                      const std::string& quantity) {
  for (const Table3Row& r : rows) {
    if (r.model == model && r.quantity == quantity) return r;
  }
  throw std::runtime_error("no row " + model + " " + quantity);
}

// Table 3 against the exact step response (lti::step_info) and the textbook estimates.
// Reference values: exact 2 % settling of ωn²/(s² + 2ξωn s + ωn²) at ξ = 0.7, ωn = 2 is
// 2.99 s (data/paper.toml [table3] note) and at ξ = 1 it is 2.917 s (solve
// (1 + 2t) e^{−2t} = 0.02); OS at ξ = 0.7 is exp(−0.7π/√0.51) = 4.599 %; 10–90 % rise times
// 1.06 s and 1.68 s (data/paper.toml note).
TEST(Table3, ExactAndTextbookValues) {
  const std::vector<Table3Row> rows = table3_reference_models();
  ASSERT_EQ(rows.size(), 10u);
  const Table3Row& st1 = find(rows, "rm1", "ST");
  EXPECT_NEAR(st1.exact, 2.99, 5e-3);
  EXPECT_NEAR(st1.textbook, 4.0 / 1.4, 1e-12);
  EXPECT_EQ(st1.matches, "textbook");  // 2.86 is 4/(ξωn)
  const Table3Row& st2 = find(rows, "rm2", "ST");
  EXPECT_NEAR(st2.exact, 2.917, 5e-4);
  EXPECT_EQ(st2.matches, "exact");  // 2.92 is the exact 2 % settling time
  const Table3Row& os1 = find(rows, "rm1", "OS");
  EXPECT_NEAR(os1.exact, 4.599, 5e-4);
  EXPECT_EQ(os1.matches, "both");
  EXPECT_EQ(find(rows, "rm2", "OS").matches, "both");
  const Table3Row& rt1 = find(rows, "rm1", "RT");
  EXPECT_NEAR(rt1.exact, 1.06, 5e-3);
  EXPECT_EQ(rt1.matches, "neither");
  EXPECT_NEAR(find(rows, "rm2", "RT").exact, 1.68, 5e-3);
  EXPECT_EQ(find(rows, "rm1", "E_ss_ramp").matches, "both");
  EXPECT_EQ(find(rows, "rm2", "E_ss_ramp").matches, "both");
  EXPECT_EQ(find(rows, "rm1", "E_ss_step").matches, "both");
}

// One nominal RM-1 run with the paper's options: it completes, the integrals are consistent
// (Cauchy–Schwarz: IAAE² <= T·ISAE), the per-sample IAAE agrees with the 10-ms series to
// the series' O(Δt²) accuracy, and the figure series carry the grade.
TEST(SmMrasRun, NominalPaperOptions) {
  MrasScenario scenario;
  const MrasRun run =
      run_sm_mras(plant::nominal_parameters(), control::paper_sm_mras_options("rm1"), scenario);
  ASSERT_EQ(run.loop.status, sim::RunStatus::kOk) << run.loop.message;
  EXPECT_GT(run.iaae, 0.0);
  EXPECT_LE(run.iaae * run.iaae, 20.0 * run.isae * (1.0 + 1e-12));
  ASSERT_EQ(run.series.t.size(), 2001u);
  ASSERT_EQ(run.series.grade.size(), run.series.t.size());
  EXPECT_NEAR(run.series.grade.front(), 10.0 * std::numbers::pi / 180.0, 1e-15);
  control::AdaptationErrorIntegrals coarse;
  for (std::size_t i = 0; i < run.series.t.size(); ++i) {
    coarse.add(run.series.t[i], run.series.adaptation_error[i]);
  }
  EXPECT_NEAR(coarse.iaae(), run.iaae, 0.01 * run.iaae);
  EXPECT_NEAR(coarse.isae(), run.isae, 0.01 * run.isae);
  // The reference model starts on the measurement and follows the drive profile.
  EXPECT_EQ(run.series.model_output.front(), run.series.speed.front());
  EXPECT_NEAR(run.series.model_output.back(), 24.0, 0.05);
}

// run_sm_mras is `hevctl simulate --controller sm-mras --reference-model rm2` run by the same
// PreparedScenario with the paper's options given in memory (ControllerSpec::sm_mras): the
// trajectory and the IAAE/ISAE its observer integrates equal the runner's own, to the bit.
TEST(SmMrasRun, IsTheScenarioRunnersRun) {
  const MrasRun table =
      run_sm_mras(plant::nominal_parameters(), control::paper_sm_mras_options("rm2"));
  Scenario sc;
  sc.controller = parse_controller_spec("sm-mras");
  sc.reference_model = ReferenceModelChoice::kRm2;
  const ScenarioRun direct = PreparedScenario(sc).run();
  ASSERT_EQ(direct.result.status, sim::RunStatus::kOk) << direct.result.message;
  EXPECT_EQ(table.iaae, direct.iaae);
  EXPECT_EQ(table.isae, direct.isae);
  EXPECT_EQ(table.loop.integral.iae, direct.result.integral.iae);
  EXPECT_EQ(table.loop.trajectory.v, direct.result.trajectory.v);
}

TEST(Table6, SixRunsWithPaperValues) {
  const std::vector<Table6Row> rows = table6_sm_mras();
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].model, "rm1");
  EXPECT_EQ(rows[0].column, "lower");
  EXPECT_EQ(rows[0].iaae_paper, 3.263);  // data/paper.toml [table6]
  EXPECT_EQ(rows[4].isae_paper, 0.8015);
  for (const Table6Row& r : rows) {
    EXPECT_EQ(r.status, sim::RunStatus::kOk) << r.model << " " << r.column << ": " << r.message;
    EXPECT_TRUE(std::isfinite(r.iaae) && r.iaae > 0.0);
    EXPECT_LE(r.iaae * r.iaae, 20.0 * r.isae * (1.0 + 1e-12));
  }
}

}  // namespace
}  // namespace hevctl::study
