// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/discretize_output.h"

#include <string>

#include "hevctl/report/json_util.h"

namespace hevctl::report {

nlohmann::json discretize_json(const study::ControllerDiscretization& r) {
  const lti::DiscreteStateSpace& d = r.discrete;
  nlohmann::json j;
  j["controller"] = {{"spec", r.spec},
                     {"num", number_list(r.controller.num().coefficients())},
                     {"den", number_list(r.controller.den().coefficients())},
                     {"realization", r.from_file ? "from the file" : "balanced"}};
  j["ss"] = {{"a", matrix_json(d.a())},
             {"b", matrix_json(d.b())},
             {"c", matrix_json(d.c())},
             {"d", matrix_json(d.d())}};
  j["nstates"] = d.nstates();
  j["sample_period"] = d.sample_period();
  j["method"] = std::string(lti::to_string(r.options.method));
  j["prewarp_rad_s"] =
      r.options.prewarp_rad_s > 0.0 ? nlohmann::json(r.options.prewarp_rad_s) : nullptr;
  j["dcgain"] = number(r.dcgain);
  j["continuous_dcgain"] = number(r.continuous_dcgain);
  j["poles"] = complex_list(r.poles);
  j["stable"] = r.stable;
  j["conventions"] =
      "x[k+1] = a x[k] + b u[k], y[k] = c x[k] + d u[k] at sample_period (s); matrices as "
      "arrays of rows; poles as [re, im] (eigenvalues of a); stable = every |pole| < 1; "
      "dcgain = d + c (I - a)^-1 b; null = infinite or undefined";
  return j;
}

}  // namespace hevctl::report
