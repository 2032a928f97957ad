// SPDX-License-Identifier: GPL-3.0-or-later
// The STF-PID (paper Section 3): the fuzzy surface against an independent Mamdani evaluation
// written here (not fuzzylite), Table 2's symmetries, eq (33)'s gain range, the surface table
// against the engine, and the controller's contract (reset, update, clone, validation).
#include "hevctl/control/fuzzy_pid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/test_support/source_tree.h"

namespace hevctl::control {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// ---- An independent Mamdani evaluator of Section 3 as docs/fuzzy_pid.md specifies it ----------
// Inputs: triangles with peaks c_k = −0.1 + 0.05 k and feet c_k ± 0.05; outputs: triangles with
// peaks 0.25 k and feet ± 0.25; rule (i, j) → Table 2 level; firing w_ij = min(μ_i(e), μ_j(de));
// implication min, aggregation max, centroid over [0, 1].
constexpr std::array<std::array<int, 5>, 5> kTable2Levels = {{
    {0, 0, 1, 1, 2},
    {0, 1, 1, 2, 3},
    {1, 1, 2, 3, 3},
    {1, 2, 3, 3, 4},
    {2, 3, 3, 4, 4},
}};

double triangle(double x, double a, double b, double c) {
  if (x <= a || x >= c) return x == b ? 1.0 : 0.0;
  return x <= b ? (x - a) / (b - a) : (c - x) / (c - b);
}

// Centroid of the aggregated set with `intervals` midpoint samples on [0, 1].
double mamdani_reference(double e, double de, int intervals) {
  e = std::clamp(e, -0.1, 0.1);
  de = std::clamp(de, -0.1, 0.1);
  std::array<double, 5> level_strength{};  // max over rules of each output level (max-aggregation)
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const double ci = -0.1 + 0.05 * i;
      const double cj = -0.1 + 0.05 * j;
      const double w =
          std::min(triangle(e, ci - 0.05, ci, ci + 0.05), triangle(de, cj - 0.05, cj, cj + 0.05));
      double& s = level_strength[static_cast<std::size_t>(
          kTable2Levels[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)])];
      s = std::max(s, w);
    }
  }
  double area = 0.0;
  double moment = 0.0;
  const double dx = 1.0 / intervals;
  for (int k = 0; k < intervals; ++k) {
    const double x = (k + 0.5) * dx;
    double mu = 0.0;
    for (int m = 0; m < 5; ++m) {
      const double c = 0.25 * m;
      mu = std::max(mu, std::min(level_strength[static_cast<std::size_t>(m)],
                                 triangle(x, c - 0.25, c, c + 0.25)));
    }
    area += mu;
    moment += mu * x;
  }
  return area > 0.0 ? moment / area : 0.5;
}

FuzzyPidOptions engine_options() {
  FuzzyPidOptions o;
  o.evaluation = FuzzySurfaceEvaluation::kEngine;
  return o;
}

// Hand computations (Section 3's sets; see docs/fuzzy_pid.md):
//  (0, 0): only ZE∧ZE → M fires, fully: the centroid of M is 0.5.
//  (−0.1, −0.1): only NB∧NB → S, fully: S cut to [0, 0.25] is a right triangle, centroid 0.25/3.
//  (0.1, 0.1): by the mirror symmetry 1 − 0.25/3.
//  (0.025, 0): e is ZE 0.5 and PS 0.5, de is ZE 1: M and MB clipped at 0.5, symmetric about
//  0.625.
//  (0.025, 0.025): ZE∧ZE → M, ZE∧PS → MB, PS∧ZE → MB, PS∧PS → MB, all at 0.5: same as above.
// Tolerance: the centroid's 200 midpoint intervals (dx = 0.005) approximate the integral to
// O(dx²) per kink: 1e-4 covers it (the measured worst case on a grid is 3e-5).
TEST(FuzzyPid, HandComputedSurfacePoints) {
  FuzzyPidController c(engine_options());
  struct Case {
    double e, de, expected;
  };
  const std::array<Case, 6> cases = {{{0.0, 0.0, 0.5},
                                      {-0.1, -0.1, 0.25 / 3.0},
                                      {0.1, 0.1, 1.0 - 0.25 / 3.0},
                                      {0.025, 0.0, 0.625},
                                      {0.025, 0.025, 0.625},
                                      {-0.025, 0.0, 0.375}}};
  for (const Case& k : cases) {
    const NormalizedGains g = c.surface(k.e, k.de);
    EXPECT_NEAR(g.kp, k.expected, 1e-4) << k.e << ", " << k.de;
    EXPECT_EQ(g.kp, g.ki);  // one Table 2 for all three outputs
    EXPECT_EQ(g.kp, g.kd);
  }
}

