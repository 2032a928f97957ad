// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl kharitonov`: interval-polynomial robust stability (Kharitonov, eq 58), the paper's
// fifth-order λ-margin (eqs 59-60, printed and corrected), the largest robust proportional gain,
// and the 16-plant / 32-segment generalized Kharitonov test for a dynamic controller.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/json_util.h"
#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/interval_polynomial.h"
#include "hevctl/robust/lambda_margin.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

using nlohmann::json;

struct KharitonovOptions {
  std::string paper_case;
  std::string lower;
  std::string upper;
  std::string plant;
  std::string controller;
  bool max_gain = false;
  int sweep_points = 101;
  bool json = false;
};

std::string fmt(double x) {
  if (std::isnan(x)) return "undefined";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::vector<double> parse_list(const std::string& text, const char* option) {
  std::vector<double> out;
  std::string_view rest(text);
  if (rest.empty()) throw std::invalid_argument(std::string(option) + ": empty coefficient list");
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::optional<double> x = study::finite_number(item);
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

// What the command analyses.
struct Problem {
  std::string source;    // "paper:2", "intervals", "plant"
  std::string equation;  // of the characteristic polynomial, when the paper has one
  std::string plant_equation;
  std::optional<study::KharitonovCase> paper_case;
  std::optional<robust::IntervalPlant> plant;
  std::optional<lti::TransferFunction> controller;
  std::optional<double> gain;  // proportional controller
  std::optional<robust::IntervalPolynomial> characteristic;
};

robust::IntervalPlant resolve_interval_plant(const std::string& spec) {
  if (spec == "paper:G_interval") return study::paper_interval_plant();
  const lti::TransferFunction g = study::resolve_system(spec, "--plant");
  return robust::IntervalPlant(robust::IntervalPolynomial::point(g.num()),
                               robust::IntervalPolynomial::point(g.den()));
}

Problem build_problem(const KharitonovOptions& o) {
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
  Problem p;
  if (!o.paper_case.empty()) {
    const std::string_view spec(o.paper_case);
    if (spec != "paper:1" && spec != "paper:2" && spec != "paper:3") {
      throw std::invalid_argument("--case '" + o.paper_case +
                                  "': expected paper:1, paper:2 or paper:3");
    }
    const int number = spec.back() - '0';
    p.source = o.paper_case;
    p.paper_case = study::kharitonov_case(number);
    p.equation = p.paper_case->equation;
    p.gain = p.paper_case->gain;
    p.characteristic = p.paper_case->characteristic;
    if (o.max_gain) p.plant = study::paper_interval_plant();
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
  p.controller = study::controller_transfer_function(
      study::parse_controller_spec(cspec, "--controller"), "--controller");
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

json lambda_json(const robust::LambdaMargin& m) {
  return {{"r1", number(m.r1)},
          {"r2", number(m.r2)},
          {"r3", number(m.r3)},
          {"r4", number(m.r4)},
          {"q1", number(m.q1)},
          {"q2", number(m.q2)},
          {"q3", number(m.q3)},
          {"q4", number(m.q4)},
          {"lambda1", number(m.lambda1)},
          {"lambda2", number(m.lambda2)},
          {"lambda3", number(m.lambda3)},
          {"margin", number(m.margin)},
          {"condition_holds", m.condition_holds()},
          {"status", std::string(robust::to_string(m.status))}};
}

json paper_lambda_json(const study::PaperLambda& m) {
  return {{"r1", m.r1},           {"r2", m.r2},           {"r3", m.r3},
          {"r4", m.r4},           {"q1", m.q1},           {"q2", m.q2},
          {"q3", m.q3},           {"q4", m.q4},           {"lambda1", m.lambda1},
          {"lambda2", m.lambda2}, {"lambda3", m.lambda3}, {"margin", m.margin}};
}

std::string status_name(robust::MaxRobustGain::Status s) {
  switch (s) {
    case robust::MaxRobustGain::Status::kOk:
      return "ok";
    case robust::MaxRobustGain::Status::kUnstableAtZero:
      return "unstable-at-zero";
    case robust::MaxRobustGain::Status::kUnbounded:
      return "unbounded";
  }
  return "unknown";
}

std::string segment_name(const robust::GeneralizedKharitonovAnalysis::Segment& s) {
  const std::string seg = std::string(robust::kharitonov_name(s.from)) + "-" +
                          std::string(robust::kharitonov_name(s.to));
  const std::string vtx(robust::kharitonov_name(s.vertex));
  return s.of_denominator ? "D[" + seg + "] N[" + vtx + "]" : "D[" + vtx + "] N[" + seg + "]";
}

std::string vertex_name(std::size_t i, std::size_t j) {
  return "D" + std::string(robust::kharitonov_name(static_cast<int>(i))) + "_N" +
         std::string(robust::kharitonov_name(static_cast<int>(j)));
}

constexpr const char* kLambdaNote =
    "lambda: eqs (59)-(60), squared frequencies in rad^2/s^2. printed = the formulas as printed "
    "(lambda_r3,4 divided by 2 alpha_4; the paper's numbers follow it); corrected = lambda_r3,4 "
    "divided by 2 beta_4, the zeros of E_max = beta_0 - alpha_2 w^2 + beta_4 w^4, equivalent to "
    "Kharitonov's theorem for positive intervals. null = not real (negative discriminant).";

int run_kharitonov(const KharitonovOptions& o) {
  const Problem p = build_problem(o);
  json j;
  j["source"] = p.source;
  if (!p.equation.empty()) j["equation"] = p.equation;
  if (!p.plant_equation.empty()) j["plant_equation"] = p.plant_equation;
  if (p.gain) j["gain"] = number(*p.gain);
  if (p.controller) {
    j["controller"] = {{"num", p.controller->num().coefficients()},
                       {"den", p.controller->den().coefficients()}};
  }
  bool robust_verdict = false;
  std::ostringstream text;
  std::string failing;

  if (p.characteristic) {
    const robust::IntervalPolynomial& c = *p.characteristic;
    const robust::KharitonovAnalysis a = robust::kharitonov_analysis(c);
    robust_verdict = a.robustly_stable;
    j["interval"] = {{"lower", number_list(c.lower())}, {"upper", number_list(c.upper())}};
    json polys;
    json hurwitz;
    text << (p.plant ? "closed-loop interval polynomial D + K N"
                     : "characteristic interval polynomial");
    if (!p.equation.empty()) text << " (eq " << p.equation << ")";
    if (!p.plant_equation.empty()) text << " of the plant of eq (" << p.plant_equation << ")";
    if (p.gain) text << ", C = " << fmt(*p.gain);
    text << "\n";
    for (int power = c.degree(); power >= 0; --power) {
      text << "  s^" << power << "  [" << fmt(c.lower_coefficient(power)) << ", "
           << fmt(c.upper_coefficient(power)) << "]\n";
    }
    text << "Kharitonov polynomials (eq 58)\n";
    for (int k = 0; k < 4; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const std::string name(robust::kharitonov_name(k));
      polys[name] = number_list(a.polynomials[ks].coefficients());
      hurwitz[name] = a.hurwitz[ks];
      text << "  " << name << " = " << a.polynomials[ks].to_string() << "   "
           << (a.hurwitz[ks] ? "Hurwitz" : "NOT Hurwitz") << "\n";
      if (!a.hurwitz[ks]) failing += (failing.empty() ? "" : ", ") + name;
    }
    j["polynomials"] = polys;
    j["hurwitz"] = hurwitz;
    j["robustly_stable"] = a.robustly_stable;
    j["method"] = "Kharitonov's theorem (eq 58) with exact Routh tests of p1..p4";
    text << "robustly stable    " << (a.robustly_stable ? "yes" : "NO") << "\n";
    if (c.degree() == 5) {
      const robust::LambdaMargin pr =
          robust::fifth_order_lambda_margin(c, robust::LambdaFormula::kPrinted);
      const robust::LambdaMargin co =
          robust::fifth_order_lambda_margin(c, robust::LambdaFormula::kCorrected);
      j["lambda"] = {{"printed", lambda_json(pr)}, {"corrected", lambda_json(co)}};
      j["lambda_conventions"] = kLambdaNote;
      const study::PaperLambda* paper =
          p.paper_case && p.paper_case->paper_lambda ? &*p.paper_case->paper_lambda : nullptr;
      text << "fifth-order condition (59), margin (60)   printed      corrected"
           << (paper ? "    paper" : "") << "\n";
      auto row = [&](const char* name, double x, double y, double z) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "  %-10s %22s %14s", name, fmt(x).c_str(), fmt(y).c_str());
        text << buf;
        if (paper) text << "   " << fmt(z);
        text << "\n";
      };
      const study::PaperLambda none{};
      const study::PaperLambda& pp = paper ? *paper : none;
      row("lambda_r1", pr.r1, co.r1, pp.r1);
      row("lambda_r2", pr.r2, co.r2, pp.r2);
      row("lambda_r3", pr.r3, co.r3, pp.r3);
      row("lambda_r4", pr.r4, co.r4, pp.r4);
      row("lambda_q1", pr.q1, co.q1, pp.q1);
      row("lambda_q2", pr.q2, co.q2, pp.q2);
      row("lambda_q3", pr.q3, co.q3, pp.q3);
      row("lambda_q4", pr.q4, co.q4, pp.q4);
      row("lambda_1", pr.lambda1, co.lambda1, pp.lambda1);
      row("lambda_2", pr.lambda2, co.lambda2, pp.lambda2);
      row("lambda_3", pr.lambda3, co.lambda3, pp.lambda3);
      row("margin", pr.margin, co.margin, pp.margin);
      text << "  condition  " << robust::to_string(pr.status) << " (printed), "
           << robust::to_string(co.status) << " (corrected)\n";
    }
  }

  if (p.paper_case) {
    const study::KharitonovCase& k = *p.paper_case;
    json paper = {{"robustly_stable", k.paper_robustly_stable}};
    if (k.paper_lambda) paper["lambda"] = paper_lambda_json(*k.paper_lambda);
    j["paper"] = paper;
    j["from_plant"] = {{"interval",
                        {{"lower", number_list(k.from_plant.lower())},
                         {"upper", number_list(k.from_plant.upper())}}},
                       {"robustly_stable", k.from_plant_robustly_stable},
                       {"constant_term_omits_open_loop", k.constant_term_omits_open_loop}};
    if (!k.note.empty()) {
      j["note"] = k.note;
      text << "note               " << k.note << "\n";
    }
    text << "paper's verdict    " << (k.paper_robustly_stable ? "stable" : "unstable") << "\n";
  }

  if (p.plant && !p.characteristic) {
    const robust::GeneralizedKharitonovAnalysis g = robust::generalized_kharitonov(
        *p.plant, p.controller->num(), p.controller->den(), o.sweep_points);
    robust_verdict = g.robustly_stable;
    json polys;
    json hurwitz;
    text << "closed loop D_c D + N_c N with C(s) = " << p.controller->to_string() << " (degree "
         << g.vertices[0][0].degree() << ")\n16 Kharitonov vertex plants\n";
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t k = 0; k < 4; ++k) {
        const std::string name = vertex_name(i, k);
        polys[name] = number_list(g.vertices[i][k].coefficients());
        hurwitz[name] = g.vertex_hurwitz[i][k];
        if (!g.vertex_hurwitz[i][k]) failing += (failing.empty() ? "" : ", ") + name;
      }
    }
    json segs = json::array();
    int bad_segments = 0;
    for (const auto& s : g.segments) {
      segs.push_back(
          {{"name", segment_name(s)}, {"hurwitz", s.hurwitz}, {"sweep_hurwitz", s.sweep_hurwitz}});
      bad_segments += s.hurwitz ? 0 : 1;
    }
    j["polynomials"] = polys;
    j["hurwitz"] = hurwitz;
    j["vertices_stable"] = g.vertices_stable;
    j["segments"] = segs;
    j["segments_stable"] = g.segments_stable;
    j["sweep_points"] = g.sweep_points;
    j["sweep_agrees"] = g.sweep_agrees;
    j["robustly_stable"] = g.robustly_stable;
    j["method"] =
        "generalized Kharitonov theorem (Chapellat & Bhattacharyya, IEEE TAC 34(3) 1989): 16 "
        "vertex polynomials D_c K_i(D) + N_c K_j(N) (necessary) and 32 segments, each by the "
        "segment lemma (exact zero-crossing test) cross-checked by a Routh sweep in lambda";
    text << "  vertices Hurwitz   " << (g.vertices_stable ? "all 16" : "NOT all: " + failing)
         << "\n  segments Hurwitz   "
         << (g.segments_stable ? "all 32" : std::to_string(bad_segments) + " of 32 are not")
         << " (segment lemma; lambda sweep of " << g.sweep_points << " points "
         << (g.sweep_agrees ? "agrees" : "DISAGREES") << ")\n"
         << "robustly stable    " << (g.robustly_stable ? "yes" : "NO") << "\n";
    if (!g.robustly_stable && failing.empty()) failing = "a Kharitonov segment";
  }

  if (o.max_gain) {
    const robust::MaxRobustGain m = robust::max_robust_gain(*p.plant);
    j["max_robust_gain"] = number(m.gain);
    j["max_robust_gain_detail"] = {
        {"status", status_name(m.status)},
        {"bisection_bracket", {number(m.bracket_lo), number(m.bracket_hi)}},
        {"bisection_steps", m.bisection_steps},
        {"limiting_polynomial",
         m.limiting_polynomial >= 0
             ? json(std::string(robust::kharitonov_name(m.limiting_polynomial)))
             : json(nullptr)},
        {"crossing_frequency_rad_s", number(m.crossing_frequency)},
        {"methods_agree", m.methods_agree},
        {"definition",
         "largest K with D + K N robustly Hurwitz on (0, K) for the interval plant of eq (61)"}};
    text << "max robust gain    K* = " << fmt(m.gain) << " (" << status_name(m.status)
         << "); bisection bracket [" << fmt(m.bracket_lo) << ", " << fmt(m.bracket_hi) << "]";
    if (m.limiting_polynomial >= 0) {
      text << "; " << robust::kharitonov_name(m.limiting_polynomial) << " crosses at "
           << fmt(m.crossing_frequency) << " rad/s";
    }
    text << "\n";
  }

  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text.str();
  }
  if (!robust_verdict) {
    throw NumericalFailure("the interval family is not robustly stable (not Hurwitz: " + failing +
                           ")");
  }
  return kExitOk;
}

}  // namespace

