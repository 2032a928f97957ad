// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A subcommand and the flags that mean one thing in every subcommand (docs/cli.md, "One
// vocabulary"), each registered here with one help text: --json, --out DIR, --no-figures,
// --threads, --seed, --config FILE, and the refusal of a renamed flag's old
// spelling.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/lti/discretize.h"

namespace hevctl::cli {

/// Adds the subcommand `name` (`description` in --help) to `app`. When the command line chooses
/// it, `run` becomes `action(subcommand)`, in which study::NumericalSetupError (an inner PI that
/// cannot be tuned, a model with no trim point there) is a NumericalFailure (exit 1). Returns
/// the subcommand, for its flags.
CLI::App* add_command(CLI::App& app, std::function<int()>& run, const std::string& name,
                      const std::string& description, std::function<int(const CLI::App&)> action);

/// A subcommand and the options its flags write into (alive as long as the app).
template <typename Options>
struct Command {
  CLI::App& cmd;
  Options& options;
};

/// add_command for a command that reads one `Options`, default-constructed and kept with the
/// subcommand: its flags write into it, and the command runs `action(options)` or, for an
/// `action` that also reads the command line (which flags were given), `action(options,
/// subcommand)`.
template <typename Options, typename Action>
Command<Options> add_command(CLI::App& app, std::function<int()>& run, const std::string& name,
                             const std::string& description, Action action) {
  auto options = std::make_shared<Options>();
  CLI::App* cmd = add_command(app, run, name, description, [options, action](const CLI::App& c) {
    if constexpr (std::is_invocable_r_v<int, Action, Options&, const CLI::App&>) {
      return action(*options, c);
    } else {
      return action(*options);
    }
  });
  return {*cmd, *options};
}

/// Whether a command draws figures under --out (and so takes --no-figures).
enum class Figures { kNone, kUnlessNoFigures };

/// Where a command's data goes: --json, --out DIR and, for a command that draws, --no-figures.
struct OutputOptions {
  bool json = false;
  std::string out;
  bool no_figures = false;
};

/// --json, --out DIR (writing `files`, as add_out_option says) and, with
/// Figures::kUnlessNoFigures, --no-figures, into `output`. Returns --out.
CLI::Option* add_output_options(CLI::App& cmd, OutputOptions& output, const std::string& files,
                                Figures figures);

/// --json: the command's JSON document on stdout in place of the summary.
void add_json_flag(CLI::App& cmd, bool& json);

/// --out DIR: the directory the command's files go to, written atomically (a temporary, then a
/// rename; all or none), created only after every input is validated. `files` names them
/// ("linearize.json", "step.csv, bode.csv and the figures ...").
CLI::Option* add_out_option(CLI::App& cmd, std::string& out, const std::string& files);

/// Writes each (name, contents) of `files` under `out` as one report::FileBatch (all or none),
/// after report::prepare_output_directory; nothing when `out` is empty.
void write_out_files(const std::string& out,
                     const std::vector<std::pair<std::string, std::string>>& files);

/// --threads N: worker threads (0 = all cores); the results never depend on it.
CLI::Option* add_threads_option(CLI::App& cmd, unsigned& threads);

/// --seed S: the seed of every random draw of the command (a 64-bit unsigned integer).
CLI::Option* add_seed_option(CLI::App& cmd, std::uint64_t& seed);

/// --prewarp W of a c2d by `method` (nullopt: tustin) at `sample_period` T: W itself when the
/// method is tustin and 0 < W < pi/T; std::invalid_argument naming --prewarp otherwise.
double checked_prewarp(double prewarp, std::optional<lti::C2dMethod> method, double sample_period);

/// --config FILE: a TOML file of the command's options; flags given beside it override it.
CLI::Option* add_config_option(CLI::App& cmd, std::string& config);

/// A flag renamed to `new_name`: `old_name` is listed under "Renamed flags" in --help and
/// refused (exit 2) with one line naming `new_name`.
void add_renamed_flag(CLI::App& cmd, const std::string& old_name, const std::string& new_name);

}  // namespace hevctl::cli
