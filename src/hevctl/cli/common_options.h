// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The flags that mean one thing in every subcommand (docs/cli.md, "One vocabulary"), each
// registered here with one help text: --json, --out DIR, --threads, --seed, --discretization,
// --config FILE, and the refusal of a renamed flag's old spelling.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace hevctl::cli {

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

/// --discretization M: a c2d method (lti::parse_c2d_method's names). `note` is what the
/// command does without it ("default tustin").
CLI::Option* add_discretization_option(CLI::App& cmd, std::string& method, const std::string& note);

/// --config FILE: a TOML file of the command's options; flags given beside it override it.
CLI::Option* add_config_option(CLI::App& cmd, std::string& config);

/// A flag renamed to `new_name`: `old_name` is listed under "Renamed flags" in --help and
/// refused (exit 2) with one line naming `new_name`.
void add_renamed_flag(CLI::App& cmd, const std::string& old_name, const std::string& new_name);

}  // namespace hevctl::cli
