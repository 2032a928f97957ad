// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/parameters.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/plant/paper_data.h"

namespace hevctl::plant {
namespace {

using core::format_ten_digits;

enum class Range { kPositive, kNonNegative, kFinite };

struct Field {
  const char* name;
  double Parameters::*member;
  Range range;
};

// Table 1 order; the TOML keys under [table1] are these names.
constexpr std::array<Field, 22> kFields = {{
    {"R_a", &Parameters::R_a, Range::kPositive},
    {"L_a", &Parameters::L_a, Range::kPositive},
    {"K_b", &Parameters::K_b, Range::kPositive},
    {"N", &Parameters::N, Range::kPositive},
    {"K_t", &Parameters::K_t, Range::kPositive},
    {"K_sp", &Parameters::K_sp, Range::kPositive},
    {"R_af", &Parameters::R_af, Range::kNonNegative},
    {"theta_0", &Parameters::theta_0, Range::kFinite},
    {"R_p", &Parameters::R_p, Range::kNonNegative},
    {"B_m", &Parameters::B_m, Range::kNonNegative},
    {"B_t", &Parameters::B_t, Range::kNonNegative},
    {"J_m", &Parameters::J_m, Range::kPositive},
    {"J_g", &Parameters::J_g, Range::kPositive},
    {"m", &Parameters::m, Range::kPositive},
    {"alpha", &Parameters::alpha, Range::kNonNegative},
    {"gamma", &Parameters::gamma, Range::kPositive},
    {"F_i", &Parameters::F_i, Range::kFinite},
    {"tau_e", &Parameters::tau_e, Range::kPositive},
    {"b_w", &Parameters::b_w, Range::kNonNegative},
    {"r_tire", &Parameters::r_tire, Range::kPositive},
    {"mu", &Parameters::mu, Range::kNonNegative},
    {"g", &Parameters::g, Range::kPositive},
}};

std::string valid_names() {
  std::string out;
  for (const auto& field : kFields) {
    if (!out.empty()) out += ", ";
    out += field.name;
  }
  return out;
}

const Field& find_field(std::string_view name, const char* caller) {
  for (const auto& field : kFields) {
    if (name == field.name) return field;
  }
  throw std::invalid_argument(std::string(caller) + ": unknown parameter '" + std::string(name) +
                              "'; valid names: " + valid_names());
}

void check_range(const Field& field, double value, const char* caller) {
  const char* requirement = nullptr;
  if (!std::isfinite(value)) {
    requirement = "must be finite";
  } else if (field.range == Range::kPositive && !(value > 0.0)) {
    requirement = "must be > 0";
  } else if (field.range == Range::kNonNegative && !(value >= 0.0)) {
    requirement = "must be >= 0";
  }
  if (requirement != nullptr) {
    throw std::invalid_argument(std::string(caller) + ": parameter " + field.name + " = " +
                                format_ten_digits(value) + " " + requirement);
  }
}

std::string row_key(std::string_view symbol, std::string_view entry) {
  return "table1." + std::string(symbol) + "." + std::string(entry);
}

double column_value(std::string_view symbol, TableColumn column) {
  const char* entry = column == TableColumn::kLower   ? "lo"
                      : column == TableColumn::kUpper ? "hi"
                                                      : "nominal";
  if (column != TableColumn::kNominal && !paper_has(row_key(symbol, entry))) entry = "nominal";
  return paper_value(row_key(symbol, entry));
}

Parameters read_column(TableColumn column) {
  Parameters p;
  for (const auto& field : kFields) p.*field.member = column_value(field.name, column);
  validate(p);
  return p;
}

}  // namespace

Interval::Interval(double lo_value, double hi_value) : lo(lo_value), hi(hi_value) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
    throw std::invalid_argument("Interval: need finite lo <= hi, got lo = " +
                                format_ten_digits(lo) + ", hi = " + format_ten_digits(hi));
  }
}

Parameters nominal_parameters() {
  static const Parameters kTable1Nominal = read_column(TableColumn::kNominal);
  return kTable1Nominal;
}

Parameters lower_parameters() {
  static const Parameters kTable1Lower = read_column(TableColumn::kLower);
  return kTable1Lower;
}

Parameters upper_parameters() {
  static const Parameters kTable1Upper = read_column(TableColumn::kUpper);
  return kTable1Upper;
}

Parameters table1_parameters(TableColumn column) {
  switch (column) {
    case TableColumn::kLower:
      return lower_parameters();
    case TableColumn::kUpper:
      return upper_parameters();
    case TableColumn::kNominal:
      break;
  }
  return nominal_parameters();
}

LumpedMechanics derived_lumped_mechanics(const Parameters& p) { return {p.J(), p.B()}; }

LumpedMechanics printed_lumped_mechanics(TableColumn column) {
  return {column_value("J", column), column_value("B", column)};
}

std::vector<Parameter> parameter_table() {
  std::vector<Parameter> rows;
  // The rows of [table1] are in the paper's order in the file.
  for (const auto& symbol : paper_keys("table1")) {
    // Skips [table1]'s own keys and β, which has no number ("Variable").
    if (!paper_has(row_key(symbol, "nominal"))) continue;
    Parameter row;
    row.symbol = paper_string(row_key(symbol, "symbol"));
    row.description = paper_string(row_key(symbol, "description"));
    row.unit = paper_string(row_key(symbol, "unit"));
    row.nominal = paper_value(row_key(symbol, "nominal"));
    if (paper_has(row_key(symbol, "lo"))) {
      row.interval =
          Interval(paper_value(row_key(symbol, "lo")), paper_value(row_key(symbol, "hi")));
    }
    row.derived = paper_has(row_key(symbol, "derived"));
    rows.push_back(std::move(row));
  }
  return rows;
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> out;
    out.reserve(kFields.size());
    for (const auto& field : kFields) out.emplace_back(field.name);
    return out;
  }();
  return kNames;
}

void validate(const Parameters& p) {
  for (const auto& field : kFields) check_range(field, p.*field.member, "validate");
}

void set(Parameters& p, std::string_view name, double value) {
  const Field& field = find_field(name, "set");
  check_range(field, value, "set");
  p.*field.member = value;
}

double get(const Parameters& p, std::string_view name) { return p.*find_field(name, "get").member; }

}  // namespace hevctl::plant
