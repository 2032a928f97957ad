// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl simulate` and `hevctl linearize` end to end: JSON contracts, files, exit codes.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/cli/field_options.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/core/fields.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/study/mras_tables.h"
#include "hevctl/study/options_toml.h"
#include "hevctl/study/scenario_fields.h"
#include "hevctl/test_support/files.h"
#include "hevctl/test_support/source_tree.h"
#include "hevctl/test_support/test_name.h"

#include "bad_input_table.h"
#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

TEST(SimulateCli, PaperScenarioJsonAndFiles) {
  const fs::path dir = hevctl::test_support::fresh_path("sim_out");
  const CommandResult r =
      run("simulate --controller pid --params nominal --grade const:10 --json --no-figures --out " +
          dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok");
  for (const char* k : {"iae", "ise", "itae", "overshoot_pct", "rise_time_s", "settling_time_s",
                        "steady_state_error"})
    EXPECT_TRUE(j.at("metrics").contains(k)) << k;
  for (const char* k : {"rhs_evals", "steps", "elapsed_s"})
    EXPECT_TRUE(j.at("solver").contains(k)) << k;
  EXPECT_TRUE(j.contains("assumptions"));
  EXPECT_GT(j.at("metrics").at("iae").get<double>(), 0.0);
  // The default integrator, named as it ran: Bogacki-Shampine at rtol 1e-3 for the sampled
  // loop (issue 14), Dormand-Prince at 1e-7 for the continuous realization.
  EXPECT_EQ(j.at("solver").at("name"), "bs32");
  EXPECT_EQ(j.at("solver").at("rtol").get<double>(), 1e-3);
  const CommandResult c = run("simulate --controller pid --realization continuous --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(json::parse(c.out).at("solver").at("name"), "dopri5");
  EXPECT_EQ(json::parse(c.out).at("solver").at("rtol").get<double>(), 1e-7);
  std::ifstream csv(dir / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,v_ref,v,theta_ref,theta,i_a,e_a,F_e,beta");
  EXPECT_TRUE(fs::exists(dir / "metrics.json"));
  // The same run with RK4 agrees on IAE/ISE to 0.1 % (sim_closed_loop_test has the tight check).
  const CommandResult rk4 = run("simulate --params nominal --grade const:10 --solver rk4 --json");
  ASSERT_EQ(rk4.status, 0) << rk4.err;
  const json k = json::parse(rk4.out);
  EXPECT_NEAR(k.at("metrics").at("iae").get<double>(), j.at("metrics").at("iae").get<double>(),
              1e-3 * j.at("metrics").at("iae").get<double>());
  fs::remove_all(dir);
}

TEST(SimulateCli, RandomGradeIsReproducible) {
  const CommandResult a = run("simulate --grade random:7 --solver rk4 --json");
  const CommandResult b = run("simulate --grade random:7 --solver rk4 --json");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(json::parse(a.out).at("metrics"), json::parse(b.out).at("metrics"));
}

TEST(SimulateCli, InfeasibleEngineMapIsANumericalFailure) {
  const CommandResult r = run("simulate --engine-map as-written --grade const:10 --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(json::parse(r.out).at("status"), "infeasible_start");
  EXPECT_NE(r.err.find("6400"), std::string::npos) << r.err;
}

TEST(SimulateCli, TomlConfigSetsOptionsAndFlagsWin) {
  const hevctl::test_support::ScratchDir scratch("sim_cfg");
  const fs::path cfg = scratch / "config.toml";
  {
    std::ofstream out(cfg);
    out << "solver = \"rk4\"\ngrade = \"const:5\"\nparams = \"upper\"\nt_final = 5.0\n";
  }
  const CommandResult r = run("simulate --config " + cfg.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("solver").at("name"), "rk4");
  EXPECT_EQ(j.at("assumptions").at("params"), "upper");
  EXPECT_EQ(j.at("assumptions").at("t_final_s"), 5.0);
  const CommandResult flag = run("simulate --config " + cfg.string() + " --solver cvode --json");
  ASSERT_EQ(flag.status, 0) << flag.err;
  EXPECT_EQ(json::parse(flag.out).at("solver").at("name"), "cvode");
  {
    std::ofstream out(cfg);
    out << "rtol = \"tight\"\n";
  }
  const CommandResult bad = run("simulate --config " + cfg.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("'rtol' must be a number"), std::string::npos) << bad.err;
  {
    std::ofstream out(cfg);
    out << "bogus = 1\n";
  }
  const CommandResult unknown = run("simulate --config " + cfg.string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("bogus"), std::string::npos) << unknown.err;
}

TEST(SimulateCli, TomlBoundsAndDuplicateKeys) {
  // Issue 28: the bound is the scenario's, so it holds from --config too; a key spelled both
  // ways ('t-final', 't_final') is refused naming both instead of silently keeping one.
  const hevctl::test_support::ScratchDir scratch("sim_toml");
  const fs::path& dir = scratch.path();
  std::ofstream(dir / "tiny.toml") << "sample_period = 1e-12\n";
  std::ofstream(dir / "twice.toml") << "t-final = 10\nt_final = 20\n";
  const CommandResult tiny = run("simulate --config " + (dir / "tiny.toml").string());
  EXPECT_EQ(tiny.status, 2) << tiny.err;
  EXPECT_NE(tiny.err.find("2e+13 samples, beyond the limit of 1e+08"), std::string::npos)
      << tiny.err;
  const CommandResult twice = run("simulate --config " + (dir / "twice.toml").string());
  EXPECT_EQ(twice.status, 2) << twice.err;
  EXPECT_EQ(lines(twice.err), 1) << twice.err;
  EXPECT_NE(twice.err.find("'t-final' and 't_final' are the same key"), std::string::npos)
      << twice.err;
}

TEST(SimulateCli, LongValuesAreQuotedShortAndAreBadInput) {
  // Issue 28: an error line quotes at most ~100 characters of the input. A 5000-character
  // --profile was exit 1, "filesystem error: File name too long", quoting all of it; a long
  // transfer function was quoted whole, twice.
  const std::string name(5000, 'p');
  const CommandResult profile = run("simulate --profile " + name);
  EXPECT_EQ(profile.status, 2) << profile.err.substr(0, 300);
  EXPECT_EQ(lines(profile.err), 1);
  EXPECT_LT(profile.err.size(), 400u) << profile.err.substr(0, 300);
  EXPECT_NE(profile.err.find("... (5000 bytes)"), std::string::npos) << profile.err.substr(0, 300);
  const CommandResult tf = run("simulate --controller '1/(s+1)" + std::string(5000, 'x') + "'");
  EXPECT_EQ(tf.status, 2) << tf.err.substr(0, 300);
  EXPECT_EQ(lines(tf.err), 1);
  EXPECT_LT(tf.err.size(), 500u) << tf.err.substr(0, 300);
}

TEST(LinearizeCli, LinmodAtTheOriginReproducesEq27) {
  const CommandResult r = run("linearize --subsystem vehicle --at origin --method linmod --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  // Paper eq (27): 7906/(s^2 + 2 s + 0.001), printed to 4 digits.
  const auto num = j.at("tf").at("num").get<std::vector<double>>();
  const auto den = j.at("tf").at("den").get<std::vector<double>>();
  ASSERT_EQ(num.size(), 1u);
  ASSERT_EQ(den.size(), 3u);
  EXPECT_NEAR(num[0] / den[0], 7906.0, 0.5);
  EXPECT_NEAR(den[1] / den[0], 2.0, 0.001);
  EXPECT_NEAR(den[2] / den[0], 0.001, 0.00001);
  EXPECT_EQ(j.at("method"), "linmod");
  for (const char* k : {"a", "b", "c", "d"}) EXPECT_TRUE(j.at("ss").contains(k)) << k;
  EXPECT_TRUE(j.contains("point"));
}

TEST(LinearizeCli, TrimPointWithCentralDifferences) {
  const CommandResult r =
      run("linearize --subsystem plant --at trim:speed=20,grade=10 --method central --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("tf").at("den").size(), 6u);
}

TEST(SimulateCli, FuzzyPidAndSlidingModeMras) {
  // STF-PID: the paper's claim (Tables 4-5) that it beats the PID holds in this scenario.
  const CommandResult pid = run("simulate --controller pid --json");
  const CommandResult stf = run("simulate --controller stf-pid --json");
  ASSERT_EQ(pid.status, 0) << pid.err;
  ASSERT_EQ(stf.status, 0) << stf.err;
  const json jp = json::parse(pid.out);
  const json js = json::parse(stf.out);
  EXPECT_LT(js["metrics"]["iae"].get<double>(), jp["metrics"]["iae"].get<double>());
  EXPECT_EQ(js["assumptions"]["controller_name"], "stf-pid");
  EXPECT_TRUE(js["assumptions"]["controller"].contains("rules_file"));
  // SM-MRAS: the CLI's IAAE/ISAE equal the study's own run of the same scenario (an
  // independent wiring of controller, hook and integrals: study::run_sm_mras).
  const CommandResult mras = run("simulate --controller sm-mras --reference-model rm2 --json");
  ASSERT_EQ(mras.status, 0) << mras.err;
  const json jm = json::parse(mras.out);
  const hevctl::study::MrasRun ref = hevctl::study::run_sm_mras(
      hevctl::plant::nominal_parameters(), hevctl::control::paper_sm_mras_options("rm2"));
  EXPECT_NEAR(jm["metrics"]["iaae"].get<double>(), ref.iaae, 1e-9 * ref.iaae);
  EXPECT_NEAR(jm["metrics"]["isae"].get<double>(), ref.isae, 1e-9 * ref.isae);
  EXPECT_EQ(jm["assumptions"]["controller"]["reference_model"], "rm2");
}

INSTANTIATE_TEST_SUITE_P(
    Simulate, CommandBadInput,
    ::testing::Values(
        BadInput{"simulate --controller fuzzy", "fuzzy"},
        BadInput{"simulate --grade const:95", "const:95"},
        BadInput{"simulate --grade const:abc", "abc"},
        BadInput{"simulate --grade random:-1", "random:-1"},
        BadInput{"simulate --profile /nonexistent.csv", "/nonexistent.csv"},
        BadInput{"simulate --params sample:x", "sample:x"},
        BadInput{"simulate --params heavy", "heavy"},
        BadInput{"simulate --engine-map turbo", "turbo"},
        BadInput{"simulate --solver euler", "euler"}, BadInput{"simulate --rtol 2", "rtol"},
        BadInput{"simulate --start flying", "flying"}, BadInput{"simulate --brake disc", "disc"},
        BadInput{"simulate --brake friction --brake-decel 0", "--brake-decel 0"},
        BadInput{"simulate --brake friction --realization "
                 "continuous",
                 "--brake friction"},
        BadInput{"linearize --subsystem engine", "engine"},
        BadInput{"linearize --at trim:speed=abc", "speed=abc"},
        BadInput{"linearize --at trim:grade=3", "speed"},
        BadInput{"linearize --method guess", "guess"},
        BadInput{"simulate --controller sm-mras "
                 "--reference-model rm3",
                 "rm3"},
        BadInput{"simulate --controller sm-mras --switching "
                 "tanh",
                 "tanh"},
        BadInput{"simulate --controller stf-pid --fuzzy-rules "
                 "/nonexistent.fll",
                 "/nonexistent.fll"},
        BadInput{"simulate --controller stf-pid "
                 "--realization continuous",
                 "continuous"},
        // Issue 28: bounded before it starts (these ran for hours), and a floor
        // under --rtol (1e-300 was reported as used).
        BadInput{"simulate --sample-period 1e-12", "2e+13 samples, beyond the limit"},
        BadInput{"simulate --sample-period 1e-7 --t-final 1e5", "1e+12 samples"},
        BadInput{"simulate --t-final 20 --max-steps 19999", "limit of 19999"},
        BadInput{"simulate --rtol 1e-300", "--rtol 1e-300: expected 1e-13 <= rtol"},
        // --repeat multiplies the run: 1000 x 2e7 samples.
        BadInput{"simulate --t-final 2e4 --repeat 1000", "--repeat 1000: 2e+10 samples in all"},
        // Files: a directory, and /dev/zero (read whole, it never ended).
        BadInput{"simulate --profile /tmp", "is a directory"},
        BadInput{"simulate --grade /dev/zero", "line longer than 1024 bytes"},
        BadInput{"simulate --params /tmp", "is a directory"},
        BadInput{"simulate --params /dev/zero", "larger than 67108864 bytes"},
        BadInput{"simulate --config /tmp", "--config '/tmp': is a directory"},
        BadInput{"simulate --config /dev/zero", "larger than 67108864 bytes"}),
    hevctl::test_support::ParamName<&BadInput::args>());

// ---- the field table (core/fields.h): one entry drives flags, TOML, validation and docs ----

struct ScratchOptions {
  double gain = 2.0;
  std::optional<hevctl::lti::C2dMethod> method;
};

hevctl::core::FieldTable<ScratchOptions> scratch_table(bool with_gain) {
  std::vector<hevctl::core::Field<ScratchOptions>> f;
  f.push_back(hevctl::core::optional_name_field<ScratchOptions>(
      "method", &ScratchOptions::method, hevctl::lti::kC2dMethodNames, "auto", "a c2d method"));
  // The one line that adds a knob:
  if (with_gain) {
    f.push_back(hevctl::core::number_field<ScratchOptions>(
        "gain", &ScratchOptions::gain, "V/V", "(0, 10]", "the scratch gain", [](double x) {
          return x > 0.0 && x <= 10.0 ? std::string() : std::string("expected 0 < K <= 10");
        }));
  }
  return hevctl::core::FieldTable<ScratchOptions>(std::move(f));
}

TEST(FieldTable, AFieldAddedOnceAppearsInFlagsTomlValidationAndDocs) {
  const auto without = scratch_table(false);
  const auto table = scratch_table(true);
  // Flags: --gain exists only with the entry, and parses into the struct.
  {
    ScratchOptions o;
    CLI::App app;
    hevctl::cli::add_field_options(app, without, o);
    EXPECT_THROW(app.parse(std::vector<std::string>{"5", "--gain"}), CLI::ParseError);
  }
  ScratchOptions o;
  CLI::App app;
  hevctl::cli::add_field_options(app, table, o);
  app.parse(std::vector<std::string>{"zoh", "--method", "3.5", "--gain"});  // reversed argv
  EXPECT_EQ(o.gain, 3.5);
  EXPECT_EQ(o.method, hevctl::lti::C2dMethod::kZoh);
  EXPECT_NE(app.help().find("--gain"), std::string::npos);
  // TOML: written and read back, '_' or '-', unknown keys returned, wrong types refused.
  const std::string toml = hevctl::study::to_toml(table, o);
  EXPECT_NE(toml.find("gain = 3.5"), std::string::npos) << toml;
  ScratchOptions back;
  EXPECT_TRUE(hevctl::study::apply_toml(table, back, toml, "t.toml").empty());
  EXPECT_EQ(back.gain, 3.5);
  EXPECT_EQ(back.method, hevctl::lti::C2dMethod::kZoh);
  EXPECT_EQ(hevctl::study::apply_toml(without, back, toml, "t.toml"),
            std::vector<std::string>{"gain"});
  EXPECT_THROW((void)hevctl::study::apply_toml(table, back, "gain = 'big'\n", "t.toml"),
               std::invalid_argument);
  // Validation: the entry's own range, naming the key as the flag.
  back.gain = 11.0;
  try {
    table.check(back);
    ADD_FAILURE() << "gain 11 accepted";
  } catch (const hevctl::core::OptionError& e) {
    EXPECT_EQ(e.key(), "gain");
    EXPECT_STREQ(e.what(), "--gain 11: expected 0 < K <= 10");
  }
  EXPECT_NO_THROW(without.check(back));
  // Docs: one row of the generated option table.
  EXPECT_NE(table.markdown().find("| `--gain` | number | V/V | (0, 10] | `2` | the scratch gain |"),
            std::string::npos)
      << table.markdown();
  EXPECT_EQ(without.markdown().find("--gain"), std::string::npos);
}

TEST(FieldTable, DuplicateAndAliasedKeysAreRefused) {
  // A key twice in one table is a bug in hevctl; in a document, two spellings of one key are
  // bad input ('t-final' and 't_final'), as are unknown names.
  std::vector<hevctl::core::Field<ScratchOptions>> twice;
  for (int i = 0; i < 2; ++i) {
    twice.push_back(
        hevctl::core::number_field<ScratchOptions>("gain", &ScratchOptions::gain, "", "", "g"));
  }
  EXPECT_THROW(hevctl::core::FieldTable<ScratchOptions>{std::move(twice)}, std::logic_error);
  hevctl::study::Scenario s;
  EXPECT_THROW((void)hevctl::study::apply_scenario_toml(s, "t-final = 1\nt_final = 2\n", "t", {}),
               std::invalid_argument);
  EXPECT_THROW(hevctl::study::set_option(s, "no-such-key", "1"), std::invalid_argument);
}

TEST(FieldTable, TheDocsTableIsTheScenarioTable) {
  // docs/cli.md's simulate option table is generated from study::scenario_fields(): regenerate
  // it with HEVCTL_UPDATE_GOLDEN=1 (this test writes it between the markers).
  const std::string begin =
      "<!-- scenario-options:begin (generated from study::scenario_fields()) -->\n";
  const std::string end = "<!-- scenario-options:end -->";
  const fs::path path = hevctl::test_support::source_path("docs/cli.md");
  std::string doc = hevctl::test_support::read_source_file("docs/cli.md");
  const std::size_t b = doc.find(begin);
  const std::size_t e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/cli.md lacks the marker " << begin;
  ASSERT_NE(e, std::string::npos);
  const std::string expected = hevctl::study::scenario_fields().markdown();
  const std::string actual = doc.substr(b + begin.size(), e - b - begin.size());
  if (actual != expected && std::getenv("HEVCTL_UPDATE_GOLDEN") != nullptr) {
    doc.replace(b + begin.size(), e - b - begin.size(), expected);
    std::ofstream(path, std::ios::binary) << doc;
    return;
  }
  EXPECT_EQ(actual, expected) << "regenerate with HEVCTL_UPDATE_GOLDEN=1";
}

}  // namespace
