// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/scenario.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/plant/paper_models.h"

namespace hevctl::study {
namespace {

Scenario short_run(const std::string& controller) {
  Scenario s;
  set_option(s, "controller", controller);
  s.t_final = 8.0;  // the first step (6–8 s) and its start
  return s;
}

// Preparing s throws std::invalid_argument with `needle` in its message.
void throws_with(const Scenario& s, const std::string& needle) {
  try {
    const PreparedScenario p(s);
    ADD_FAILURE() << "no exception for " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// Parsing `text` for `key` throws core::OptionError for that key with `needle` in its message:
// the typed scenario refuses a bad value where it is read, before anything is prepared.
void parse_throws_with(const std::string& key, const std::string& text, const std::string& needle) {
  Scenario s;
  try {
    set_option(s, key, text);
    ADD_FAILURE() << "no exception for " << key << " " << text;
  } catch (const core::OptionError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Scenario, LoopTopologyFollowsTheController) {
  EXPECT_EQ(PreparedScenario(short_run("pid")).topology(), sim::LoopTopology::kCascade);
  EXPECT_EQ(PreparedScenario(short_run("gain:1e-4")).topology(), sim::LoopTopology::kSingle);
  EXPECT_EQ(PreparedScenario(short_run("paper:C_hinf")).topology(), sim::LoopTopology::kSingle);
  Scenario cascade = short_run("gain:0.01");
  set_option(cascade, "loop", "cascade");
  EXPECT_EQ(PreparedScenario(cascade).topology(), sim::LoopTopology::kCascade);
  Scenario throttle = short_run("pid");
  set_option(throttle, "profile", "throttle-sine");
  EXPECT_EQ(PreparedScenario(throttle).topology(), sim::LoopTopology::kThrottleOnly);
}

TEST(Scenario, TableSevenControllersRunSampledAndContinuous) {
  // The P controller of Table 7 and eq (56), designed on G_N, on the nonlinear plant: finite
  // metrics or an honest failure status, never a silent NaN.
  for (const char* controller : {"gain:1e-4", "gain:6.82e-5", "paper:C_hinf", "paper:C_hinf_r2"}) {
    for (const char* realization : {"sampled", "continuous"}) {
      Scenario s = short_run(controller);
      set_option(s, "realization", realization);
      const ScenarioRun run = PreparedScenario(s).run();
      const sim::ClosedLoopResult& r = run.result;
      if (r.status == sim::RunStatus::kOk) {
        EXPECT_TRUE(std::isfinite(r.integral.iae)) << controller << " " << realization;
        EXPECT_GT(r.integral.iae, 0.0) << controller << " " << realization;
      } else {
        EXPECT_FALSE(r.message.empty()) << controller << " " << realization;
      }
    }
  }
}

TEST(Scenario, SampledAndContinuousAgreeForTheGain) {
  // A static gain has no dynamics of its own: the two realizations differ only by the
  // zero-order hold, small at 1 ms.
  Scenario s = short_run("gain:1e-4");
  const ScenarioRun sampled = PreparedScenario(s).run();
  set_option(s, "realization", "continuous");
  const ScenarioRun continuous = PreparedScenario(s).run();
  ASSERT_EQ(sampled.result.status, sim::RunStatus::kOk) << sampled.result.message;
  ASSERT_EQ(continuous.result.status, sim::RunStatus::kOk) << continuous.result.message;
  EXPECT_NEAR(sampled.result.integral.iae, continuous.result.integral.iae,
              2e-2 * continuous.result.integral.iae);
}

TEST(Scenario, AntiWindupChoiceIsRecorded) {
  const PreparedScenario hinf(short_run("paper:C_hinf"));
  bool found = false;
  for (const auto& [key, value] : hinf.controller_assumptions()) {
    if (key == "anti_windup") {
      found = true;
      EXPECT_EQ(std::get<std::string>(value), "hanus (auto)");
    }
  }
  EXPECT_TRUE(found);
}

TEST(Scenario, BadInputThrowsNamingTheFlag) {
  // An option that does not fit the controller: {controller, key, value, the error's words}.
  const struct {
    const char* controller;
    const char* key;
    const char* value;
    const char* message;
  } misfits[] = {{"stf-pid", "realization", "continuous", "--realization continuous"},
                 {"sm-mras", "loop", "single", "--loop single"},
                 {"pid", "anti-windup", "hanus", "LTI controllers only"},
                 {"1/(s+1)", "anti-windup", "hanus", "hanus"}};
  for (const auto& m : misfits) {
    Scenario s = short_run(m.controller);
    set_option(s, m.key, m.value);
    throws_with(s, m.message);
  }
  Scenario s = short_run("gain:1");
  s.prewarp = 10.0;
  set_option(s, "discretization", "zoh");
  throws_with(s, "--prewarp");
  parse_throws_with("controller", "paper:C_nosuch", "--controller 'paper:C_nosuch'");
  parse_throws_with("discretization", "bilinear", "--discretization 'bilinear'");
  parse_throws_with("controller", "nosuch.json", "nosuch.json");
}

TEST(Scenario, SolverAutoTakesTheExponentialStepOnDriveCyclesOnly) {
  // Scenario::solver: auto is the exponential step (bs32 its fallback) for a drive cycle in
  // the sampled realization on a constant grade, and the sampled loop's bs32 otherwise, so the
  // paper's runs keep their integrator.
  const auto exponential = [](const Scenario& s) {
    return PreparedScenario(s).loop_options().exponential_plant;
  };
  Scenario s = short_run("pid");
  EXPECT_FALSE(exponential(s));  // the paper's profile
  set_option(s, "profile", "cycle:wltc3b");
  s.t_final = 30.0;
  EXPECT_TRUE(exponential(s));
  EXPECT_EQ(PreparedScenario(s).loop_options().integrator.method, sim::IntegratorMethod::kBs32);
  set_option(s, "grade", "random:3");  // a grade that varies: not for the exponential step
  EXPECT_FALSE(exponential(s));
  set_option(s, "grade", "none");
  set_option(s, "solver", "bs32");
  EXPECT_FALSE(exponential(s));
  set_option(s, "solver", "auto");
  set_option(s, "realization", "continuous");
  set_option(s, "brake", "none");
  EXPECT_FALSE(exponential(s));
  Scenario paper = short_run("gain:1e-4");  // the single loop too, when asked for
  set_option(paper, "solver", "exponential");
  EXPECT_TRUE(exponential(paper));

  // ... and the exponential step runs: most samples are its own.
  s = short_run("pid");
  set_option(s, "profile", "cycle:nedc");
  s.t_final = 60.0;
  const sim::ClosedLoopResult r = PreparedScenario(s).run().result;
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.message;
  EXPECT_GT(r.exponential_steps, 55000);
}

TEST(Scenario, ExponentialSolverRefusesWhatItCannotRun) {
  Scenario s = short_run("pid");
  set_option(s, "solver", "exponential");
  set_option(s, "realization", "continuous");
  throws_with(s, "--solver exponential: the exponential step runs in the sampled realization");
  s = short_run("pid");
  set_option(s, "solver", "exponential");
  set_option(s, "grade", "random:7");
  throws_with(s, "--grade random:7");
  s = short_run("pid");
  set_option(s, "solver", "exponential");
  set_option(s, "profile", "throttle-sine");
  throws_with(s, "the profile is throttle-sine");
  parse_throws_with("solver", "exp", "--solver 'exp': expected auto, exponential,");
}

TEST(Scenario, RunIsBoundedBeforeItStarts) {
  // Issue 28: --sample-period 1e-12 (2e13 samples over the default 20 s) and 1e-7 with
  // t_final 1e5 (1e12) ran for hours. PreparedScenario refuses more than max_steps =
  // core::kMaxRunSteps = 1e8 samples, and as many RK4 steps, naming the flags and the limit,
  // before any design or integration (so simulate, montecarlo, reproduce and Python all get it).
  Scenario s;
  s.sample_period = 1e-12;
  throws_with(s, "--sample-period 1e-12 with --t-final 20: 2e+13 samples, beyond the limit of");
  s.sample_period = 1e-7;
  s.t_final = 1e5;
  throws_with(s, "1e+12 samples");
  // From TOML, the same check: it is the scenario's.
  Scenario from_toml;
  (void)apply_scenario_toml(from_toml, "sample-period = 1e-12\n", "t.toml", {});
  throws_with(from_toml, "--max-steps N");
  Scenario rk4;
  set_option(rk4, "solver", "rk4");
  rk4.rk4_step = 1e-9;
  throws_with(rk4, "2e+10 RK4 steps");
  // The limit moves both ways: 8 s at 1 ms is 8000 samples.
  Scenario small = short_run("pid");
  small.max_steps = 7999;
  throws_with(small, "8000 samples, beyond the limit of 7999");
  small.max_steps = 8000;
  EXPECT_NO_THROW(PreparedScenario{small});
  small.max_steps = 0.5;
  throws_with(small, "--max-steps 0.5");
}

TEST(Scenario, RtolHasAFloor) {
  // Issue 28: --rtol 1e-300 was accepted and reported as used. Below core::kMinRtol = 1e-13
  // (about 500 ulps) it is refused; 1e-13 itself runs (bs32 at 1e-13: 3.2e5 steps over 20 s).
  Scenario s;
  s.rtol = 1e-300;
  throws_with(s, "--rtol 1e-300: expected 1e-13 <= rtol < 1");
  s.rtol = 9e-14;
  throws_with(s, "--rtol 9e-14");
  s.rtol = 1e-13;
  EXPECT_NO_THROW(PreparedScenario{s});
}

TEST(Scenario, TomlKeyGivenTwiceIsRefusedNamingBoth) {
  // Issue 28: 't-final' and 't_final' in one file silently kept one of them.
  Scenario s;
  try {
    (void)apply_scenario_toml(s, "t-final = 10\nt_final = 20\n", "two.toml", {});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'t-final' and 't_final' are the same key"),
              std::string::npos)
        << e.what();
  }
  // Keys the scenario does not know (the command's own) are checked too.
  EXPECT_THROW((void)apply_scenario_toml(s, "out = 'a'\n'out' = 'b'\n", "t.toml", {}),
               std::invalid_argument);  // a TOML error already: a key defined twice
  EXPECT_THROW((void)apply_scenario_toml(s, "max_steps = 1\nmax-steps = 2\n", "t.toml", {}),
               std::invalid_argument);
}

TEST(Scenario, TomlKeysMatchTheFlags) {
  Scenario s;
  const std::vector<std::string> others = apply_scenario_toml(
      s, "controller = 'gain:1e-4'\nsample_period = 0.002\nloop = 'single'\nout = 'x'\n", "t.toml",
      {"loop"});
  EXPECT_EQ(s.controller.text, "gain:1e-4");
  EXPECT_EQ(s.controller.family, ControllerFamily::kLti);
  EXPECT_EQ(s.sample_period, 0.002);
  EXPECT_EQ(s.loop, std::nullopt);  // given on the command line: not overwritten (auto)
  ASSERT_EQ(others.size(), 1u);
  EXPECT_EQ(others[0], "out");
  EXPECT_THROW((void)apply_scenario_toml(s, "rtol = 'small'\n", "t.toml", {}),
               std::invalid_argument);
}

TEST(Scenario, TomlRoundTripsEveryField) {
  // How a shard carries its scenario to the merge: every field back exactly, numbers included.
  Scenario s;
  set_option(s, "controller", "paper:C_hinf");
  set_option(s, "profile", "cycle:wltc3b");
  set_option(s, "brake", "friction");
  s.brake_decel = 0.1 + 0.2;  // not a short decimal
  s.rtol = 1.0 / 3.0;
  s.sample_period = 1e-3;
  s.t_final = 123.456789012345678;
  s.max_steps = 2.5e9;
  set_option(s, "fuzzy-rules", "a 'quoted' \"name\"");
  Scenario back;
  set_option(back, "controller", "pid");
  EXPECT_TRUE(apply_scenario_toml(back, scenario_toml(s), "test", {}).empty());
  EXPECT_EQ(scenario_toml(back), scenario_toml(s));
  EXPECT_EQ(back.controller.text, s.controller.text);
  EXPECT_EQ(back.profile, s.profile);
  EXPECT_EQ(back.brake, BrakeChoice::kFriction);
  EXPECT_EQ(back.fuzzy_rules, s.fuzzy_rules);
  EXPECT_EQ(back.brake_decel, s.brake_decel);
  EXPECT_EQ(back.rtol, s.rtol);
  EXPECT_EQ(back.t_final, s.t_final);
  EXPECT_EQ(back.max_steps, s.max_steps);
}

}  // namespace
}  // namespace hevctl::study
