// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reproduce` end to end: fast prefixes, and the full run twice (1 and 2 threads) with
// every output file compared byte for byte and report.html loaded in headless Chromium
// (Debian chromium, installed by tools/setup-deps.sh), which must report every image loaded.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/test_support/files.h"
#include "hevctl/test_support/golden.h"
#include "hevctl/test_support/source_tree.h"

#include "cli_runner.h"
#include "render_check.h"

namespace hevctl::cli {
namespace {

using test_support::read_file;
using testing::images_loaded_in_chromium;
using testing::lines;
using testing::run;

std::filesystem::path fresh_dir(const std::string& name) {
  return test_support::fresh_path("reproduce_" + name);
}

TEST(CliReproduce, Table7WritesResultsReportAndTables) {
  const std::filesystem::path dir = fresh_dir("t7");
  const auto r = run("reproduce --only table7.P.nominal --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("reproduce: [1/1] table7 nominal"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("table7.P.nominal.GM"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "results.json"));
  ASSERT_EQ(j["entries"].size(), 5U);
  for (const auto& e : j["entries"]) {
    for (const char* k : {"id", "paper", "ours", "unit", "status", "note"})
      EXPECT_TRUE(e.contains(k)) << k;
  }
  EXPECT_EQ(j["entries"][3]["id"], "table7.P.nominal.GM");
  EXPECT_EQ(j["entries"][3]["status"], "reproduced");
  EXPECT_TRUE(j["assumptions"].is_object());
  EXPECT_TRUE(j.contains("version"));
  const std::string md = read_file(dir / "report.md");
  EXPECT_NE(md.find("| table7.P.nominal.PM |"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "tables" / "table7.csv"));
  std::filesystem::remove_all(dir);
}

TEST(CliReproduce, JsonGoesToStdoutAndRerunsAreIdentical) {
  const std::filesystem::path dir = fresh_dir("json");
  const auto a = run("reproduce --json --only hinf --out " + dir.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["entries"].size(), 3U);
  const std::string first = read_file(dir / "results.json");
  EXPECT_EQ(nlohmann::json::parse(first), j);
  const auto b = run("reproduce --json --only hinf --out " + dir.string());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(read_file(dir / "results.json"), first);
  std::filesystem::remove_all(dir);
}

std::map<std::string, std::string> files_under(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[std::filesystem::relative(e.path(), dir).string()] = ss.str();
  }
  return out;
}

// The golden file of results.json (src/hevctl/cli/test/data/results.golden.json): every
// entry's id, paper, unit and status exactly, and our values to 7 significant digits (4 for the
// nonlinear simulations of Tables 4-6 and of the standard cycles, whose last digits move with the
// integrator's tolerance-level details; fewer for the entries of kFewerDigits), as in SUNDIALS'
// answer files: the file keeps each value rounded to its entry's digits, and ours, unrounded,
// must agree with it to those digits (test_support::numbers_agree; comparing rounded values for
// equality failed wherever a value sat near a rounding boundary). Regenerate after a deliberate
// change with HEVCTL_UPDATE_GOLDEN=1 and review the diff.
constexpr const char* kGoldenFile = "src/hevctl/cli/test/data/results.golden.json";

nlohmann::json rounded(const nlohmann::json& v, int digits) {
  if (v.is_number()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v.get<double>());
    return nlohmann::json::parse(buf);
  }
  if (v.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(rounded(x, digits));
    return out;
  }
  return v;
}

// Entries that the computation determines to fewer digits than their group, each with the
// reason (issue 28 item 10). Measured: the full reproduce with the reference BLAS/LAPACK (Debian
// libblas3/liblapack3 3.11.0) and with OpenBLAS 0.3.21 (libopenblas0-pthread, selected by
// LD_LIBRARY_PATH). 105 values differ; every other one agrees to 10.6 significant digits or more
// (the H-inf controllers' and the trim design's nominal runs and cycles, 1e-10 to 1e-15 apart).
struct EntryDigits {
  const char* id;
  int digits;
};
constexpr EntryDigits kFewerDigits[] = {
    // The nonlinear Monte Carlo of the H-inf controllers over the parameter box: the controller
    // comes out of SLICOT's SB10FD and LAPACK, whose last bits depend on the BLAS (OpenBLAS's
    // kernels sum in another order); the nominal runs carry that as 1e-13 to 1e-11, but a
    // sample whose adaptive step sequence or saturation switch falls differently moves by
    // 1e-7: ISE min 800.32487 against 800.32481 m^2/s (8.7e-8) for table7.Hinf; for the trim
    // design IAE min 20.518795 against 20.518793 m (8.2e-8) and max 65.118458 against 65.118467
    // (1.4e-7), ISE min 65.771532 against 65.771542 m^2/s (1.5e-7) and max 439.92472 against
    // 439.92474 (4.3e-8). 8 digits agree at worst; compared to 6.
    {"nonlinear.table7.Hinf.mc.ISE", 6},
    {"nonlinear.hinf_trim.mc.IAE", 6},
    {"nonlinear.hinf_trim.mc.ISE", 6},
};

int golden_digits(const std::string& id) {
  for (const EntryDigits& e : kFewerDigits)
    if (id == e.id) return e.digits;
  for (const char* p : {"table4.", "table5.", "table6.", "cycles."})
    if (id.rfind(p, 0) == 0) return 4;
  return 7;
}

nlohmann::json golden_of(const nlohmann::json& results) {
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& e : results["entries"]) {
    const std::string id = e["id"];
    entries.push_back({{"id", id},
                       {"paper", e["paper"]},
                       {"unit", e["unit"]},
                       {"status", e["status"]},
                       {"ours", rounded(e["ours"], golden_digits(id))}});
  }
  return {{"entries", entries}};
}

