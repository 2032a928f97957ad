// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/kharitonov_output.h"

#include <array>
#include <cstdio>
#include <sstream>

#include "hevctl/core/format.h"
#include "hevctl/report/json_util.h"

namespace hevctl::report {

namespace {

using nlohmann::json;

template <typename T>
json lambda_values_json(const T& m) {
  json j = json::object();
  for (const study::LambdaField<T>& f : study::lambda_fields<T>()) j[f.key] = number(m.*f.value);
  return j;
}

json lambda_json(const robust::LambdaMargin& m) {
  json j = lambda_values_json(m);
  j["condition_holds"] = m.condition_holds();
  j["status"] = std::string(robust::to_string(m.status));
  return j;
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

}  // namespace

KharitonovDocuments kharitonov_documents(const study::KharitonovStudy& st) {
  const study::KharitonovProblem& p = st.problem;
  json j;
  j["source"] = p.source;
  if (!p.equation.empty()) j["equation"] = p.equation;
  if (!p.plant_equation.empty()) j["plant_equation"] = p.plant_equation;
  if (p.gain) j["gain"] = number(*p.gain);
  if (p.controller) {
    j["controller"] = {{"num", p.controller->num().coefficients()},
                       {"den", p.controller->den().coefficients()}};
  }
  std::ostringstream text;

  if (p.characteristic) {
    const robust::IntervalPolynomial& c = *p.characteristic;
    const robust::KharitonovAnalysis& a = *st.analysis;
    j["interval"] = {{"lower", number_list(c.lower())}, {"upper", number_list(c.upper())}};
    json polys;
    json hurwitz;
    text << (p.plant ? "closed-loop interval polynomial D + K N"
                     : "characteristic interval polynomial");
    if (!p.equation.empty()) text << " (eq " << p.equation << ")";
    if (!p.plant_equation.empty()) text << " of the plant of eq (" << p.plant_equation << ")";
    if (p.gain) text << ", C = " << core::format_number(*p.gain);
    text << "\n";
    for (int power = c.degree(); power >= 0; --power) {
      text << "  s^" << power << "  [" << core::format_number(c.lower_coefficient(power)) << ", "
           << core::format_number(c.upper_coefficient(power)) << "]\n";
    }
    text << "Kharitonov polynomials (eq 58)\n";
    for (int k = 0; k < 4; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const std::string name(robust::kharitonov_name(k));
      polys[name] = number_list(a.polynomials[ks].coefficients());
      hurwitz[name] = a.hurwitz[ks];
      text << "  " << name << " = " << a.polynomials[ks].to_string() << "   "
           << (a.hurwitz[ks] ? "Hurwitz" : "NOT Hurwitz") << "\n";
    }
    j["polynomials"] = polys;
    j["hurwitz"] = hurwitz;
    j["robustly_stable"] = a.robustly_stable;
    j["method"] = "Kharitonov's theorem (eq 58) with exact Routh tests of p1..p4";
    text << "robustly stable    " << (a.robustly_stable ? "yes" : "NO") << "\n";
    if (st.lambda_printed && st.lambda_corrected) {
      const robust::LambdaMargin& pr = *st.lambda_printed;
      const robust::LambdaMargin& co = *st.lambda_corrected;
      j["lambda"] = {{"printed", lambda_json(pr)}, {"corrected", lambda_json(co)}};
      j["lambda_conventions"] = kLambdaNote;
      const study::PaperLambda* paper =
          p.paper_case && p.paper_case->paper_lambda ? &*p.paper_case->paper_lambda : nullptr;
      text << "fifth-order condition (59), margin (60)   printed      corrected"
           << (paper ? "    paper" : "") << "\n";
      const study::PaperLambda none{};
      const study::PaperLambda& pp = paper ? *paper : none;
      const auto printed_fields = study::lambda_fields<robust::LambdaMargin>();
      const auto paper_fields = study::lambda_fields<study::PaperLambda>();
      for (std::size_t i = 0; i < printed_fields.size(); ++i) {
        const auto& f = printed_fields[i];
        char buf[160];
        std::snprintf(buf, sizeof buf, "  %-10s %22s %14s", f.row,
                      core::format_number(pr.*f.value).c_str(),
                      core::format_number(co.*f.value).c_str());
        text << buf;
        if (paper) text << "   " << core::format_number(pp.*paper_fields[i].value);
        text << "\n";
      }
      text << "  condition  " << robust::to_string(pr.status) << " (printed), "
           << robust::to_string(co.status) << " (corrected)\n";
    }
  }

  if (p.paper_case) {
    const study::KharitonovCase& k = *p.paper_case;
    json paper = {{"robustly_stable", k.paper_robustly_stable}};
    if (k.paper_lambda) paper["lambda"] = lambda_values_json(*k.paper_lambda);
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

  if (st.generalized) {
    const robust::GeneralizedKharitonovAnalysis& g = *st.generalized;
    json polys;
    json hurwitz;
    text << "closed loop D_c D + N_c N with C(s) = " << p.controller->to_string() << " (degree "
         << g.vertices[0][0].degree() << ")\n16 Kharitonov vertex plants\n";
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t k = 0; k < 4; ++k) {
        const std::string name = vertex_name(i, k);
        polys[name] = number_list(g.vertices[i][k].coefficients());
        hurwitz[name] = g.vertex_hurwitz[i][k];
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
    text << "  vertices Hurwitz   " << (g.vertices_stable ? "all 16" : "NOT all: " + st.failing)
         << "\n  segments Hurwitz   "
         << (g.segments_stable ? "all 32" : std::to_string(bad_segments) + " of 32 are not")
         << " (segment lemma; lambda sweep of " << g.sweep_points << " points "
         << (g.sweep_agrees ? "agrees" : "DISAGREES") << ")\n"
         << "robustly stable    " << (g.robustly_stable ? "yes" : "NO") << "\n";
  }

  if (st.max_gain) {
    const robust::MaxRobustGain& m = *st.max_gain;
    j["max_robust_gain"] = number(m.gain);
    j["max_robust_gain_detail"] = {
        {"status", std::string(robust::to_string(m.status))},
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
    text << "max robust gain    K* = " << core::format_number(m.gain) << " ("
         << robust::to_string(m.status) << "); bisection bracket ["
         << core::format_number(m.bracket_lo) << ", " << core::format_number(m.bracket_hi) << "]";
    if (m.limiting_polynomial >= 0) {
      text << "; " << robust::kharitonov_name(m.limiting_polynomial) << " crosses at "
           << core::format_number(m.crossing_frequency) << " rad/s";
    }
    text << "\n";
  }

  return {j, text.str()};
}

}  // namespace hevctl::report
