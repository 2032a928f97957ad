// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/monte_carlo_scenario.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/core/fields.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

Scenario nonlinear_monte_carlo_scenario(Scenario base, std::string_view controller,
                                        std::string_view grade, bool& per_sample_grade) {
  return nonlinear_monte_carlo_scenario(std::move(base), parse_controller_spec(controller), grade,
                                        per_sample_grade);
}

Scenario nonlinear_monte_carlo_scenario(Scenario base, ControllerSpec controller,
                                        std::string_view grade, bool& per_sample_grade) {
  Scenario s = std::move(base);
  s.controller = std::move(controller);
  constexpr std::string_view kPerSample = "random:per-sample";
  per_sample_grade = grade.starts_with(kPerSample) && grade.size() == kPerSample.size();
  if (per_sample_grade) {
    s.grade.kind = GradeSpec::Kind::kNone;  // replaced sample by sample
  } else if (const std::optional<double> deg = finite_number(grade)) {
    if (!(std::abs(*deg) < 90.0)) {
      throw core::OptionError(
          "grade", std::string(grade) + ": a grade must lie strictly between -90 and 90 degrees");
    }
    s.grade.kind = GradeSpec::Kind::kConstant;
    s.grade.degrees = *deg;
  } else {
    s.grade = parse_grade(grade);
  }
  return s;
}

}  // namespace hevctl::study