void expect_matches_golden(const nlohmann::json& results) {
  const nlohmann::json ours = golden_of(results);
  if (std::getenv("HEVCTL_UPDATE_GOLDEN") != nullptr) {
    const std::filesystem::path path = hevctl::test_support::source_path(kGoldenFile);
    std::ofstream(path) << ours.dump(1) << "\n";
    GTEST_SKIP() << "golden file rewritten: " << path;
  }
  const nlohmann::json golden = hevctl::test_support::load_json(kGoldenFile);
  const auto& g = golden["entries"];
  const auto& o = results["entries"];
  ASSERT_EQ(o.size(), g.size()) << "entries added or removed: update the golden file";
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::string id = g[i]["id"];
    for (const char* key : {"id", "paper", "unit", "status"}) {
      EXPECT_EQ(o[i][key], g[i][key]) << "entry " << i << " (" << id << "): " << key;
    }
    EXPECT_TRUE(
        hevctl::test_support::json_numbers_agree(g[i]["ours"], o[i]["ours"], golden_digits(id)))
        << "entry " << i << " (" << id << ")";
  }
}

// What the report's standard-cycles section says (docs/cycles.md), on the whole cycles: the PID
// and the STF-PID stay inside EPA's band on every cycle and column (RMSSE under 0.2 m/s); the
// SM-MRAS runs away (DR, the distance driven beyond the cycle's, over 100 %); the trim H-inf,
// in the single loop without integral action from rest, falls far behind (DR below -50 %).
void expect_standard_cycle_verdicts(const nlohmann::json& results) {
  std::map<std::string, nlohmann::json> ours;
  for (const auto& e : results["entries"]) ours[e["id"].get<std::string>()] = e["ours"];
  auto at = [&](const std::string& id) {
    EXPECT_TRUE(ours.count(id)) << id;
    return ours.count(id) ? ours[id] : nlohmann::json();
  };
  for (const char* cycle : {"nedc", "wltc3b", "ftp75"}) {
    for (const char* col : {"nominal", "lower", "upper"}) {
      const std::string base = std::string("cycles.") + cycle + ".";
      for (const char* c : {"pid.", "stf-pid."}) {
        EXPECT_EQ(at(base + c + col + ".trace_violations"), 0) << base << c << col;
        EXPECT_LT(at(base + c + col + ".j2951").at(5).get<double>(), 0.2) << base << c << col;
      }
      EXPECT_GT(at(base + "sm-mras." + col + ".j2951").at(1).get<double>(), 100.0) << base << col;
      EXPECT_LT(at(base + "hinf_trim." + col + ".j2951").at(1).get<double>(), -50.0) << base << col;
    }
  }
}

