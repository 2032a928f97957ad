// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/controller_spec.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "hevctl/control/pid.h"
#include "hevctl/control/tuning.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/limits.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::study {

std::string_view to_string(ControllerFamily family) {
  return core::name_of(kControllerFamilyNames, family);
}

namespace {

// A static gain needs no realization; anything else is balanced (polynomial coefficients of
// high-order controllers span many decades: docs/discretize.md).
lti::StateSpace realization_of(const lti::TransferFunction& g) {
  return g.den().degree() == 0 ? lti::StateSpace(Eigen::MatrixXd::Constant(
                                     1, 1, g.num().coefficients()[0] / g.den().coefficients()[0]))
                               : lti::balanced_realization(g);
}

}  // namespace

ControllerSpec pid_controller_spec() {
  static const ControllerSpec kPid = parse_controller_spec("pid");
  return kPid;
}

ControllerSpec lti_controller_spec(const lti::TransferFunction& law, std::string label) {
  if (law.num().degree() > law.den().degree()) {
    throw std::invalid_argument("controller '" + core::excerpt(label) +
                                "': an improper controller cannot be realized");
  }
  ControllerSpec spec;
  spec.text = std::move(label);
  spec.family = ControllerFamily::kLti;
  spec.law = realization_of(law);
  spec.transfer_function = law;
  spec.source = "transfer function";
  return spec;
}

ControllerSpec parse_controller_spec(std::string_view text, std::string_view what) {
  ControllerSpec spec;
  spec.text = std::string(text);
  const std::string where(what);
  const std::optional<ControllerFamily> named = core::lookup_name(kControllerFamilyNames, text);
  if (named == ControllerFamily::kPid) {
    spec.family = ControllerFamily::kPid;
    const control::PidController pid(control::paper_pid_parameters());
    spec.law = pid.continuous_state_space();
    spec.source = "the paper's PID (Section 6): Kp 9, Ki 0.1, Kd 0.3, derivative filter N = 10";
    return spec;
  }
  if (named == ControllerFamily::kStfPid || named == ControllerFamily::kSmMras) {
    spec.family = *named;
    spec.source = *named == ControllerFamily::kStfPid ? "the self-tuning fuzzy PID (Section 3)"
                                                      : "the sliding-mode MRAS (Section 4)";
    return spec;
  }
  spec.family = ControllerFamily::kLti;
  if (text.ends_with(".json")) {
    const std::string path(text);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      throw std::invalid_argument(where + " '" + core::excerpt(path) +
                                  "': no such controller file");
    }
    spec.law = read_controller_file(path);
    if (spec.law->ninputs() != 1 || spec.law->noutputs() != 1) {
      throw std::invalid_argument(where + " '" + path + "': the controller must be SISO");
    }
    spec.source = "controller file " + path;
    return spec;
  }
  const lti::TransferFunction g = resolve_system(text, what);
  if (g.num().degree() > g.den().degree()) {
    throw std::invalid_argument(where + " '" + std::string(text) +
                                "': an improper controller cannot be realized");
  }
  spec.law = realization_of(g);
  spec.transfer_function = g;
  spec.source = text.starts_with("paper:")  ? "published transfer function " + std::string(text)
                : text.starts_with("gain:") ? "static gain"
                                            : "transfer function";
  return spec;
}

lti::TransferFunction controller_transfer_function(const ControllerSpec& spec,
                                                   std::string_view what) {
  if (!spec.law) {
    throw std::invalid_argument(std::string(what) + " '" + spec.text + "': the " +
                                std::string(to_string(spec.family)) +
                                " law is nonlinear or adaptive and has no transfer function");
  }
  // The spec's own transfer function, without a round trip through the realization.
  if (spec.transfer_function) return *spec.transfer_function;
  return lti::tf(*spec.law);
}

}  // namespace hevctl::study
