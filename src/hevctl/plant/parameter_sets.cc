// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/parameter_sets.h"

#include <charconv>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <toml++/toml.h>

#include "hevctl/core/limits.h"

namespace hevctl::plant {

Parameters sample_parameters(std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  Parameters p = nominal_parameters();
  const std::vector<Parameter> table = parameter_table();
  for (const std::string& name : parameter_names()) {
    const std::uint64_t bits = gen() >> 11;  // top 53 bits
    const double u = (static_cast<double>(bits) + 0.5) / 9007199254740992.0;
    for (const Parameter& row : table) {
      if (row.symbol != name || row.derived || !row.interval) continue;
      set(p, name, row.interval->lo + u * row.interval->width());
    }
  }
  validate(p);
  return p;
}

Parameters parameters_from_toml(std::string_view text, std::string_view source) {
  const std::string where(source);
  toml::table doc;
  try {
    doc = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << where << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw std::invalid_argument(msg.str());
  }
  const toml::table* values = &doc;
  if (const toml::node* node = doc.get("parameters")) {
    values = node->as_table();
    if (values == nullptr) throw std::invalid_argument(where + ": 'parameters' must be a table");
  }
  Parameters p = nominal_parameters();
  for (const auto& [key, node] : *values) {
    const std::string name(key.str());
    std::optional<double> value = node.value<double>();
    if (!node.is_number() || !value) {
      std::ostringstream msg;
      msg << where << ": parameter '" << name << "' must be a number, got "
          << toml::impl::node_type_friendly_names[static_cast<int>(node.type())];
      throw std::invalid_argument(msg.str());
    }
    try {
      set(p, name, *value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  return p;
}

Parameters read_parameters_toml(const std::filesystem::path& path) {
  return parameters_from_toml(core::read_text_file(path, "parameter file"), path.string());
}

Parameters parameters_from_spec(std::string_view spec) {
  if (spec == "nominal") return nominal_parameters();
  if (spec == "lower") return lower_parameters();
  if (spec == "upper") return upper_parameters();
  if (spec.starts_with("sample:")) {
    const std::string_view digits = spec.substr(7);
    std::uint64_t seed = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), seed);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
      throw std::invalid_argument("--params '" + std::string(spec) +
                                  "': expected sample:SEED with SEED a non-negative integer");
    }
    return sample_parameters(seed);
  }
  if (spec.empty()) throw std::invalid_argument("--params: empty value");
  const std::filesystem::path path{std::string(spec)};
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument("--params '" + std::string(spec) +
                                "': expected nominal, lower, upper, sample:SEED or a TOML file");
  }
  return read_parameters_toml(path);
}

}  // namespace hevctl::plant
