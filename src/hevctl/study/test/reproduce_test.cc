// SPDX-License-Identifier: GPL-3.0-or-later
// study::reproduce: every required id of issue 7 is present, each status is the one
// compare_to_printed gives for the entry's printed value and ours, and the values the docs
// record as reproduced (hinf.iteration = 7, Table 7 P nominal GM) come out so.
#include "hevctl/study/reproduce.h"

#include <algorithm>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/study/comparison.h"
#include "hevctl/study/drive_metrics.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {
namespace {

constexpr double kCycleSeconds = 120.0;

// The whole run once (about 10-20 s: the nonlinear tables dominate).
const ReproduceResult& full_run() {
  static const ReproduceResult kRun = [] {
    ReproduceOptions o;
    // The first 120 s of each standard cycle: the section's code and ids at a tenth of its
    // cost (this test also runs under ASan); the whole cycles run in cli_reproduce_test.
    o.cycle_seconds = kCycleSeconds;
    return reproduce(o);
  }();
  return kRun;
}

const ReproduceEntry* find(const std::vector<ReproduceEntry>& entries, const std::string& id) {
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const ReproduceEntry& e) { return e.id == id; });
  return it == entries.end() ? nullptr : &*it;
}

std::vector<std::string> required_ids() {
  std::vector<std::string> ids = {"eq17.etcs.num", "eq17.etcs.den", "eq27.vehicle.num",
                                  "eq28.plant.den"};
  for (const char* rm : {"RM1", "RM2"})
    for (const char* q : {"OS", "ST", "RT"}) ids.push_back(std::string("table3.") + rm + "." + q);
  for (const char* c : {"PID", "STF-PID"}) {
    for (const char* i : {"IAE", "ISE"})
      for (const char* col : {"lower", "nominal", "upper"})
        ids.push_back(std::string("table4.") + c + "." + i + "." + col);
    for (const char* i : {"IAE", "ISE", "OS", "RT", "ST"})
      ids.push_back(std::string("table5.") + c + "." + i);
  }
  for (const char* rm : {"RM1", "RM2"})
    for (const char* i : {"IAAE", "ISAE"})
      for (const char* col : {"lower", "nominal", "upper"})
        ids.push_back(std::string("table6.") + rm + "." + i + "." + col);
  for (const char* c : {"P", "Hinf"})
    for (const char* kind : {"nominal", "uncertain"})
      for (const char* q : {"OS", "ST", "RT", "GM", "PM"})
        ids.push_back(std::string("table7.") + c + "." + kind + "." + q);
  for (int k = 1; k <= 3; ++k)
    ids.push_back("kharitonov.case" + std::to_string(k) + ".robustly_stable");
  for (int k = 2; k <= 3; ++k) {
    ids.push_back("kharitonov.case" + std::to_string(k) + ".margin");
    for (int l = 1; l <= 3; ++l)
      ids.push_back("kharitonov.case" + std::to_string(k) + ".lambda" + std::to_string(l));
  }
  for (const char* id : {"hinf.vartheta", "hinf.iteration", "hinf.gamma_opt"}) ids.push_back(id);
  for (int k = 2; k >= 0; --k) {
    ids.push_back("routh.order" + std::to_string(k) + ".num");
    ids.push_back("routh.order" + std::to_string(k) + ".den");
  }
  ids.push_back("routh.order0.gain");
  ids.push_back("rootlocus.marginal_gain");
  for (const char* cycle : {"nedc", "wltc3b", "ftp75"})
    for (const char* c : {"pid", "stf-pid", "sm-mras", "hinf_trim"})
      for (const char* col : {"nominal", "lower", "upper"})
        for (const char* q : {"j2951", "trace_violations", "energy"})
          ids.push_back(std::string("cycles.") + cycle + "." + c + "." + col + "." + q);
  return ids;
}

TEST(Reproduce, EveryRequiredIdIsPresentOnce) {
  const ReproduceResult& r = full_run();
  for (const std::string& id : required_ids()) EXPECT_NE(find(r.entries, id), nullptr) << id;
  std::set<std::string> seen;
  for (const ReproduceEntry& e : r.entries) EXPECT_TRUE(seen.insert(e.id).second) << e.id;
  EXPECT_EQ(r.timings.size(), reproduce_stage_names().size());
  EXPECT_FALSE(r.assumptions.empty());
}

TEST(Reproduce, NumberStatusesFollowComparePrinted) {
  for (const ReproduceEntry& e : full_run().entries) {
    const auto* x = std::get_if<double>(&e.ours);
    if (x == nullptr) continue;
    if (e.paper.empty()) {
      EXPECT_EQ(e.status, ComparisonStatus::kNotComparable) << e.id;
    } else {
      EXPECT_EQ(e.status, compare_to_printed(e.paper, *x)) << e.id;
    }
    if (e.status == ComparisonStatus::kDiffers) {
      EXPECT_FALSE(e.note.empty()) << e.id;
    }
  }
}

