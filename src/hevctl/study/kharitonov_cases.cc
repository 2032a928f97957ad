// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/kharitonov_cases.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/core/format.h"
#include "hevctl/plant/paper_data.h"

namespace hevctl::study {

namespace {

robust::IntervalPolynomial interval_from_rows(const std::vector<std::vector<double>>& rows,
                                              const std::string& key) {
  std::vector<double> lo;
  std::vector<double> hi;
  for (const auto& r : rows) {
    if (r.size() != 2) {
      throw std::invalid_argument("paper data " + key + ": expected [lo, hi] pairs");
    }
    lo.push_back(r[0]);
    hi.push_back(r[1]);
  }
  return robust::IntervalPolynomial(std::move(lo), std::move(hi));
}

PaperLambda paper_lambda(const std::string& prefix) {
  PaperLambda p;
  for (const LambdaField<PaperLambda>& f : lambda_fields<PaperLambda>()) {
    const std::string key = f.value == &PaperLambda::margin ? "stability_margin" : f.key;
    p.*f.value = plant::paper_value(prefix + key);
  }
  return p;
}

}  // namespace

robust::IntervalPlant paper_interval_plant() {
  return robust::IntervalPlant(
      interval_from_rows(plant::paper_rows("interval_plant.num"), "interval_plant.num"),
      interval_from_rows(plant::paper_rows("interval_plant.den"), "interval_plant.den"));
}

KharitonovCase kharitonov_case(int number) {
  if (number < 1 || number > 3) {
    throw std::invalid_argument("Kharitonov case " + std::to_string(number) +
                                ": the paper has cases 1, 2, 3 (Sec. 5.3)");
  }
  const std::string key = "kharitonov.case" + std::to_string(number);
  KharitonovCase c{.number = number,
                   .equation = plant::paper_string(key + ".equation"),
                   .gain = plant::paper_value(key + ".controller_gain"),
                   .characteristic = robust::IntervalPolynomial(
                       plant::paper_array(key + ".char_lo"), plant::paper_array(key + ".char_hi")),
                   .kharitonov = {},
                   .printed = {},
                   .corrected = {},
                   .paper_robustly_stable = plant::paper_string(key + ".verdict") == "stable",
                   .paper_lambda = std::nullopt,
                   .from_plant = closed_loop_interval(paper_interval_plant(),
                                                      plant::paper_value(key + ".controller_gain")),
                   .from_plant_robustly_stable = false,
                   .constant_term_omits_open_loop = false,
                   .note = {}};
  c.kharitonov = robust::kharitonov_analysis(c.characteristic);
  c.printed = robust::fifth_order_lambda_margin(c.characteristic, robust::LambdaFormula::kPrinted);
  c.corrected =
      robust::fifth_order_lambda_margin(c.characteristic, robust::LambdaFormula::kCorrected);
  if (plant::paper_has(key + ".lambda")) c.paper_lambda = paper_lambda(key + ".lambda.");
  c.from_plant_robustly_stable = robust::kharitonov_analysis(c.from_plant).robustly_stable;

  const robust::IntervalPlant g = paper_interval_plant();
  const double k_lo = c.gain * g.num.lower_coefficient(0);
  const double k_hi = c.gain * g.num.upper_coefficient(0);
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(b); };
  c.constant_term_omits_open_loop = close(c.characteristic.lower_coefficient(0), k_lo) &&
                                    close(c.characteristic.upper_coefficient(0), k_hi);
  if (plant::paper_has(key + ".note")) c.note = plant::paper_string(key + ".note");
  if (c.constant_term_omits_open_loop) {
    if (!c.note.empty()) c.note += " ";
    c.note +=
        "Reproduced as printed. Numerically immaterial here: adding [" +
        core::format_number(g.den.lower_coefficient(0)) + ", " +
        core::format_number(g.den.upper_coefficient(0)) +
        "] changes the constant by less than its printed digits, and the verdict from eq (61) is "
        "the same (" +
        (c.from_plant_robustly_stable ? "robustly stable" : "not robustly stable") + ").";
  }
  return c;
}

std::vector<KharitonovCase> kharitonov_cases() {
  return {kharitonov_case(1), kharitonov_case(2), kharitonov_case(3)};
}

IntervalPlantVerdict verdict_on_paper_interval_plant(const lti::TransferFunction& controller) {
  if (!controller.is_proper()) {
    throw std::invalid_argument("the controller " + controller.to_string() + " is improper");
  }
  const robust::GeneralizedKharitonovAnalysis a =
      robust::generalized_kharitonov(paper_interval_plant(), controller.num(), controller.den());
  IntervalPlantVerdict v;
  v.vertices_stable = a.vertices_stable;
  v.robustly_stable = a.robustly_stable;
  v.method =
      "generalized Kharitonov (Chapellat-Bhattacharyya) on eq (61): 16 vertex and 32 segment "
      "polynomials of D_c D + N_c N";
  return v;
}

}  // namespace hevctl::study
