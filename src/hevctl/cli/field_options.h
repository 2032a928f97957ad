// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An options struct's field table (core/fields.h) as a command's flags: one `--KEY VALUE` per
// field, parsed by the field itself into the struct, its default shown in --help; and the
// builders of the fields the commands' tables share beyond core's.

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/discretize.h"

namespace hevctl::cli {

/// A text field kept as it is typed (a system or controller spec, a file name), resolved by the
/// command, which names the flag in its errors; "" is "not given".
template <typename Options>
core::Field<Options> string_field(std::string_view key, std::string Options::*member,
                                  const std::string& values, std::string_view help) {
  return core::text_field<Options>(
      key, values, help, [member](Options& o, std::string_view text) { o.*member = text; },
      [member](const Options& o) { return o.*member; });
}

/// A number field that may be left out (nullopt). Text that is not a finite number, or a number
/// `accept` refuses, is core::OptionError "--KEY 'TEXT': DETAIL", quoting the value as typed (a
/// TOML number as core::format_value writes it).
template <typename Options>
core::Field<Options> optional_number_field(std::string_view key,
                                           std::optional<double> Options::*member,
                                           std::string_view unit, const std::string& values,
                                           std::string_view help, const std::string& detail,
                                           const std::function<bool(double)>& accept = {}) {
  core::Field<Options> f;
  f.key = key;
  f.type = core::FieldType::kNumber;
  f.unit = unit;
  f.values = values;
  f.help = help;
  f.parse = [member, key, detail, accept](Options& o, std::string_view text) {
    const std::optional<double> x = core::parse_double(text);
    if (!x || !std::isfinite(*x) || (accept && !accept(*x))) {
      throw core::OptionError(std::string(key), "'" + core::excerpt(text) + "': " + detail);
    }
    o.*member = *x;
  };
  f.assign = [parse = f.parse](Options& o, double x) { parse(o, core::format_value(x)); };
  f.print = [member](const Options& o) {
    return o.*member ? core::format_value(*(o.*member)) : std::string();
  };
  f.number = [member](const Options& o) { return (o.*member).value_or(std::nan("")); };
  return f;
}

/// --discretization: a c2d method (lti::kC2dMethodNames), nullopt when not given (the
/// command's default, which `help` says). A name that is not one is lti::parse_c2d_method's
/// error, word for word (Python's c2d says the same).
template <typename Options>
core::Field<Options> discretization_field(std::optional<lti::C2dMethod> Options::*member,
                                          std::string_view help) {
  return core::text_field<Options>(
      "discretization", core::joined_names(lti::kC2dMethodNames), help,
      [member](Options& o, std::string_view text) {
        try {
          o.*member = lti::parse_c2d_method(text);
        } catch (const std::invalid_argument& e) {
          throw core::OptionError("discretization", e.what(), core::OptionError::Verbatim{});
        }
      },
      [member](const Options& o) {
        return o.*member ? std::string(lti::to_string(*(o.*member))) : std::string();
      });
}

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
