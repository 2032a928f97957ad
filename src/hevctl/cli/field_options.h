// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An options struct's field table (core/fields.h) as a command's flags: one `--KEY VALUE` per
// field, parsed by the field itself into the struct, its default shown in --help.

#include <algorithm>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/core/fields.h"

namespace hevctl::cli {

/// Registers `--KEY` for every field of `table` on `cmd`, writing into `target` as the command
/// line is parsed (a bad value throws the field's core::OptionError: exit 2, one line naming
/// the flag); `target`'s values at registration are the defaults --help shows. `skip` names
/// flags ("--grade") the command registers itself.
template <typename Options>
void add_field_options(CLI::App& cmd, const core::FieldTable<Options>& table, Options& target,
                       const std::vector<std::string>& skip = {}) {
  for (const core::Field<Options>& field : table.fields()) {
    const std::string flag = "--" + std::string(field.key);
    if (std::find(skip.begin(), skip.end(), flag) != skip.end()) continue;
    CLI::Option* option = cmd.add_option_function<std::string>(
        flag, [&field, &target](const std::string& text) { field.parse(target, text); },
        std::string(field.help));
    option->default_str(field.print(target));
    if (field.type == core::FieldType::kNumber) option->type_name("NUMBER");
  }
}

}  // namespace hevctl::cli
