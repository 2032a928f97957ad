// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl reproduce` end to end, on fast prefixes only (the full run is study_reproduce_test's).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace hevctl::cli {
namespace {

using testing::lines;
using testing::run;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path fresh_dir(const std::string& name) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("hevctl_reproduce_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(CliReproduce, Table7WritesResultsReportAndTables) {
  const std::filesystem::path dir = fresh_dir("t7");
  const auto r = run("reproduce --only table7.P.nominal --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("reproduce: [1/1] table7 nominal"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("table7.P.nominal.GM"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read(dir / "results.json"));
  ASSERT_EQ(j["entries"].size(), 5U);
  for (const auto& e : j["entries"]) {
    for (const char* k : {"id", "paper", "ours", "unit", "status", "note"})
      EXPECT_TRUE(e.contains(k)) << k;
  }
  EXPECT_EQ(j["entries"][3]["id"], "table7.P.nominal.GM");
  EXPECT_EQ(j["entries"][3]["status"], "reproduced");
  EXPECT_TRUE(j["assumptions"].is_object());
  EXPECT_TRUE(j.contains("version"));
  const std::string md = read(dir / "report.md");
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
  const std::string first = read(dir / "results.json");
  EXPECT_EQ(nlohmann::json::parse(first), j);
  const auto b = run("reproduce --json --only hinf --out " + dir.string());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(read(dir / "results.json"), first);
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
