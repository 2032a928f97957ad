// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/hinf_design.h"

#include <cmath>
#include <stdexcept>

#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::study {

std::string_view to_string(HinfMethod method) { return core::name_of(kHinfMethodNames, method); }

HinfMethod hinf_method_from_string(std::string_view text) {
  return core::parse_name(kHinfMethodNames, text, "synthesis method");
}

double default_hinf_tolerance(HinfMethod method) {
  return method == HinfMethod::kHinfopt ? plant::paper_value("hinf.tolerance") : 1e-3;
}

bool HinfDesign::bound_holds() const {
  return certificate.closed_loop_stable &&
         certificate.closed_loop_norm <= gamma * (1.0 + kHinfCertificateSlack);
}

HinfDesign synthesize(const HinfProblem& p) {
  HinfDesign out;
  if (p.method == HinfMethod::kHinfopt) {
    const robust::HinfoptResult r = robust::hinfopt(p.g, p.weights, p.hinfopt);
    out.status = r.status;
    out.message = r.message;
    for (const robust::HinfoptIterate& it : r.iterations)
      out.trace.push_back({it.iteration, it.vartheta, it.feasible, it.info});
    out.best_iteration = r.best_iteration;
    out.scaling = r.vartheta;
    out.gamma = r.vartheta > 0.0 ? 1.0 / r.vartheta : std::numeric_limits<double>::infinity();
    out.controller = r.controller;
    out.certificate = r.certificate;
    out.elapsed_s = r.elapsed_s;
    out.certify_elapsed_s = r.certify_elapsed_s;
    return out;
  }
  const robust::HinfResult r = robust::mixsyn(p.g, p.weights, p.bisection);
  out.status = r.status;
  out.message = r.message;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    const robust::GammaTrial& t = r.iterations[i];
    out.trace.push_back({static_cast<int>(i) + 1, t.gamma, t.feasible, t.info});
    if (t.feasible && t.gamma < best) {
      best = t.gamma;
      out.best_iteration = static_cast<int>(i) + 1;
    }
  }
  out.gamma = r.gamma;
  out.scaling = std::isfinite(r.gamma) ? 1.0 / r.gamma : 0.0;
  out.controller = r.controller;
  out.certificate = r.certificate;
  out.elapsed_s = r.elapsed_s;
  out.certify_elapsed_s = r.certify_elapsed_s;
  return out;
}

PaperHinfCheck paper_hinf_check() {
  PaperHinfCheck c;
  c.vartheta = plant::paper_value("hinf.vartheta");
  c.iteration = static_cast<int>(plant::paper_value("hinf.iteration"));
  c.iterations = static_cast<int>(plant::paper_value("hinf.iterations"));
  c.tolerance = plant::paper_value("hinf.tolerance");
  c.controller_order = static_cast<int>(plant::paper_value("hinf.controller_order"));
  const robust::MixsynWeights w{plant::paper_transfer_function("W1"),
                                plant::paper_transfer_function("W2"),
                                plant::paper_transfer_function("W3")};
  const robust::AugmentedPlant aug = robust::augw(plant::paper_transfer_function("G_N"), w);
  c.eq56 = robust::certify(aug.p, lti::ss(plant::paper_transfer_function("C_hinf")), 1, 1, aug.nz);
  c.z_names = aug.z_names;
  return c;
}

}  // namespace hevctl::study
