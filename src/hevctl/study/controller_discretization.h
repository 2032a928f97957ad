// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study of `hevctl discretize` (docs/discretize.md): a controller's state space discretized
// by lti::c2d and checked against what every method keeps exactly, as data.

#include <complex>
#include <string>
#include <vector>

#include "hevctl/lti/discretize.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::study {

/// A discretized controller: the continuous law and its discrete equivalent, with the numbers
/// `hevctl discretize` reports.
struct ControllerDiscretization {
  std::string spec;                  ///< the controller as given (paper:C_hinf, FILE.json, ...)
  bool from_file = false;            ///< the realization is a controller file's, not balanced
  lti::TransferFunction controller;  ///< C(s)
  lti::StateSpace continuous;        ///< the realization discretized
  lti::DiscreteStateSpace discrete;
  lti::C2dOptions options;
  double dcgain = 0.0;                      ///< d + c (I - a)^-1 b of the discrete system
  double continuous_dcgain = 0.0;           ///< C(0)
  std::vector<std::complex<double>> poles;  ///< eigenvalues of the discrete a
  bool stable = false;                      ///< every |pole| < 1
  double spectral_radius = 0.0;             ///< the largest |pole|
  /// False when the discrete system lost what every method keeps (the DC gain to 1e-6 of the
  /// terms it is the difference of; stability of a stable controller): a numerical outcome,
  /// `message` says which.
  bool ok = true;
  std::string message;
};

/// c2d of `continuous` (the realization of `controller`, named `spec`) at `sample_period` s,
/// verified. Throws what lti::c2d throws for bad input.
ControllerDiscretization discretize_controller(const std::string& spec,
                                               const lti::TransferFunction& controller,
                                               const lti::StateSpace& continuous,
                                               double sample_period,
                                               const lti::C2dOptions& options);

}  // namespace hevctl::study
