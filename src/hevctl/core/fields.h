// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"
#include "hevctl/core/name_table.h"

namespace hevctl::core {

/// Bad input for one option, naming its key (the TOML key, "sample-period"). `detail` says
/// what is wrong and may refer to other options as `{key}`. The edges spell keys their own
/// way; what() spells them as the command line does (`--sample-period 0: expected ...`, with
/// `{t-final}` as `--t-final`), which is also the text Python's ValueError carries (its keyword
/// arguments are the CLI's option names) and what a `--config` value's error says.
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string key, const std::string& detail)
      : std::invalid_argument(render(key, detail)), key_(std::move(key)) {}
  /// An error about `key` whose message is already whole (a reader's, which names the flag
  /// and the file itself).
  struct Verbatim {};
  OptionError(std::string key, const std::string& message, Verbatim /*tag*/)
      : std::invalid_argument(message), key_(std::move(key)) {}
  /// The key the error is about.
  const std::string& key() const { return key_; }

  /// `detail` with each `{key}` as `--key`, after `--key ` for the key itself.
  static std::string render(std::string_view key, std::string_view detail) {
    std::string out = "--";
    out += key;
    if (!detail.empty() && detail.front() != ':' && detail.front() != '/') out += ' ';
    for (std::size_t i = 0; i < detail.size(); ++i) {
      const std::size_t close = detail[i] == '{' ? detail.find('}', i) : std::string_view::npos;
      if (close != std::string_view::npos && close > i + 1) {
        out += "--";
        out += detail.substr(i + 1, close - i - 1);
        i = close;
      } else {
        out += detail[i];
      }
    }
    return out;
  }

 private:
  std::string key_;
};

/// The key as the tables spell it: '_' read as '-' (`t_final` is `t-final`).
inline std::string canonical_key(std::string_view key) {
  std::string k(key);
  std::replace(k.begin(), k.end(), '_', '-');
  return k;
}

/// What a field holds, for the TOML type check and the docs: a number (TOML integer or
/// float), a name from a fixed list, or text (a spec, a file).
enum class FieldType { kNumber, kName, kText };

/// One option of an options struct `Options`: its key, type, unit, accepted values, help, and
/// how to parse, print and check it. One table of these per options type drives the command
/// line's flags, the TOML reader and writer, validation and the docs' option table (Drake's
/// DRAKE_NVP serialize(): each field visited once), so that adding a knob is one entry.
template <typename Options>
struct Field {
  std::string_view key;  ///< "sample-period": the TOML key, and the flag with "--"
  FieldType type = FieldType::kText;
  std::string_view unit;  ///< "s", "rad/s", or empty
  std::string values;     ///< the accepted values in words, for the docs ("(0, 0.1]", "a | b")
  std::string_view help;  ///< one line for --help and the docs
  /// Sets the field from text (a flag's value, a TOML string, a Python str). Throws
  /// OptionError naming the key.
  std::function<void(Options&, std::string_view)> parse;
  /// Sets the field from a number (kNumber only: a TOML number, a Python float).
  std::function<void(Options&, double)> assign;
  /// The value as text that parse() reads back to the same value.
  std::function<std::string(const Options&)> print;
  /// The value as a number (kNumber only), for the TOML writer.
  std::function<double(const Options&)> number;
  /// Checks the value alone (a range); cross-field rules belong to the options' own
  /// validation. Throws OptionError. May be empty.
  std::function<void(const Options&)> check;
};

/// The fields of `Options`, in the order flags and docs list them.
template <typename Options>
class FieldTable {
 public:
  explicit FieldTable(std::vector<Field<Options>> fields) : fields_(std::move(fields)) {
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (fields_[i].key == fields_[j].key) {
          throw std::logic_error("FieldTable: key '" + std::string(fields_[i].key) + "' twice");
        }
      }
    }
  }

  const std::vector<Field<Options>>& fields() const { return fields_; }

  /// The field of `key` ('-' or '_'), or null.
  const Field<Options>* find(std::string_view key) const {
    const std::string k = canonical_key(key);
    for (const Field<Options>& f : fields_) {
      if (f.key == k) return &f;
    }
    return nullptr;
  }
  /// The field of `key`; throws std::invalid_argument "unknown option 'key'" when none.
  const Field<Options>& at(std::string_view key) const {
    const Field<Options>* f = find(key);
    if (f == nullptr) {
      throw std::invalid_argument("unknown option '" + excerpt(key) + "'");
    }
    return *f;
  }

  void set_text(Options& o, std::string_view key, std::string_view text) const {
    at(key).parse(o, text);
  }
  void set_number(Options& o, std::string_view key, double x) const {
    const Field<Options>& f = at(key);
    if (!f.assign) throw OptionError(std::string(f.key), "must be a string");
    f.assign(o, x);
  }

  /// Every field's own check, in table order.
  void check(const Options& o) const {
    for (const Field<Options>& f : fields_) {
      if (f.check) f.check(o);
    }
  }

  /// The option table of the docs: one row per field (flag, type, unit, values, default,
  /// help), the defaults being those of `defaults`.
  std::string markdown(const Options& defaults = Options{}) const {
    std::string md = "| option | type | unit | values | default | meaning |\n";
    md += "|---|---|---|---|---|---|\n";
    for (const Field<Options>& f : fields_) {
      const char* type = f.type == FieldType::kNumber ? "number"
                         : f.type == FieldType::kName ? "name"
                                                      : "text";
      std::string shown = f.print(defaults);
      if (shown.empty()) shown = "(none)";
      md += "| `--" + std::string(f.key) + "` | " + type + " | " + std::string(f.unit) + " | " +
            escaped(f.values) + " | `" + shown + "` | " + escaped(f.help) + " |\n";
    }
    return md;
  }

 private:
  static std::string escaped(std::string_view text) {
    std::string s;
    for (char c : text) {
      if (c == '|') s += '\\';
      s += c;
    }
    return s;
  }

  std::vector<Field<Options>> fields_;
};

