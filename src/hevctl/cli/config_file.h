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
#include <toml++/toml.h>

#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"
#include "hevctl/study/options_toml.h"

namespace hevctl::cli {

/// The flags given on `cmd`'s command line, by their long names without "--" (the keys a
/// --config FILE does not set).
inline std::set<std::string> given_flags(const CLI::App& cmd) {
  std::set<std::string> given;
  for (const CLI::Option* flag : cmd.get_options()) {
    if (flag->count() > 0 && !flag->get_lnames().empty()) given.insert(flag->get_lnames()[0]);
  }
  return given;
}

/// study::apply_toml of `text`, the --config file `path`, and then each field's own check
/// (core::Field::check) of the values the file set: a value its field refuses, by its grammar
/// or by its range, is core::OptionError naming --config FILE and the key. Returns the file's
/// keys that are not the table's.
template <typename Options>
std::vector<std::string> apply_config_text(const core::FieldTable<Options>& table, Options& options,
                                           const std::string& text, const std::string& path,
                                           const std::set<std::string>& given) {
  try {
    std::vector<std::string> others = study::apply_toml(table, options, text, path, given);
    for (const auto& entry : toml::parse(text, path)) {
      const std::string key = core::canonical_key(entry.first.str());
      const core::Field<Options>* field = table.find(key);
      if (field != nullptr && field->check && !given.contains(key)) field->check(options);
    }
    return others;
  } catch (const core::OptionError& e) {
    throw core::OptionError(e.key(), "--config " + path + ": " + e.what(),
                            core::OptionError::Verbatim{});
  }
}

/// Applies the TOML file `path` to `options` through `table` (apply_config_text), leaving the
/// keys whose flags were given on `cmd`; nothing when `path` is empty. An unreadable file, a
/// value of the wrong type, out of its field's grammar or range, a key given twice and a key
/// that is not the table's are bad input (std::invalid_argument, one line naming --config
/// FILE and the key).
template <typename Options>
void apply_config_file(const core::FieldTable<Options>& table, Options& options,
                       const std::string& path, const CLI::App& cmd) {
  if (path.empty()) return;
  const std::string text = core::read_text_file(path, "--config");
  const std::vector<std::string> others =
      apply_config_text(table, options, text, path, given_flags(cmd));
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