void register_kharitonov(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<KharitonovOptions>();
  CLI::App* cmd = app.add_subcommand(
      "kharitonov",
      "Interval-polynomial robust stability (Kharitonov), the paper's lambda margin (eqs 59-60) "
      "and robust gains; exit 1 when the family is not robustly stable");
  cmd->add_option("--case", options->paper_case,
                  "a case of the paper's Sec. 5.3: paper:1 (eq 63), paper:2 (eq 65), paper:3 "
                  "(eq 67)");
  cmd->add_option("--lower", options->lower, "lower coefficient bounds a_n,...,a_0");
  cmd->add_option("--upper", options->upper, "upper coefficient bounds a_n,...,a_0");
  cmd->add_option("--plant", options->plant,
                  "interval plant: paper:G_interval (eq 61), or a fixed plant (paper:G_N, "
                  "transfer function string)");
  cmd->add_option("--controller", options->controller,
                  "controller with --plant: gain:K (default gain:1), paper:C_hinf, or a transfer "
                  "function string (dynamic: 16-plant/segment test)");
  cmd->add_flag("--max-gain", options->max_gain,
                "largest robust proportional gain for the interval plant (bisection + exact)");
  cmd->add_option("--sweep-points", options->sweep_points,
                  "lambda grid points of the segment cross-check (dynamic controller)")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->callback([options, &run] { run = [options] { return run_kharitonov(*options); }; });
}

}  // namespace hevctl::cli