/// The value named `text` in `table`, or nullopt (the parsers' lookup: no string compares).
template <typename Enum, std::size_t n>
constexpr std::optional<Enum> lookup_name(const NameTable<Enum, n>& table, std::string_view text) {
  for (const auto& [value, name] : table) {
    if (name == text) return value;
  }
  return std::nullopt;
}

// --- field builders -----------------------------------------------------------------------

/// `text`, whole, as a number (std::from_chars: "1e-3", "nan", "inf"), or nullopt.
inline std::optional<double> parse_double(std::string_view text) {
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return x;
}

/// A number field. `check(x)` returns the error detail ("expected 0 < h <= 0.1 s") for a
/// value out of range, or an empty string; `values` says the range for the docs. Text is
/// read as a number (nan and inf are numbers here, for the range check to name).
template <typename Options>
Field<Options> number_field(std::string_view key, double Options::*member, std::string_view unit,
                            const std::string& values, std::string_view help,
                            std::function<std::string(double)> check = {}) {
  Field<Options> f;
  f.key = key;
  f.type = FieldType::kNumber;
  f.unit = unit;
  f.values = values;
  f.help = help;
  f.assign = [member](Options& o, double x) { o.*member = x; };
  f.parse = [member, key](Options& o, std::string_view text) {
    const std::optional<double> x = parse_double(text);
    if (!x) {
      throw OptionError(std::string(key), "'" + excerpt(text) + "' is not a number");
    }
    o.*member = *x;
  };
  f.print = [member](const Options& o) { return format_value(o.*member); };
  f.number = [member](const Options& o) { return o.*member; };
  if (check) {
    f.check = [member, key, check = std::move(check)](const Options& o) {
      const std::string detail = check(o.*member);
      if (!detail.empty()) {
        throw OptionError(std::string(key), format_value(o.*member) + ": " + detail);
      }
    };
  }
  return f;
}

/// A field of a name table's enum. With `auto_name` non-empty the member is a
/// std::optional<Enum> (nullopt: auto). `expected` is the error's list of accepted names
/// ("expected sampled or continuous").
template <typename Options, typename Enum, std::size_t n>
Field<Options> name_field(std::string_view key, Enum Options::*member,
                          const NameTable<Enum, n>& table, std::string_view help,
                          std::string expected = {}) {
  if (expected.empty()) expected = "expected " + joined_names(table);
  Field<Options> f;
  f.key = key;
  f.type = FieldType::kName;
  f.values = joined_names(table);
  f.help = help;
  f.parse = [member, &table, key, expected](Options& o, std::string_view text) {
    const std::optional<Enum> value = lookup_name(table, text);
    if (!value) throw OptionError(std::string(key), "'" + excerpt(text) + "': " + expected);
    o.*member = *value;
  };
  f.print = [member, &table](const Options& o) { return std::string(name_of(table, o.*member)); };
  return f;
}

template <typename Options, typename Enum, std::size_t n>
Field<Options> optional_name_field(std::string_view key, std::optional<Enum> Options::*member,
                                   const NameTable<Enum, n>& table, std::string_view auto_name,
                                   std::string_view help, std::string expected = {}) {
  if (expected.empty()) {
    expected = "expected " + std::string(auto_name) + ", " + joined_names(table);
  }
  Field<Options> f;
  f.key = key;
  f.type = FieldType::kName;
  f.values = std::string(auto_name) + ", " + joined_names(table);
  f.help = help;
  f.parse = [member, &table, key, auto_name, expected](Options& o, std::string_view text) {
    if (text == auto_name) {
      o.*member = std::nullopt;
      return;
    }
    const std::optional<Enum> value = lookup_name(table, text);
    if (!value) throw OptionError(std::string(key), "'" + excerpt(text) + "': " + expected);
    o.*member = value;
  };
  f.print = [member, &table, auto_name](const Options& o) {
    const std::optional<Enum>& v = o.*member;
    return v ? std::string(name_of(table, *v)) : std::string(auto_name);
  };
  return f;
}

/// A text field of any type: `parse` sets it from text (throwing OptionError or
/// std::invalid_argument with the key in its message), `print` gives it back as text.
template <typename Options>
Field<Options> text_field(std::string_view key, const std::string& values, std::string_view help,
                          std::function<void(Options&, std::string_view)> parse,
                          std::function<std::string(const Options&)> print) {
  Field<Options> f;
  f.key = key;
  f.type = FieldType::kText;
  f.values = values;
  f.help = help;
  f.parse = std::move(parse);
  f.print = std::move(print);
  return f;
}

}  // namespace hevctl::core
