// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/reduce_output.h"

#include <string>
#include <vector>

#include "hevctl/report/json_util.h"

namespace hevctl::report {

namespace {

nlohmann::json rows_json(const std::vector<std::vector<double>>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) out.push_back(number_list(r));
  return out;
}

nlohmann::json closed_loop_json(const lti::LoopAnalysis& a) {
  return {{"stable", a.stable},
          {"gain_margin_db", number(a.margins.gain_margin_db)},
          {"phase_margin_deg", number(a.margins.phase_margin_deg)},
          {"overshoot_pct", number(a.step.overshoot)},
          {"rise_time_s", number(a.step.rise_time)},
          {"settling_time_s", number(a.step.settling_time)},
          {"closed_loop_poles", complex_list(a.closed_loop_poles)}};
}

nlohmann::json paper_json(const study::PaperAppendix& a) {
  nlohmann::json p;
  p["source"] = "paper Appendix (Routh tables of eq 56, reduced controllers)";
  p["routh_table"] = {{"numerator", rows_json(a.numerator_rows)},
                      {"denominator", rows_json(a.denominator_rows)}};
  if (a.reduced) {
    p["num"] = number_list(a.reduced->num().coefficients());
    p["den"] = number_list(a.reduced->den().coefficients());
    p["dcgain"] = number(a.reduced->dcgain());
  }
  p["reduced_gain"] = a.reduced_gain;
  return p;
}

}  // namespace

nlohmann::json reduce_json(const study::ReductionStudy& s) {
  const study::ReductionQuery& q = s.query;
  nlohmann::json j;
  j["controller"] = {{"spec", q.controller_spec},
                     {"num", number_list(q.controller.num().coefficients())},
                     {"den", number_list(q.controller.den().coefficients())},
                     {"order", s.controller_order},
                     {"dcgain", number(q.controller.dcgain())}};
  j["method"] = std::string(study::to_string(q.method));
  j["order"] = q.order;
  j["num"] = number_list(s.reduced.num().coefficients());
  j["den"] = number_list(s.reduced.den().coefficients());
  j["dcgain"] = number(s.reduced.dcgain());
  if (s.routh) {
    j["routh_table"] = {{"numerator", rows_json(s.routh->numerator_table.rows)},
                        {"denominator", rows_json(s.routh->denominator_table.rows)}};
  }
  if (s.hutton_friedland) {
    j["alpha"] = number_list(s.hutton_friedland->alpha);
    j["beta"] = number_list(s.hutton_friedland->beta);
    j["feedthrough"] = number(s.hutton_friedland->feedthrough);
  }
  if (s.balanced) {
    const lti::BalancedTruncation& b = *s.balanced;
    j["hankel_singular_values"] = number_list(b.hankel_singular_values);
    j["error_bound"] = number(b.error_bound);
    j["unstable_states"] = b.unstable_states;
    j["stable_order"] = b.stable_order;
    if (!b.message.empty()) j["message"] = b.message;
  }
  j["plant"] = q.plant_spec;
  j["closed_loop"] = closed_loop_json(s.loop);
  j["closed_loop_full_controller"] = closed_loop_json(s.full_loop);
  j["kharitonov"] = {{"robustly_stable", s.kharitonov.robustly_stable},
                     {"vertices_stable", s.kharitonov.vertices_stable},
                     {"method", s.kharitonov.method}};
  if (s.paper) j["paper"] = paper_json(*s.paper);
  j["conventions"] =
      "null = infinite or undefined; num/den highest power first (routh: as read off the "
      "arrays, unnormalised, like the Appendix; other methods: monic denominator); closed "
      "loop = unity negative feedback of C_r P, margins as MATLAB margin, step as stepinfo; "
      "realization (in --out DIR/controller.json) = the reduced controller's state space: "
      "form as-synthesized for balanced truncation's own, balanced for "
      "lti::balanced_realization of num/den";
  return j;
}

nlohmann::json reduce_controller_file_json(const study::ReductionStudy& s) {
  nlohmann::json file = reduce_json(s);
  file["realization"] = realization_json(s.realization, s.form.c_str());
  return file;
}

}  // namespace hevctl::report
