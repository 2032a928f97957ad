// SPDX-License-Identifier: GPL-3.0-or-later
// An options struct's field table (core/fields.h) read from and written to TOML: the reader of
// `--config FILE`, and the writer that carries a scenario to a campaign's merge.
#pragma once

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"

namespace hevctl::study {

/// Applies a TOML document to `options` through `table`: each key ('-' or '_') of the table is
/// set from its value (a number for a number field, a string for the others), except the keys
/// in `given` (canonical, set on the command line, which wins). The document's other keys are
/// returned for the caller (a command's own keys; unknown ones are the caller's error). Throws
/// std::invalid_argument naming `--config SOURCE` for unparsable TOML (with line and column),
/// a value of the wrong type (naming the key as spelled), and a key given twice in two
/// spellings ('t-final' and 't_final'); a bad value is the field's OptionError.
template <typename Options>
std::vector<std::string> apply_toml(const core::FieldTable<Options>& table, Options& options,
                                    std::string_view toml_text, std::string_view source,
                                    const std::set<std::string>& given = {}) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "--config " << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
  const std::string where = "--config " + std::string(source);
  std::vector<std::string> others;
  std::map<std::string, std::string> spelled;  // each key as the document spells it
  for (const auto& entry : doc) {
    const std::string raw(entry.first.str());
    const std::string key = core::canonical_key(raw);
    if (const auto [at, inserted] = spelled.emplace(key, raw); !inserted) {
      throw std::invalid_argument(where + ": '" + core::excerpt(at->second) + "' and '" +
                                  core::excerpt(raw) + "' are the same key; give it once");
    }
    const core::Field<Options>* field = table.find(key);
    if (field == nullptr) {
      others.push_back(key);
      continue;
    }
    if (given.contains(key)) continue;
    const toml::node& node = entry.second;
    if (field->type == core::FieldType::kNumber) {
      const std::optional<double> x = node.value<double>();
      if (!node.is_number() || !x) {
        throw std::invalid_argument(where + ": '" + core::excerpt(raw) + "' must be a number");
      }
      field->assign(options, *x);
    } else {
      const std::optional<std::string> text = node.value<std::string>();
      if (!node.is_string() || !text) {
        throw std::invalid_argument(where + ": '" + core::excerpt(raw) + "' must be a string");
      }
      field->parse(options, *text);
    }
  }
  return others;
}

/// `options` as a TOML document of every field of `table` (numbers as TOML numbers, in the
/// shortest form that reads back exactly; the rest as strings): apply_toml reads it back to the
/// same values.
template <typename Options>
std::string to_toml(const core::FieldTable<Options>& table, const Options& options) {
  toml::table t;
  for (const core::Field<Options>& f : table.fields()) {
    if (f.type == core::FieldType::kNumber) {
      t.insert(f.key, f.number(options));
    } else {
      t.insert(f.key, f.print(options));
    }
  }
  std::ostringstream os;
  os << t;
  return os.str();
}

}  // namespace hevctl::study
