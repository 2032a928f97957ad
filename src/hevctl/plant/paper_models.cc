// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/paper_models.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"

namespace hevctl::plant {
namespace {

using core::format_ten_digits;

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace

lti::TransferFunction etcs_transfer_function(const Parameters& p, const LumpedMechanics& jb) {
  validate(p);
  if (!std::isfinite(jb.J) || !(jb.J > 0.0)) {
    throw std::invalid_argument("etcs_transfer_function: J = " + format_ten_digits(jb.J) +
                                " must be finite and > 0");
  }
  if (!std::isfinite(jb.B) || !(jb.B >= 0.0)) {
    throw std::invalid_argument("etcs_transfer_function: B = " + format_ten_digits(jb.B) +
                                " must be finite and >= 0");
  }
  const double la_j = p.L_a * jb.J;
  const double gain = p.N * p.K_t / la_j;
  const double a2 = (p.R_a * jb.J + jb.B * p.L_a) / la_j;
  const double a1 = (p.R_a * jb.B + p.N * p.N * p.K_t * p.K_b + 2.0 * p.K_sp * p.L_a) / la_j;
  const double a0 = 2.0 * p.K_sp * p.R_a / la_j;
  return lti::TransferFunction(lti::Polynomial{gain}, lti::Polynomial{1.0, a2, a1, a0});
}

lti::TransferFunction etcs_transfer_function(const Parameters& p) {
  return etcs_transfer_function(p, derived_lumped_mechanics(p));
}

std::vector<std::string> paper_model_names() { return paper_keys("tf"); }

PaperModel paper_model(std::string_view name) {
  const std::string key = "tf." + std::string(name);
  if (name.empty() || name.find_first_of(".[]") != std::string_view::npos || !paper_has(key)) {
    throw std::invalid_argument("paper_model: unknown model '" + std::string(name) +
                                "'; valid names: " + join(paper_model_names()));
  }
  PaperModel model;
  model.name = std::string(name);
  model.equation = paper_string(key + ".equation");
  model.description = paper_string(key + ".description");
  model.tf = lti::TransferFunction(lti::Polynomial(paper_array(key + ".num")),
                                   lti::Polynomial(paper_array(key + ".den")));
  return model;
}

lti::TransferFunction paper_transfer_function(std::string_view name) {
  return paper_model(name).tf;
}

}  // namespace hevctl::plant
