// SPDX-License-Identifier: GPL-3.0-or-later
// Output files are a pure function of the inputs: every command that writes under --out is run
// twice into two directories, and every file is compared byte for byte. Wall time lives in
// timings.json alone (the one file exempt), and no other file mentions an elapsed time.
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"

#include "cli_runner.h"

namespace hevctl::cli {
namespace {

namespace fs = std::filesystem;
using testing::run;

struct WritingCommand {
  const char* name;
  const char* args;  // without --out
};

// What GoogleTest prints for the parameter (ctest -N, failure messages) instead of its bytes.
void PrintTo(const WritingCommand& c, std::ostream* os) { *os << "hevctl " << c.args; }

std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    files[fs::relative(entry.path(), dir).string()] = bytes.str();
  }
  return files;
}

class ReproducibleOutputs : public ::testing::TestWithParam<WritingCommand> {};

TEST_P(ReproducibleOutputs, TwoRunsWriteTheSameBytes) {
  const WritingCommand& c = GetParam();
  const fs::path root = hevctl::test_support::fresh_path(std::string("repro_") + c.name);
  std::map<std::string, std::string> first;
  for (const char* run_name : {"one", "two"}) {
    const std::string args = std::string(c.args) + " --out " + (root / run_name).string();
    const testing::CommandResult r = run(args);
    ASSERT_EQ(r.status, 0) << "hevctl " << args << "\n" << r.err;
    std::map<std::string, std::string> files = files_under(root / run_name);
    ASSERT_FALSE(files.empty()) << args;
    files.erase("timings.json");
    for (const auto& [path, bytes] : files) {
      // A wall time is a JSON key elapsed_s (or *_elapsed_s); the conventions text may name it.
      EXPECT_EQ(bytes.find("elapsed_s\":"), std::string::npos)
          << path << ": wall time outside timings.json";
    }
    if (first.empty()) {
      first = std::move(files);
      continue;
    }
    ASSERT_EQ(files.size(), first.size());
    for (const auto& [path, bytes] : files) {
      ASSERT_TRUE(first.contains(path)) << path;
      EXPECT_TRUE(bytes == first.at(path)) << path << " differs between two identical runs";
    }
  }
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(
    EveryWritingCommand, ReproducibleOutputs,
    ::testing::Values(
        WritingCommand{"analyze", "analyze --plant paper:G_N --controller paper:C_hinf"},
        WritingCommand{"simulate", "simulate"},
        WritingCommand{"simulate_continuous_cvode",
                       "simulate --controller paper:C_hinf --realization continuous "
                       "--solver cvode --t-final 5"},
        WritingCommand{"hinf", "hinf"}, WritingCommand{"hinf_bisection", "hinf --method bisection"},
        WritingCommand{"montecarlo_lti", "montecarlo --controller paper:C_hinf -n 40 --threads 2"},
        WritingCommand{"montecarlo_nonlinear",
                       "montecarlo --controller pid --mode nonlinear -n 8 --threads 2"},
        WritingCommand{"montecarlo_worst_case",
                       "montecarlo --controller gain:1e-4 --worst-case --box-samples 64"},
        WritingCommand{"reduce", "reduce --order 2"},
        WritingCommand{"linearize", "linearize --at trim:speed=20,grade=10 --method central"},
        WritingCommand{"discretize", "discretize --controller paper:C_hinf --sample-period 1e-3"},
        WritingCommand{"cycles", "cycles"},
        WritingCommand{"kharitonov", "kharitonov --case paper:2"},
        WritingCommand{"codegen", "codegen --controller paper:C_hinf --sample-period 1e-3"},
        WritingCommand{"codegen_cascade",
                       "codegen --controller cascade --sample-period 1e-3 --precision float"},
        WritingCommand{"reproduce", "reproduce --only table4"},
        WritingCommand{"reproduce_figure", "reproduce --only fig08"}),
    [](const ::testing::TestParamInfo<WritingCommand>& param_info) {
      return std::string(param_info.param.name);
    });

// The commands whose --out holds their --json document (issue 29, one vocabulary: --out on every
// command that makes data): the file is the very document --json prints, and nothing is written
// on bad input.
struct DocumentCommand {
  const char* name;
  const char* args;  // without --out and --json
  const char* file;  // the document under --out
};
void PrintTo(const DocumentCommand& c, std::ostream* os) { *os << "hevctl " << c.args; }

class OutHoldsTheJsonDocument : public ::testing::TestWithParam<DocumentCommand> {};

TEST_P(OutHoldsTheJsonDocument, FileEqualsStdout) {
  const DocumentCommand& c = GetParam();
  const fs::path dir =
      fs::temp_directory_path() / ("hevctl_document_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  const testing::CommandResult r = run(std::string(c.args) + " --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::map<std::string, std::string> files = files_under(dir);
  ASSERT_TRUE(files.contains(c.file)) << c.args;
  EXPECT_EQ(files.at(c.file), r.out);
  fs::remove_all(dir);
  const testing::CommandResult bad =
      run(std::string(c.args) + " --no-such-flag --out " + dir.string());
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_FALSE(fs::exists(dir));
}

INSTANTIATE_TEST_SUITE_P(
    CommandsThatMakeData, OutHoldsTheJsonDocument,
    ::testing::Values(DocumentCommand{"linearize", "linearize", "linearize.json"},
                      DocumentCommand{"discretize",
                                      "discretize --controller paper:C_hinf --sample-period 0.01 "
                                      "--discretization zoh",
                                      "discretize.json"},
                      DocumentCommand{"cycles", "cycles", "cycles.json"},
                      DocumentCommand{"kharitonov", "kharitonov --case paper:2 --no-figures",
                                      "kharitonov.json"}),
    [](const ::testing::TestParamInfo<DocumentCommand>& param_info) {
      return std::string(param_info.param.name);
    });

}  // namespace
}  // namespace hevctl::cli
