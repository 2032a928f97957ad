// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/loop_analysis.h"

#include <algorithm>
#include <stdexcept>

#include "hevctl/lti/state_space.h"

namespace hevctl::lti {

LoopAnalysis analyze_loop(const TransferFunction& plant, const TransferFunction& controller,
                          double skew) {
  if (!plant.is_proper()) {
    throw std::invalid_argument("analyze: the plant " + plant.to_string() + " is improper");
  }
  if (!controller.is_proper()) {
    throw std::invalid_argument("analyze: the controller " + controller.to_string() +
                                " is improper");
  }
  LoopAnalysis a;
  a.plant = plant;
  a.controller = controller;
  a.loop = controller * plant;
  const Polynomial characteristic = a.loop.den() + a.loop.num();
  if (characteristic.degree() < a.loop.den().degree() || characteristic.is_zero()) {
    throw std::invalid_argument("analyze: the loop is ill-posed (1 + L(∞) = 0) for L = " +
                                a.loop.to_string());
  }
  a.closed_loop = TransferFunction(a.loop.num(), characteristic);
  a.plant_poles = plant.poles();
  a.plant_dcgain = plant.dcgain();
  a.closed_loop_poles = characteristic.roots();
  a.stable = is_hurwitz(characteristic);
  a.margins = stability_margins(a.loop);
  a.step = step_info(a.closed_loop);
  // S and T from the interconnection of the two (balanced, low-order) realizations rather than
  // from the product polynomials: a 12th-order companion form of C*P is far worse conditioned.
  const StateSpace loop_ss = series(ss(controller), ss(plant));
  const StateSpace identity(Eigen::MatrixXd::Identity(1, 1));
  a.hinf_s = hinf_norm(feedback(identity, loop_ss));
  a.hinf_t = hinf_norm(feedback(loop_ss, identity));
  a.disk_margin = disk_margin(loop_ss, skew);
  a.max_stable_gain = stable_gain_ranges(plant).max_stable_gain;
  a.max_gain_multiplier = stable_gain_ranges(a.loop).max_stable_gain;
  return a;
}

}  // namespace hevctl::lti