TEST(CliReproduce, FullRunIsByteIdenticalForAnyThreadCountAndRendersInChromium) {
  const std::filesystem::path a = fresh_dir("full_a");
  const std::filesystem::path b = fresh_dir("full_b");
  const auto ra = run("reproduce --threads 2 --out " + a.string());
  ASSERT_EQ(ra.status, 0) << ra.err;
  EXPECT_NE(ra.out.find("report: " + (a / "report.html").string()), std::string::npos) << ra.out;
  const nlohmann::json results = nlohmann::json::parse(read_file(a / "results.json"));
  expect_matches_golden(results);
  expect_standard_cycle_verdicts(results);
  const auto rb = run("reproduce --threads 1 --out " + b.string());
  ASSERT_EQ(rb.status, 0) << rb.err;
  EXPECT_EQ(ra.out.substr(0, ra.out.find("report: ")), rb.out.substr(0, rb.out.find("report: ")));
  auto fa = files_under(a);
  auto fb = files_under(b);
  // Only the wall-clock timings may differ.
  ASSERT_TRUE(fa.erase("timings.json"));
  ASSERT_TRUE(fb.erase("timings.json"));
  ASSERT_EQ(fa.size(), fb.size());
  int figures = 0;
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between the runs";
    figures += name.size() > 4 && name.substr(name.size() - 4) == ".svg";
  }
  // Every figure the issue asks for: 6(c), 7-17 and the studies beyond the paper.
  for (const char* stem :
       {"fig06c", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14", "fig15",
        "fig16", "fig17", "mc-histograms", "physical-box", "hinfopt"}) {
    bool found = false;
    for (const auto& [name, bytes] : fa) found |= name.find("figures/" + std::string(stem)) == 0;
    EXPECT_TRUE(found) << stem;
  }
  EXPECT_GE(figures, 16);
  for (const auto& [name, bytes] : fa) {
    if (name.rfind("figures/", 0) == 0 && name.ends_with(".svg")) {
      const std::string stem = name.substr(0, name.size() - 4);
      EXPECT_TRUE(fa.count(stem + ".png")) << stem;
      EXPECT_TRUE(fa.count(stem + ".csv")) << stem;
    }
  }

  const std::filesystem::path profile = fresh_dir("chromium");
  std::filesystem::create_directories(profile);
  const auto [loaded, total] = images_loaded_in_chromium(a / "report.html", profile);
  EXPECT_EQ(total, figures);
  EXPECT_EQ(loaded, total);
  // The check is real: with one image gone, Chromium reports it missing.
  std::filesystem::remove(b / "figures" / "fig13-uncertain-step-p.svg");
  const auto [loaded_b, total_b] = images_loaded_in_chromium(b / "report.html", profile);
  EXPECT_EQ(total_b, figures);
  EXPECT_EQ(loaded_b, figures - 1);
  std::filesystem::remove_all(profile);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(CliReproduce, NoFiguresNeedsNoGnuplot) {
  const std::filesystem::path dir = fresh_dir("nofig");
  const auto r = run("reproduce --no-figures --only fig --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "figures"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  std::filesystem::remove_all(dir);
}

// A prefix that selects nothing is a typo, not an empty report: bad input (DESIGN.md), before
// --out is created.
TEST(CliReproduce, UnknownPrefixIsBadInputInOneLine) {
  const std::filesystem::path dir = fresh_dir("none");
  const auto r = run("reproduce --json --only no-such-id --out " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("'no-such-id'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir));
  std::filesystem::remove_all(dir);
}

TEST(CliReproduce, UnwritableOutIsBadInputInOneLine) {
  const std::filesystem::path file = fresh_dir("file");
  { std::ofstream(file) << "x"; }
  const auto r = run("reproduce --only routh --out " + (file / "sub").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace hevctl::cli
