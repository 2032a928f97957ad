// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/kharitonov_study.h"

#include <stdexcept>
#include <string_view>
#include <vector>

#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"
#include "hevctl/core/name_table.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

namespace {

// The spellings of --case.
constexpr core::NameTable<int, 3> kPaperCases = {{{1, "paper:1"}, {2, "paper:2"}, {3, "paper:3"}}};
// The interval plant of eq (61) among --plant's spellings.
enum class NamedPlant { kPaperInterval };
constexpr core::NameTable<NamedPlant, 1> kNamedPlants = {
    {{NamedPlant::kPaperInterval, "paper:G_interval"}}};

}  // namespace

int parse_kharitonov_case(std::string_view text) {
  if (const std::optional<int> n = core::lookup_name(kPaperCases, text)) return *n;
  throw core::OptionError("case",
                          "'" + core::excerpt(text) + "': expected paper:1, paper:2 or paper:3");
}

std::vector<double> parse_coefficients(std::string_view text, std::string_view key) {
  std::vector<double> out;
  std::string_view rest(text);
  if (rest.empty()) throw core::OptionError(std::string(key), ": empty coefficient list");
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::optional<double> x = finite_number(item);
    if (!x) {
      throw core::OptionError(std::string(key), "'" + core::excerpt(text) + "': '" +
                                                    core::excerpt(item) +
                                                    "' is not a finite number (expected "
                                                    "a_n,...,a_0)");
    }
    out.push_back(*x);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return out;
}

KharitonovPlant parse_kharitonov_plant(std::string_view text) {
  if (core::lookup_name(kNamedPlants, text)) return {paper_interval_plant(), true};
  const lti::TransferFunction g = resolve_system_option(text, "plant");
  return {robust::IntervalPlant(robust::IntervalPolynomial::point(g.num()),
                                robust::IntervalPolynomial::point(g.den())),
          false};
}

KharitonovProblem kharitonov_problem(const KharitonovQuery& o) {
  const bool bounds = o.lower || o.upper;
  const int modes = (o.paper_case ? 1 : 0) + (bounds ? 1 : 0) + (o.plant ? 1 : 0);
  if (modes != 1) {
    throw std::invalid_argument(
        "hevctl kharitonov: give exactly one of --case, --lower/--upper, --plant (got " +
        std::to_string(modes) + ")");
  }
  if (o.controller && !o.plant) {
    throw core::OptionError("controller",
                            "'" + core::excerpt(o.controller->text) + "' needs {plant}");
  }
  if (o.sweep_points < 2) {
    throw core::OptionError("sweep-points", std::to_string(o.sweep_points) + ": need at least 2");
  }
  KharitonovProblem p;
  if (o.paper_case) {
    if (!core::is_valid(kPaperCases, *o.paper_case)) {
      throw core::OptionError("case", std::to_string(*o.paper_case) + ": expected 1, 2 or 3");
    }
    p.source = std::string(core::name_of(kPaperCases, *o.paper_case));
    p.paper_case = kharitonov_case(*o.paper_case);
    p.equation = p.paper_case->equation;
    p.gain = p.paper_case->gain;
    p.characteristic = p.paper_case->characteristic;
    if (o.max_gain) p.plant = paper_interval_plant();
    return p;
  }
  if (bounds) {
    if (!o.lower || !o.upper) {
      throw core::OptionError(o.lower ? "upper" : "lower",
                              "is missing: {lower} and {upper} go together");
    }
    if (o.max_gain) {
      throw core::OptionError("max-gain", "needs an interval plant: {plant} or {case}");
    }
    p.source = "intervals";
    p.characteristic = robust::IntervalPolynomial(*o.lower, *o.upper);
    return p;
  }
  p.source = "plant";
  if (o.plant->paper_interval) p.plant_equation = "61";
  p.plant = o.plant->plant;
  const ControllerSpec cspec = o.controller ? *o.controller : parse_controller_spec("gain:1");
  p.controller = controller_transfer_function(cspec, core::OptionError::render("controller", ""));
  if (p.controller->num().degree() <= 0 && p.controller->den().degree() == 0) {
    p.gain = p.controller->num().is_zero()
                 ? 0.0
                 : p.controller->num().leading() / p.controller->den().leading();
    p.characteristic = robust::closed_loop_interval(*p.plant, *p.gain);
  } else if (o.max_gain) {
    throw core::OptionError("max-gain", ": the controller '" + core::excerpt(cspec.text) +
                                            "' is dynamic; the robust gain search is for C = K "
                                            "(give gain:K or no {controller})");
  }
  return p;
}

KharitonovStudy kharitonov_study(const KharitonovQuery& query) {
  KharitonovStudy st;
  st.problem = kharitonov_problem(query);
  st.max_gain_requested = query.max_gain;
  const KharitonovProblem& p = st.problem;
  if (p.characteristic) {
    const robust::IntervalPolynomial& c = *p.characteristic;
    st.analysis = robust::kharitonov_analysis(c);
    st.robustly_stable = st.analysis->robustly_stable;
    for (int k = 0; k < 4; ++k) {
      if (!st.analysis->hurwitz[static_cast<std::size_t>(k)]) {
        st.failing += (st.failing.empty() ? "" : ", ") + std::string(robust::kharitonov_name(k));
      }
    }
    if (c.degree() == 5) {
      st.lambda_printed = robust::fifth_order_lambda_margin(c, robust::LambdaFormula::kPrinted);
      st.lambda_corrected = robust::fifth_order_lambda_margin(c, robust::LambdaFormula::kCorrected);
    }
  }
  if (p.plant && !p.characteristic) {
    st.generalized = robust::generalized_kharitonov(*p.plant, p.controller->num(),
                                                    p.controller->den(), query.sweep_points);
    const robust::GeneralizedKharitonovAnalysis& g = *st.generalized;
    st.robustly_stable = g.robustly_stable;
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t k = 0; k < 4; ++k) {
        if (!g.vertex_hurwitz[i][k]) {
          st.failing += (st.failing.empty() ? "" : ", ") + std::string("D") +
                        std::string(robust::kharitonov_name(static_cast<int>(i))) + "_N" +
                        std::string(robust::kharitonov_name(static_cast<int>(k)));
        }
      }
    }
    if (!g.robustly_stable && st.failing.empty()) st.failing = "a Kharitonov segment";
  }
  if (query.max_gain) st.max_gain = robust::max_robust_gain(*p.plant);
  return st;
}

}  // namespace hevctl::study
