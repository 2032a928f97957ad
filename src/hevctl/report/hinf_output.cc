// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/hinf_output.h"

#include <sstream>

#include "hevctl/report/json_util.h"

namespace hevctl::report {

namespace {

nlohmann::json channels_json(const std::vector<std::string>& names,
                             const std::vector<double>& norms) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size() && i < norms.size(); ++i) j[names[i]] = number(norms[i]);
  return j;
}

const char* value_name(study::HinfMethod m) {
  return m == study::HinfMethod::kHinfopt ? "vartheta" : "gamma";
}

}  // namespace

nlohmann::json hinf_json(const study::HinfProblem& p, const study::HinfDesign& r,
                         const std::vector<std::string>& z_names,
                         const study::PaperHinfCheck& paper) {
  nlohmann::json j;
  j["method"] = std::string(study::to_string(p.method));
  j["status"] = std::string(robust::to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["problem"] = {{"plant", p.plant_spec},
                  {"w1", p.w1_spec},
                  {"w2", p.w2_spec},
                  {"w3", p.w3_spec},
                  {"tol", p.tol}};
  j["gamma"] = number(r.gamma);
  j["scaling"] = number(r.scaling);
  nlohmann::json its = nlohmann::json::array();
  for (const study::HinfTraceRow& t : r.trace) {
    its.push_back({{"iteration", t.iteration},
                   {value_name(p.method), number(t.value)},
                   {"feasible", t.feasible},
                   {"verdict", std::string(robust::to_string(t.info))}});
  }
  j["iterations"] = its;
  j["best_iteration"] = r.best_iteration;
  if (r.status == robust::HinfStatus::kOk) {
    const lti::TransferFunction k = lti::tf(r.controller);
    j["controller"] = {{"order", r.controller.nstates()},
                       {"num", number_list(k.num().coefficients())},
                       {"den", number_list(k.den().coefficients())},
                       {"dcgain", number(k.dcgain())}};
    const robust::HinfCertificate& c = r.certificate;
    j["closed_loop_norm"] = number(c.closed_loop_norm);
    j["channel_norms"] = channels_json(z_names, c.channel_norms);
    j["stable"] = c.closed_loop_stable;
    j["spectral_abscissa"] = number(c.spectral_abscissa);
    j["bound_holds"] = r.bound_holds();
  }
  if (r.status == robust::HinfStatus::kOk) {
    j["realization"] = realization_json(r.controller, "as-synthesized");
  }
  j["paper"] = {{"source", "Section 5.1 and eq (56) (data/paper.toml [hinf], tf.C_hinf)"},
                {"vartheta", paper.vartheta},
                {"iteration", paper.iteration},
                {"iterations", paper.iterations},
                {"tolerance", paper.tolerance},
                {"controller_order", paper.controller_order},
                {"claimed_bound", 1.0 / paper.vartheta},
                {"eq56_closed_loop_norm", number(paper.eq56.closed_loop_norm)},
                {"eq56_channel_norms", channels_json(paper.z_names, paper.eq56.channel_norms)},
                {"eq56_stable", paper.eq56.closed_loop_stable}};
  j["conventions"] =
      "augw convention: z = [W1 e; W2 u; W3 G u], y = e = r - G u, u = K y; gamma = 1/vartheta "
      "for hinfopt; null = infinite or undefined; num/den highest power first; realization = the "
      "synthesized controller's state space (a, b, c, d as arrays of rows); elapsed_s = the "
      "synthesis alone (every SB10FD trial), certify_elapsed_s = the certificate (AB13DD norms "
      "and closed-loop poles), in stdout's --json and in timings.json only, never in "
      "controller.json (wall times would "
      "make the file differ between identical runs)";
  return j;
}

std::string hinf_iterations_csv(const study::HinfProblem& p, const study::HinfDesign& r) {
  std::ostringstream os;
  os.precision(17);
  os << (p.method == study::HinfMethod::kHinfopt ? "iteration,vartheta,gamma,feasible,verdict\n"
                                                 : "iteration,gamma,feasible,verdict\n");
  for (const study::HinfTraceRow& t : r.trace) {
    os << t.iteration << "," << t.value << ",";
    if (p.method == study::HinfMethod::kHinfopt) os << 1.0 / t.value << ",";
    os << (t.feasible ? "true" : "false") << ",\"" << robust::to_string(t.info) << "\"\n";
  }
  return os.str();
}

}  // namespace hevctl::report
