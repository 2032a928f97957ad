// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/uncertain_figures.h"

#include <stdexcept>
#include <string>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/robust/sampling.h"
#include "hevctl/study/monte_carlo.h"

namespace hevctl::study {

UncertainLoopCurves uncertain_loop_curves(const lti::TransferFunction& controller,
                                          std::size_t samples, std::uint64_t seed,
                                          const Eigen::VectorXd& t, const Eigen::VectorXd& omega) {
  if (samples == 0) throw std::invalid_argument("uncertain_loop_curves: samples must be > 0");
  if (t.size() < 2 || omega.size() < 1) {
    throw std::invalid_argument("uncertain_loop_curves: empty time or frequency grid");
  }
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    if (!(t(k) > t(k - 1))) {
      throw std::invalid_argument("uncertain_loop_curves: t must increase, t[" + std::to_string(k) +
                                  "] = " + std::to_string(t(k)));
    }
  }
  const robust::ParameterBox box = table1_box();
  const std::vector<robust::ParameterVector> points =
      robust::sample_box(box, robust::SamplingScheme::kUniform, samples, seed);
  UncertainLoopCurves out;
  out.t = t;
  out.omega = omega;
  for (const robust::ParameterVector& x : points) {
    const lti::TransferFunction plant = sampled_plant(parameters_at(box, x));
    const lti::TransferFunction loop = controller * plant;
    const lti::StateSpace closed = lti::ss(lti::feedback(loop, lti::TransferFunction(1.0)));
    Eigen::VectorXd y(t.size());
    for (Eigen::Index k = 0; k < t.size(); ++k) y(k) = lti::step_value(closed, t(k));
    const lti::Bode b = lti::bode(loop, omega);
    out.plants.push_back(plant);
    out.step.push_back(y);
    out.magnitude_db.push_back(b.magnitude_db);
    out.phase_deg.push_back(b.phase_deg);
  }
  return out;
}

}  // namespace hevctl::study
