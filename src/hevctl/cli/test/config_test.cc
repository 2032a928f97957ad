// SPDX-License-Identifier: GPL-3.0-or-later
// --config FILE of reduce, discretize and codegen, whose options are one field table each
// (cli/query_command.h; issue 29 item 6: --config on every command that takes a design): the
// file gives the document the same options as flags give; a flag beside the file wins over
// it; an unknown key, a value of the wrong type and a value its field refuses are bad input
// (exit 2, one line naming --config FILE and the key, nothing on stdout: bad_input_test's
// Config* rows).
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "hevctl/test_support/files.h"
#include "hevctl/test_support/test_name.h"

#include "cli_runner.h"

namespace {

using namespace hevctl::cli::testing;

// `text` as the file NAME under `dir`; its path.
std::string write_config(const hevctl::test_support::ScratchDir& dir, std::string_view name,
                         const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// "codegen" writes under --out, which it requires: a directory of its own for each run.
std::string with_out(const std::string& command, const hevctl::test_support::ScratchDir& dir,
                     std::string_view run_name) {
  if (!command.starts_with("codegen")) return command;
  return command + " --out " + (dir / run_name).string();
}

struct ConfigCase {
  const char* command;  // the command and --json
  const char* toml;     // the file
  const char* flags;    // the same options as flags
  const char* beside;   // a flag given beside the file
  const char* won;      // the flags with `beside` in place of the file's value
};
void PrintTo(const ConfigCase& c, std::ostream* os) { *os << c.command << " " << c.flags; }

class ConfigGivesTheFlags : public testing::TestWithParam<ConfigCase> {};

TEST_P(ConfigGivesTheFlags, AndAFlagBesideItWins) {
  const ConfigCase& c = GetParam();
  const hevctl::test_support::ScratchDir dir("cli_config");
  const std::string config = write_config(dir, "run.toml", c.toml);
  const std::string command(c.command);
  const CommandResult from_file = run(with_out(command, dir, "file") + " --config " + config);
  const CommandResult from_flags = run(with_out(command, dir, "flags") + " " + c.flags);
  ASSERT_EQ(from_flags.status, 0) << from_flags.err;
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_EQ(from_file.out, from_flags.out);
  const CommandResult beside =
      run(with_out(command, dir, "beside") + " --config " + config + " " + c.beside);
  const CommandResult won = run(with_out(command, dir, "won") + " " + c.won);
  ASSERT_EQ(won.status, 0) << won.err;
  ASSERT_EQ(beside.status, 0) << beside.err;
  EXPECT_EQ(beside.out, won.out);
  EXPECT_NE(beside.out, from_flags.out);  // the flag changed the result
}

INSTANTIATE_TEST_SUITE_P(
    Commands, ConfigGivesTheFlags,
    testing::Values(
        ConfigCase{"reduce --json", "method = \"balanced\"\norder = 3\n",
                   "--method balanced --order 3", "--order 2", "--method balanced --order 2"},
        // Keys spelled with '_' or '-', numbers as TOML integers or floats.
        ConfigCase{"discretize --json",
                   "controller = \"paper:C_hinf\"\nsample_period = 0.01\n"
                   "discretization = \"tustin\"\nprewarp = 50\n",
                   "--controller paper:C_hinf --sample-period 0.01 --discretization tustin "
                   "--prewarp 50",
                   "--prewarp 20",
                   "--controller paper:C_hinf --sample-period 0.01 --discretization tustin "
                   "--prewarp 20"},
        ConfigCase{"codegen --json",
                   "controller = \"paper:C_hinf\"\nsample-period = 1e-3\nprecision = \"float\"\n"
                   "realization = \"modal\"\nlimits = \"-6,6\"\nmax_samples = 20001\n",
                   "--controller paper:C_hinf --sample-period 1e-3 --precision float "
                   "--realization modal --limits=-6,6 --max-samples 20001",
                   "--realization sos",
                   "--controller paper:C_hinf --sample-period 1e-3 --precision float "
                   "--realization sos --limits=-6,6"}),
    [](const testing::TestParamInfo<ConfigCase>& p) {
      const std::string_view command(p.param.command);
      return std::string(command.substr(0, command.find(' ')));
    });

// A required option may come from the file or the command line; with neither it is refused,
// naming both places.
TEST(ConfigRequired, FromEitherPlaceAndRefusedFromNeither) {
  const hevctl::test_support::ScratchDir dir("cli_config_required");
  const std::string config =
      write_config(dir, "controller.toml", "controller = \"paper:C_hinf\"\n");
  const CommandResult flag = run("discretize --json --config " + config + " --sample-period 0.1");
  ASSERT_EQ(flag.status, 0) << flag.err;
  EXPECT_EQ(flag.out, run("discretize --json --controller paper:C_hinf --sample-period 0.1").out);
  expect_usage_error(run("discretize --config " + config),
                     "--sample-period is required (or sample-period in --config)");
  expect_usage_error(run("reduce --config " + config),
                     "--order is required (or order in --config)");
  expect_usage_error(run("codegen --sample-period 1e-3 --out " + (dir / "out").string()),
                     "--controller is required (or controller in --config)");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