// A table of input → output cases over the whole universe against the independent evaluator:
// with the same 200 midpoint intervals the two agree to rounding (1e-12); against the exact
// centroid (here 200,000 intervals) to the defuzzifier's resolution (1e-4, see above).
TEST(FuzzyPid, SurfaceMatchesIndependentMamdaniEvaluation) {
  FuzzyPidController c(engine_options());
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-0.12, 0.12);  // a little outside: clamped
  double worst_exact = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double e = k < 100 ? u(rng) : -0.1 + 0.01 * (k - 100) / 5.0;
    const double de = k < 100 ? u(rng) : 0.037 - 0.0007 * (k - 100);
    const NormalizedGains g = c.surface(e, de);
    EXPECT_NEAR(g.kp, mamdani_reference(e, de, 200), 1e-12) << e << ", " << de;
    const double exact = mamdani_reference(e, de, 200000);
    EXPECT_NEAR(g.kd, exact, 1e-4) << e << ", " << de;
    worst_exact = std::max(worst_exact, std::abs(g.kd - exact));
  }
  RecordProperty("worst_vs_exact_centroid", std::to_string(worst_exact));
}

// Table 2 is symmetric under transposition (T(e, de) = T(de, e)) and under the point
// reflection (T(−e, −de) is the mirror level of T(e, de)); the sets are symmetric, and so is
// the midpoint grid of the centroid, so the surface inherits both to rounding.
TEST(FuzzyPid, SymmetricInputsGiveSymmetricOutputs) {
  FuzzyPidController c(engine_options());
  for (double e = -0.1; e <= 0.1 + 1e-12; e += 0.0083) {
    for (double de = -0.1; de <= 0.1 + 1e-12; de += 0.0091) {
      const double f = c.surface(e, de).kp;
      EXPECT_NEAR(c.surface(de, e).kp, f, 1e-12) << e << ", " << de;
      EXPECT_NEAR(c.surface(-e, -de).kp, 1.0 - f, 1e-12) << e << ", " << de;
    }
  }
}

TEST(FuzzyPid, GainsStayInTheRangeOfEq33) {
  for (const FuzzySurfaceEvaluation method :
       {FuzzySurfaceEvaluation::kEngine, FuzzySurfaceEvaluation::kTable}) {
    FuzzyPidOptions o;
    o.evaluation = method;
    o.table_points = 21;
    FuzzyPidController c(o);
    // The surface's extremes are the centroids of S and B cut to [0, 1] (hand computation).
    const PidGains low = c.gains_from_normalized(c.surface(-1.0, -1.0));
    const PidGains high = c.gains_from_normalized(c.surface(1.0, 1.0));
    EXPECT_NEAR(low.kp, 0.1 + 9.9 / 12.0, 1e-3);
    EXPECT_NEAR(high.kp, 10.0 - 9.9 / 12.0, 1e-3);
    // A closed-loop-like sweep of errors far outside the universe.
    c.reset({.t = 0.0, .reference = 20.0, .measurement = 20.0, .output = 0.3});
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 10.0);
    for (int k = 0; k < 2000; ++k) {
      const double u = c.update({.t = 1e-3 * k, .reference = 20.0, .measurement = 20.0 + n(rng)});
      const Diagnostics d = c.diagnostics();
      for (const double g : {d.kp, d.ki, d.kd}) {
        EXPECT_GE(g, 0.1);
        EXPECT_LE(g, 10.0);
      }
      EXPECT_GE(u, 0.0);
      EXPECT_LE(u, std::numbers::pi / 2.0);  // θ_ref in [0, π/2]
    }
  }
}

// The precomputed table is exact at its nodes and within the stated 4e-3 (K′) of the engine
// between them (101 points; the bilinear interpolant misses the surface's kinks inside a cell).
TEST(FuzzyPid, SurfaceTableMatchesFuzzylite) {
  FuzzyPidController engine(engine_options());
  FuzzyPidOptions o;
  o.table_points = 101;
  FuzzyPidController table(o);
  for (int i = 0; i <= 100; i += 7) {
    for (int j = 0; j <= 100; j += 3) {
      const double e = -0.1 + 0.002 * i;
      const double de = -0.1 + 0.002 * j;
      EXPECT_NEAR(table.surface(e, de).kp, engine.surface(e, de).kp, 1e-12);
    }
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double e = u(rng);
    const double de = u(rng);
    worst = std::max(worst, std::abs(table.surface(e, de).ki - engine.surface(e, de).ki));
  }
  EXPECT_LT(worst, 4e-3);
  RecordProperty("table_vs_engine_worst", std::to_string(worst));
}

