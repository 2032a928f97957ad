// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A command whose options are one field table (core/fields.h): analyze, hinf, reduce,
// discretize and codegen. The table gives its flags (--KEY) and the keys of its --config FILE;
// the command adds --json, --out DIR and, when it draws, --no-figures.

#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "hevctl/cli/common_options.h"
#include "hevctl/cli/config_file.h"
#include "hevctl/cli/field_options.h"
#include "hevctl/core/fields.h"

namespace hevctl::cli {

/// What a command says of itself in --help.
struct CommandHelp {
  std::string name;         ///< "reduce"
  std::string description;  ///< the subcommand's line in `hevctl --help`
  std::string files;        ///< what --out DIR holds (add_out_option)
  Figures figures = Figures::kNone;
};

/// Adds the command `help.name` (add_command) with a flag for every field of `table`,
/// --config FILE, and add_output_options. When it runs, the file is applied to the flags'
/// `Query` (apply_config_file: a flag given beside it wins), and then `action(query, output)`.
/// Returns the subcommand, for the command's other flags.
template <typename Query>
CLI::App* add_query_command(CLI::App& app, std::function<int()>& run, const CommandHelp& help,
                            const core::FieldTable<Query>& table,
                            std::function<int(const Query&, const OutputOptions&)> action) {
  struct State {
    Query query;
    std::string config;
    OutputOptions output;
  };
  const auto [cmd, state] =
      add_command<State>(app, run, help.name, help.description,
                         [&table, action = std::move(action)](State& s, const CLI::App& c) {
                           apply_config_file(table, s.query, s.config, c);
                           return action(s.query, s.output);
                         });
  add_field_options(cmd, table, state.query);
  add_config_option(cmd, state.config);
  add_output_options(cmd, state.output, help.files, help.figures);
  // `cmd` is a reference (Command<State>::cmd) to the subcommand, which `app` owns; cppcheck
  // 2.10 takes the structured binding for a local object.
  // cppcheck-suppress returnDanglingLifetime
  return &cmd;
}

/// Refuses a required option that neither the command line nor --config gave:
/// std::invalid_argument "--KEY is required (or KEY in --config)".
inline void require_option(bool given, const std::string& key) {
  if (!given) throw std::invalid_argument("--" + key + " is required (or " + key + " in --config)");
}

}  // namespace hevctl::cli
