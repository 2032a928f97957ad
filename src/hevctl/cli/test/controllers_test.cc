// SPDX-License-Identifier: GPL-3.0-or-later
// Every controller in the nonlinear loop, end to end: simulate with Table 7's P and H∞
// controllers, a Routh reduction and the controller files of hinf --out and reduce --out,
// sampled and continuous; the nonlinear Monte Carlo of the H∞ controller (byte-identical for 1
// and 2 threads, different from the PID's); the one grammar in analyze and discretize.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

json simulate(const std::string& controller, const std::string& realization) {
  const CommandResult r =
      run("simulate --controller " + controller + " --realization " + realization + " --json");
  EXPECT_EQ(r.status, 0) << controller << " " << realization << ": " << r.err;
  return json::parse(r.out);
}

TEST(ControllersCli, TableSevenControllersRunSampledAndContinuous) {
  for (const char* c : {"paper:C_hinf", "gain:1e-4", "paper:C_hinf_r2"}) {
    const json s = simulate(c, "sampled");
    const json k = simulate(c, "continuous");
    ASSERT_EQ(s.at("status"), "ok") << c;
    ASSERT_EQ(k.at("status"), "ok") << c;
    EXPECT_EQ(s.at("assumptions").at("loop"), "single") << c;
    const double iae = s.at("metrics").at("iae").get<double>();
    EXPECT_TRUE(std::isfinite(iae)) << c;
    // The sampled law converges to the continuous one as h -> 0; at 1 ms these slow loops
    // differ by ~1e-5 relative (sim_loop_convergence_test has the order).
    EXPECT_NEAR(iae, k.at("metrics").at("iae").get<double>(), 1e-3 * iae) << c;
    EXPECT_FALSE(s.at("metrics").contains("elapsed_s"));
  }
  // The H∞ controller's anti-windup (Hanus, D = 0.23 != 0) and discretization are recorded.
  const json h = simulate("paper:C_hinf", "sampled");
  EXPECT_EQ(h.at("assumptions").at("controller").at("anti_windup"), "hanus (auto)");
}

TEST(ControllersCli, ControllerFilesOfHinfAndReduceRun) {
  const fs::path dir = fresh_path("ctl_files");
  const CommandResult hinf = run("hinf --no-figures --out " + (dir / "hinf").string());
  ASSERT_EQ(hinf.status, 0) << hinf.err;
  const CommandResult reduce =
      run("reduce --controller paper:C_hinf --method routh --order 2 --no-figures --out " +
          (dir / "reduce").string());
  ASSERT_EQ(reduce.status, 0) << reduce.err;
  for (const fs::path& file :
       {dir / "hinf" / "controller.json", dir / "reduce" / "controller.json"}) {
    for (const char* realization : {"sampled", "continuous"}) {
      const json j = simulate(file.string(), realization);
      EXPECT_EQ(j.at("status"), "ok") << file << " " << realization;
      EXPECT_EQ(j.at("assumptions").at("loop"), "single");
      EXPECT_TRUE(std::isfinite(j.at("metrics").at("iae").get<double>()));
    }
    // The same file in the LTI commands: the one grammar.
    const CommandResult a =
        run("analyze --plant paper:G_N --controller " + file.string() + " --json");
    EXPECT_TRUE(a.status == 0 || a.status == 1) << a.err;
    EXPECT_TRUE(json::parse(a.out).at("loop").contains("disk_margin"));
    const CommandResult d =
        run("discretize --controller " + file.string() + " --sample-period 1e-3 --json");
    ASSERT_EQ(d.status, 0) << d.err;
    // Tustin keeps the DC gain exactly in exact arithmetic; here the DC gain 7.7e-5 is
    // D − C A⁻¹ B = 0.23 − 0.2299…, a cancellation of ~3e3, in the file's as-synthesized
    // realization (measured: 8.7e-6 relative apart), hence 1e-4.
    const json dj = json::parse(d.out);
    EXPECT_NEAR(dj.at("dcgain").get<double>(), dj.at("continuous_dcgain").get<double>(),
                1e-4 * std::abs(dj.at("continuous_dcgain").get<double>()));
  }
  fs::remove_all(dir);
}

TEST(ControllersCli, BadControllerFilesAreExitTwoNamingFileAndKey) {
  // Issue 28: a controller file holding 1e999 was exit 1 with nlohmann's raw
  // "[json.exception.out_of_range.406]" and no file name; a directory read as "an empty file";
  // a deeply nested document risks the stack. Each is now one line, exit 2, the file named.
  const fs::path dir = fresh_path("ctl_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "huge.json")
      << R"({"realization": {"a": [[1e999]], "b": [[1]], "c": [[1]], "d": [[0]]}})";
  std::ofstream(dir / "deep.json") << std::string(100000, '[') << std::string(100000, ']');
  fs::create_directories(dir / "folder.json");
  // 12 levels of 150-character keys down to 1e999: the key path is excerpted whole (each key
  // excerpted alone made a 1,900-byte line; the controller_file fuzzer found the case).
  {
    std::string text;
    for (int k = 0; k < 12; ++k)
      text += "{\"" + std::string(150, static_cast<char>('a' + k)) + "\": ";
    text += "1e999" + std::string(12, '}');
    std::ofstream(dir / "longkeys.json") << text;
  }
  struct Case {
    std::string file;
    std::string needle;
  };
  const Case cases[] = {
      {(dir / "huge.json").string(), "huge.json': realization.a: a number beyond double range"},
      {(dir / "deep.json").string(), "nested deeper than 16 levels"},
      {(dir / "folder.json").string(), "folder.json': is a directory"},
      {(dir / "longkeys.json").string(), "longkeys.json': aaaaaaaaaa"},
  };
  for (const Case& c : cases) {
    for (const std::string cmd :
         {"analyze --plant paper:G_N --controller ", "simulate --t-final 1 --controller "}) {
      const CommandResult r = run(cmd + c.file);
      EXPECT_EQ(r.status, 2) << cmd << c.file << "\n" << r.err;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
      EXPECT_LT(r.err.size(), 600u) << r.err;
    }
  }
  fs::remove_all(dir);
}

TEST(ControllersCli, NonlinearMonteCarloOfTheHinfController) {
  const std::string base = "montecarlo --mode nonlinear --controller paper:C_hinf -n 24 --seed 3 ";
  const CommandResult one = run(base + "--threads 1 --json");
  const CommandResult two = run(base + "--threads 2 --json");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  const json h = json::parse(one.out);
  EXPECT_EQ(h.at("loop"), "single");
  const CommandResult pid =
      run("montecarlo --mode nonlinear --controller pid -n 24 --seed 3 --json");
  ASSERT_EQ(pid.status, 0) << pid.err;
  const json p = json::parse(pid.out);
  EXPECT_EQ(p.at("loop"), "cascade");
  EXPECT_NE(h.at("stats").at("iae").at("median"), p.at("stats").at("iae").at("median"));
  // The H∞ controller, designed on G_N, hardly moves the vehicle: several times the PID's IAE.
  EXPECT_GT(h.at("nominal").at("iae").get<double>(), 3.0 * p.at("nominal").at("iae").get<double>());
}

}  // namespace