TEST(FuzzyPid, IsAPidWhoseGainsFollowTheSurface) {
  FuzzyPidController c(engine_options());
  EXPECT_EQ(c.name(), "stf-pid");
  EXPECT_DOUBLE_EQ(c.sample_period(), 1e-3);
  // Bumpless start at the trim throttle angle: the first sample at (r0, y0) returns it.
  c.reset({.t = 0.0, .reference = 20.0, .measurement = 20.0, .output = 0.4});
  EXPECT_NEAR(c.normalized_gains().kp, 0.5, 1e-4);
  EXPECT_NEAR(c.update({.t = 0.0, .reference = 20.0, .measurement = 20.0}), 0.4, 1e-12);
  // A positive error (vehicle too slow) raises the gains (Table 2: PB rows are big).
  c.update({.t = 1e-3, .reference = 21.0, .measurement = 20.0});
  const std::array<double, 2> x = c.scaled_inputs();
  EXPECT_DOUBLE_EQ(x[0], 0.05);  // k_e = 0.05 per m/s
  EXPECT_DOUBLE_EQ(x[1], 0.1);   // a 1 m/s jump in 1 ms saturates the rate input
  EXPECT_GT(c.normalized_gains().kp, 0.6);
  const Diagnostics d = c.diagnostics();
  EXPECT_NEAR(d.kp, 0.1 + 9.9 * c.normalized_gains().kp, 1e-12);
  EXPECT_DOUBLE_EQ(c.pid().gains().kd, d.kd);
  // clone() carries the state: both continue identically.
  std::unique_ptr<Controller> copy = c.clone();
  for (int k = 2; k < 50; ++k) {
    const ControllerInput in{.t = 1e-3 * k, .reference = 21.0, .measurement = 20.0 + 0.01 * k};
    EXPECT_EQ(copy->update(in), c.update(in));
  }
  EXPECT_THROW(c.update({.t = 0.1, .reference = std::nan(""), .measurement = 1.0}),
               std::invalid_argument);
}

TEST(FuzzyPid, ValidatesOptionsAndUserRuleBases) {
  FuzzyPidOptions o;
  o.error_scale = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.error_rate_scale = std::nan("");
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.gain_min = 10.0;
  o.gain_max = 0.1;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.table_points = 1;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.error_rate_filter_time_constant = -1.0;
  EXPECT_THROW(FuzzyPidController{o}, std::invalid_argument);

  // A user file: the shipped FIS works; renamed variables do not.
  const std::filesystem::path fis = test_support::source_path("data/fuzzy/stf_pid.fis");
  const FuzzyInferenceSystem rules = load_fuzzy_rules(fis);
  EXPECT_EQ(rules.source(), fis.string());
  FuzzyPidOptions from_fis = engine_options();
  from_fis.rules_file = fis;
  from_fis.centroid_resolution = 200;
  FuzzyPidController c(from_fis);
  FuzzyPidController d(engine_options());
  EXPECT_NEAR(c.surface(0.03, -0.07).kp, d.surface(0.03, -0.07).kp, 1e-12);
  FuzzyPidOptions renamed;
  renamed.error_input = "speed_error";
  EXPECT_THAT(
      [&] { load_fuzzy_rules(test_support::source_path("data/fuzzy/stf_pid.fll"), renamed); },
      ThrowsMessage<FuzzyRuleBaseError>(HasSubstr("speed_error")));
  // Output ranges outside [0, 1] would break eq (33)'s [0.1, 10].
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / "hevctl_fuzzy_pid_test_wide.fll";
  {
    std::string s(default_fuzzy_rules_text());
    s.replace(s.find("range: 0.000 1.000"), 18, "range: 0.000 2.000");
    std::ofstream(tmp) << s;
  }
  EXPECT_THROW(load_fuzzy_rules(tmp), FuzzyRuleBaseError);
  std::filesystem::remove(tmp);
  EXPECT_EQ(parse_fuzzy_surface_evaluation("table"), FuzzySurfaceEvaluation::kTable);
  EXPECT_EQ(to_string(FuzzySurfaceEvaluation::kEngine), "engine");
  EXPECT_THROW(parse_fuzzy_surface_evaluation("grid"), std::invalid_argument);
}

// The embedded rule base is data/fuzzy/stf_pid.fll byte for byte, and loads to the same
// surface as the file.
TEST(FuzzyPid, EmbeddedRuleBaseIsTheShippedFile) {
  EXPECT_EQ(std::string(default_fuzzy_rules_text()),
            test_support::read_source_file("data/fuzzy/stf_pid.fll"));
  const FuzzyInferenceSystem embedded = default_fuzzy_rules();
  EXPECT_EQ(embedded.source(), kDefaultFuzzyRulesName);
  FuzzyPidOptions from_file = engine_options();
  from_file.rules_file = test_support::source_path("data/fuzzy/stf_pid.fll");
  FuzzyPidController a(from_file);
  FuzzyPidController b(engine_options());
  EXPECT_EQ(a.surface(0.03, -0.07).kd, b.surface(0.03, -0.07).kd);
}

}  // namespace
}  // namespace hevctl::control
