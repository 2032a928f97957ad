// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/codegen_output.h"

#include "hevctl/report/json_util.h"

namespace hevctl::report {

namespace {

nlohmann::json sensitivity_json(const std::vector<codegen::Sensitivity>& at_precision,
                                const std::vector<codegen::Sensitivity>& at_float,
                                const std::vector<double>& float_errors) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < at_precision.size(); ++i) {
    const codegen::Sensitivity& s = at_precision[i];
    nlohmann::json c = {
        {"kind", std::string(codegen::to_string(s.kind))},
        {"available", s.available},
        {"relative_error", number(s.relative_error)},
        {"float_relative_error", number(i < at_float.size() ? at_float[i].relative_error : 0.0)},
        {"float_vector_error", number(i < float_errors.size() ? float_errors[i] : 0.0)}};
    if (!s.note.empty()) c["note"] = s.note;
    a.push_back(c);
  }
  return a;
}

}  // namespace

nlohmann::json codegen_json(const codegen::CodegenRequest& req, const codegen::CodegenResult& res,
                            const std::vector<std::string>& files) {
  const codegen::PrecisionReport& p = res.precision;
  const double scale = p.max_abs_output > 0.0 ? p.max_abs_output : 1.0;
  nlohmann::json j;
  j["name"] = req.name;
  j["kind"] = std::string(codegen::to_string(res.kind));
  j["controller"] = req.controller;
  j["loop"] = res.loop;
  j["precision"] = std::string(codegen::to_string(req.precision));
  j["sample_period"] = req.sample_period;
  j["files"] = files;
  j["design"] = res.design;
  if (res.choice) {
    j["realization"] = {
        {"chosen", std::string(codegen::to_string(res.choice->chosen.kind))},
        {"nstates", res.choice->chosen.nstates()},
        {"candidates", sensitivity_json(res.choice->candidates, res.float_sensitivity,
                                        res.candidate_float_error)}};
  }
  j["vectors"] = {{"samples", res.vectors.output.size()},
                  {"init", number_list(res.vectors.init)},
                  {"scenario_iae", number(res.iae)},
                  {"scenario_ise", number(res.ise)}};
  j["arithmetic"] = {{"max_abs_output", number(p.max_abs_output)},
                     {"double_max_abs_error", number(p.double_max_abs_error)},
                     {"float_max_abs_error", number(p.float_max_abs_error)},
                     {"float_max_relative_error", number(p.float_max_abs_error / scale)},
                     {"float_bound", number(p.float_bound)},
                     {"float_bound_note", p.float_bound_note},
                     {"saturated_samples", p.saturated_samples}};
  j["conventions"] =
      "relative errors are divided by max |u| over the vectors; float_bound bounds |u_float - u| "
      "(null: not derived, see the note); candidates' relative_error is the coefficient "
      "sensitivity at the requested precision (max over frequency of |H_q - H| / max |H|), "
      "float_relative_error the same in float, float_vector_error the candidate's max "
      "|u_float - u| over the vectors";
  return j;
}

}  // namespace hevctl::report
