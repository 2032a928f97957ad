// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// --config FILE of a command whose options are one field table (core/fields.h): the file's keys
// are the table's, spelled as the flags without "--" ('-' or '_'), and a flag given on the
// command line wins over the file.

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"
#include "hevctl/study/options_toml.h"

namespace hevctl::cli {

/// Applies the TOML file `path` to `options` through `table` (study::apply_toml), leaving the
/// keys whose flags were given on `cmd`; nothing when `path` is empty. An unreadable file, a
/// value of the wrong type or out of its field's grammar, a key given twice and a key that is
/// not the table's are bad input (std::invalid_argument, one line naming --config FILE).
template <typename Options>
void apply_config_file(const core::FieldTable<Options>& table, Options& options,
                       const std::string& path, const CLI::App& cmd) {
  if (path.empty()) return;
  const std::string text = core::read_text_file(path, "--config");
  std::set<std::string> given;
  for (const CLI::Option* flag : cmd.get_options()) {
    if (flag->count() > 0 && !flag->get_lnames().empty()) given.insert(flag->get_lnames()[0]);
  }
  const std::vector<std::string> others = study::apply_toml(table, options, text, path, given);
  if (!others.empty()) {
    std::string keys;
    for (const core::Field<Options>& f : table.fields()) {
      keys += (keys.empty() ? "" : ", ") + std::string(f.key);
    }
    throw std::invalid_argument("--config " + path + ": unknown key '" +
                                core::excerpt(others.front()) + "'; the keys are " + keys);
  }
}

}  // namespace hevctl::cli
