// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/kharitonov_study.h"

#include <stdexcept>
#include <string_view>
#include <vector>

#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

namespace {

std::vector<double> parse_list(const std::string& text, const char* option) {
  std::vector<double> out;
  std::string_view rest(text);
  if (rest.empty()) throw std::invalid_argument(std::string(option) + ": empty coefficient list");
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::optional<double> x = finite_number(item);
    if (!x) {
      throw std::invalid_argument(std::string(option) + " '" + text + "': '" + std::string(item) +
                                  "' is not a finite number (expected a_n,...,a_0)");
    }
    out.push_back(*x);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return out;
}

robust::IntervalPlant resolve_interval_plant(const std::string& spec) {
  if (spec == "paper:G_interval") return paper_interval_plant();
  const lti::TransferFunction g = resolve_system(spec, "--plant");
  return robust::IntervalPlant(robust::IntervalPolynomial::point(g.num()),
                               robust::IntervalPolynomial::point(g.den()));
}

}  // namespace

KharitonovProblem kharitonov_problem(const KharitonovQuery& o) {
  const int modes = (o.paper_case.empty() ? 0 : 1) + (o.lower.empty() && o.upper.empty() ? 0 : 1) +
                    (o.plant.empty() ? 0 : 1);
  if (modes != 1) {
    throw std::invalid_argument(
        "hevctl kharitonov: give exactly one of --case, --lower/--upper, --plant (got " +
        std::to_string(modes) + ")");
  }
  if (!o.controller.empty() && o.plant.empty()) {
    throw std::invalid_argument("--controller '" + o.controller + "' needs --plant");
  }
  if (o.sweep_points < 2) {
    throw std::invalid_argument("--sweep-points " + std::to_string(o.sweep_points) +
                                ": need at least 2");
  }
  KharitonovProblem p;
  if (!o.paper_case.empty()) {
    const std::string_view spec(o.paper_case);
    if (spec != "paper:1" && spec != "paper:2" && spec != "paper:3") {
      throw std::invalid_argument("--case '" + o.paper_case +
                                  "': expected paper:1, paper:2 or paper:3");
    }
    const int number = spec.back() - '0';
    p.source = o.paper_case;
    p.paper_case = kharitonov_case(number);
    p.equation = p.paper_case->equation;
    p.gain = p.paper_case->gain;
    p.characteristic = p.paper_case->characteristic;
    if (o.max_gain) p.plant = paper_interval_plant();
    return p;
  }
  if (!o.lower.empty() || !o.upper.empty()) {
    if (o.lower.empty() || o.upper.empty()) {
      throw std::invalid_argument(std::string("--lower and --upper go together (missing ") +
                                  (o.lower.empty() ? "--lower" : "--upper") + ")");
    }
    if (o.max_gain) {
      throw std::invalid_argument("--max-gain needs an interval plant: --plant or --case");
    }
    p.source = "intervals";
    p.characteristic =
        robust::IntervalPolynomial(parse_list(o.lower, "--lower"), parse_list(o.upper, "--upper"));
    return p;
  }
  p.source = "plant";
  if (o.plant == "paper:G_interval") p.plant_equation = "61";
  p.plant = resolve_interval_plant(o.plant);
  const std::string cspec = o.controller.empty() ? "gain:1" : o.controller;
  p.controller =
      controller_transfer_function(parse_controller_spec(cspec, "--controller"), "--controller");
  if (p.controller->num().degree() <= 0 && p.controller->den().degree() == 0) {
    p.gain = p.controller->num().is_zero()
                 ? 0.0
                 : p.controller->num().leading() / p.controller->den().leading();
    p.characteristic = robust::closed_loop_interval(*p.plant, *p.gain);
  } else if (o.max_gain) {
    throw std::invalid_argument("--max-gain: the controller '" + cspec +
                                "' is dynamic; the robust gain search is for C = K (give "
                                "gain:K or no --controller)");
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