TEST(Reproduce, RangeAndVectorStatusesFollowTheirParts) {
  for (const ReproduceEntry& e : full_run().entries) {
    if (const auto* r = std::get_if<ValueRange>(&e.ours)) {
      EXPECT_LE(r->min, r->max) << e.id;
      if (e.paper.empty()) {
        EXPECT_EQ(e.status, ComparisonStatus::kNotComparable) << e.id;  // montecarlo.*
      } else {
        EXPECT_EQ(e.paper.front(), '[') << e.id;
      }
    }
    if (std::holds_alternative<std::vector<double>>(e.ours) &&
        e.status == ComparisonStatus::kDiffers) {
      EXPECT_NE(e.note.find("Differs at"), std::string::npos) << e.id;
    }
  }
}

TEST(Reproduce, KnownResults) {
  const ReproduceResult& r = full_run();
  const ReproduceEntry* it = find(r.entries, "hinf.iteration");
  ASSERT_NE(it, nullptr);
  EXPECT_EQ(std::get<double>(it->ours), 7.0);
  EXPECT_EQ(it->status, ComparisonStatus::kReproduced);
  for (const char* id : {"table7.P.nominal.GM", "table7.P.nominal.PM", "table7.P.nominal.RT",
                         "hinf.vartheta", "routh.order0.gain", "kharitonov.case1.robustly_stable",
                         "kharitonov.case3.margin", "table3.RM1.OS", "eq27.vehicle.num"}) {
    const ReproduceEntry* e = find(r.entries, id);
    ASSERT_NE(e, nullptr) << id;
    EXPECT_EQ(e->status, ComparisonStatus::kReproduced) << id << ": " << e->note;
  }
  for (const char* id : {"table7.P.nominal.OS", "rootlocus.marginal_gain", "eq17.etcs.den",
                         "kharitonov.case2.margin"}) {
    const ReproduceEntry* e = find(r.entries, id);
    ASSERT_NE(e, nullptr) << id;
    EXPECT_EQ(e->status, ComparisonStatus::kDiffers) << id;
  }
}

TEST(Reproduce, StandardCycles) {
  // The section's runs are simulate's: the PID on WLTC class 3b at nominal parameters, level
  // road (the default brake for a cycle: friction), gives the same J2951 ratings and trace
  // figures when run on its own (here the first 120 s; cli_reproduce_test checks the whole
  // cycles' verdicts).
  const ReproduceResult& r = full_run();
  auto ratings = [&](const std::string& id) {
    const ReproduceEntry* e = find(r.entries, id);
    EXPECT_NE(e, nullptr) << id;
    return e == nullptr ? std::vector<double>{} : std::get<std::vector<double>>(e->ours);
  };
  auto number = [&](const std::string& id) {
    const ReproduceEntry* e = find(r.entries, id);
    EXPECT_NE(e, nullptr) << id;
    return e == nullptr ? 0.0 : std::get<double>(e->ours);
  };
  Scenario s;
  hevctl::study::set_option(s, "profile", "cycle:wltc3b");
  hevctl::study::set_option(s, "grade", "none");
  s.t_final = kCycleSeconds;
  const PreparedScenario p(s);
  const ScenarioRun run = p.run();
  const std::optional<DriveMetrics> m = drive_metrics(p, run, p.parameters());
  ASSERT_TRUE(m.has_value());
  const sim::DriveQualityRatings& q = m->quality.ratings;
  EXPECT_EQ(
      ratings("cycles.wltc3b.pid.nominal.j2951"),
      (std::vector<double>{q.er_pct, q.dr_pct, q.eer_pct, q.ascr_pct, q.iwr_pct, q.rmsse_mps}));
  EXPECT_EQ(number("cycles.wltc3b.pid.nominal.trace_violations"), m->quality.tolerance.violations);
  EXPECT_EQ(ratings("cycles.wltc3b.pid.nominal.energy"),
            (std::vector<double>{m->quality.energy.tractive_j_per_km,
                                 m->quality.energy.closed_throttle_j_per_km}));
  EXPECT_EQ(std::count_if(r.figures.begin(), r.figures.end(),
                          [](const Figure& f) { return f.id.rfind("cycles-", 0) == 0; }),
            3);
}

TEST(Reproduce, OnlySelectsByPrefix) {
  ReproduceOptions o;
  o.only = "table7.P.nominal";
  std::vector<std::string> stages;
  const ReproduceResult r =
      reproduce(o, [&](std::size_t, std::size_t, std::string_view s) { stages.emplace_back(s); });
  ASSERT_EQ(stages.size(), 1U);
  EXPECT_EQ(r.entries.size(), 5U);
  for (const ReproduceEntry& e : r.entries) EXPECT_EQ(e.id.rfind("table7.P.nominal", 0), 0U);
  o.only = "no-such-id";
  EXPECT_THROW(reproduce(o), std::invalid_argument);
  EXPECT_THROW(check_reproduce_selection("no-such-id"), std::invalid_argument);
  EXPECT_NO_THROW(check_reproduce_selection("table7"));
  EXPECT_NO_THROW(check_reproduce_selection(""));
}

TEST(Reproduce, PrintedNumber) {
  EXPECT_EQ(printed_number(1.82e4, 3), "1.82e4");
  EXPECT_EQ(printed_number(6.82e-5, 3), "6.82e-5");
  EXPECT_EQ(printed_number(689.7, 4), "689.7");
  EXPECT_EQ(printed_number(114.9), "114.9");
  EXPECT_EQ(format_value(ValueRange{0.0, 6.55}), "[0, 6.55]");
}

}  // namespace
}  // namespace hevctl::study
