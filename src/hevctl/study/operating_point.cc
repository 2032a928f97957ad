// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/operating_point.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "hevctl/core/fields.h"
#include "hevctl/core/name_table.h"
#include "hevctl/plant/trim.h"
#include "hevctl/study/scenario.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

namespace {

// The spellings of --at: the keyword and the keys of trim:KEY=V,...
enum class AtKeyword { kOrigin };
constexpr core::NameTable<AtKeyword, 1> kAtKeywords = {{{AtKeyword::kOrigin, "origin"}}};
enum class TrimKey { kSpeed, kGrade };
constexpr core::NameTable<TrimKey, 2> kTrimKeys = {
    {{TrimKey::kSpeed, "speed"}, {TrimKey::kGrade, "grade"}}};

}  // namespace

plant::OperatingPoint operating_point_from_spec(const plant::HevModel& model,
                                                std::string_view spec) {
  if (core::lookup_name(kAtKeywords, spec)) return plant::origin_point();
  if (!spec.starts_with("trim:")) {
    throw core::OptionError(
        "at", "'" + core::excerpt(spec) + "': expected origin or trim:speed=V,grade=DEG");
  }
  double speed = NAN;
  double grade_deg = 0.0;
  std::string_view rest = spec.substr(5);
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const auto eq = item.find('=');
    const std::string_view key = item.substr(0, eq);
    const std::string_view text =
        eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1);
    const std::optional<double> parsed = finite_number(text);
    if (eq == std::string_view::npos || !parsed) {
      throw core::OptionError(
          "at", "'" + core::excerpt(spec) + "': '" + std::string(item) + "' is not key=number");
    }
    const double value = *parsed;
    const std::optional<TrimKey> which = core::lookup_name(kTrimKeys, key);
    if (which == TrimKey::kSpeed) {
      speed = value;
    } else if (which == TrimKey::kGrade) {
      grade_deg = value;
    } else {
      throw core::OptionError("at", "'" + core::excerpt(spec) + "': unknown key '" +
                                        std::string(key) + "' (expected speed, grade)");
    }
  }
  if (std::isnan(speed)) {
    throw core::OptionError("at", "'" + core::excerpt(spec) + "': speed=V is required");
  }
  const plant::TrimResult t = plant::trim(model, speed, grade_deg * std::numbers::pi / 180.0);
  if (!t.feasible()) throw NumericalSetupError("no trim point: " + t.message);
  return plant::trim_point(t);
}

}  // namespace hevctl::study
