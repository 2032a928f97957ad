// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/controller_discretization.h"

#include <algorithm>
#include <cmath>

#include "hevctl/core/format.h"

namespace hevctl::study {

ControllerDiscretization discretize_controller(const std::string& spec,
                                               const lti::TransferFunction& controller,
                                               const lti::StateSpace& continuous,
                                               double sample_period,
                                               const lti::C2dOptions& options) {
  ControllerDiscretization r;
  r.spec = spec;
  r.from_file = spec.ends_with(".json");
  r.controller = controller;
  r.continuous = continuous;
  r.options = options;
  r.discrete = lti::c2d(continuous, sample_period, options);
  r.dcgain = r.discrete.dcgain()(0, 0);
  r.continuous_dcgain = continuous.dcgain()(0, 0);
  r.poles = r.discrete.poles();
  r.stable = r.discrete.is_stable();
  for (const auto& z : r.poles) r.spectral_radius = std::max(r.spectral_radius, std::abs(z));
  // The discrete system must keep what every method keeps exactly: the DC gain (z = 1 is s = 0
  // in zoh, foh, tustin, matched and backward Euler) and, for a stable controller, stability
  // (each maps the open left half-plane into the unit disk). The DC gain is compared relative
  // to the terms it is the difference of, D and C A^-1 B (the H-inf controller's 7.7e-5 is
  // 0.23 - 0.2299...): their rounding is not the method's error.
  const double dc_c = r.continuous_dcgain;
  const double dc_d = r.dcgain;
  const double d_c = continuous.d()(0, 0);
  const double d_d = r.discrete.d()(0, 0);
  const double scale = std::max({std::abs(dc_c), std::abs(d_c) + std::abs(d_c - dc_c),
                                 std::abs(d_d) + std::abs(d_d - dc_d), 1e-300});
  if (std::isfinite(dc_c) && !(std::abs(dc_d - dc_c) <= 1e-6 * scale)) {
    r.ok = false;
    r.message = "the discrete DC gain " + core::format_number(dc_d) +
                " differs from the continuous " + core::format_number(dc_c) +
                " (every method keeps it): the discretization lost its accuracy";
  } else if (continuous.is_stable() && !r.stable) {
    r.ok = false;
    r.message =
        "the controller is stable but its discretization has a pole on or outside the unit "
        "circle (every method maps the left half-plane inside it): the discretization lost its "
        "accuracy";
  }
  return r;
}

}  // namespace hevctl::study
