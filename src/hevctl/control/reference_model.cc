// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/reference_model.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/core/format.h"
#include "hevctl/plant/paper_models.h"

namespace hevctl::control {
namespace {

using core::format_ten_digits;

void validate(const ReferenceModelSpec& spec) {
  if (!(spec.zeta > 0.0) || !std::isfinite(spec.zeta) || !(spec.omega_n > 0.0) ||
      !std::isfinite(spec.omega_n)) {
    throw std::invalid_argument(
        "reference model '" + spec.name + "': need zeta > 0 and omega_n > 0, got zeta = " +
        format_ten_digits(spec.zeta) + ", omega_n = " + format_ten_digits(spec.omega_n));
  }
}

std::string lower_name(std::string_view name) {
  std::string out;
  for (char c : name) {
    if (c == '-' || c == '_') continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

}  // namespace

const ReferenceModelNames& paper_reference_model_names(std::string_view name) {
  // Table 3's models: the option's name, the paper model's (plant::paper_transfer_function)
  // and the figures' label.
  static constexpr std::array<ReferenceModelNames, 2> kModels = {{
      {"rm1", "RM1", "RM-1"},
      {"rm2", "RM2", "RM-2"},
  }};
  const std::string key = lower_name(name);
  const auto* model = std::find_if(kModels.begin(), kModels.end(),
                                   [&key](const ReferenceModelNames& m) { return m.name == key; });
  if (model == kModels.end()) {
    throw std::invalid_argument("unknown reference model '" + std::string(name) +
                                "'; expected rm1 or rm2 (paper Table 3)");
  }
  return *model;
}

ReferenceModelSpec paper_reference_model(std::string_view name) {
  const std::string key = lower_name(name);
  const lti::TransferFunction tf =
      plant::paper_transfer_function(paper_reference_model_names(name).key);
  const std::vector<double>& den = tf.den().coefficients();
  // Monic s² + a1 s + a0 with numerator a0 (unity DC gain), as Table 3 prints both.
  const double omega_n = std::sqrt(den[2] / den[0]);
  return {key, den[1] / den[0] / (2.0 * omega_n), omega_n};
}

lti::TransferFunction reference_model_transfer_function(const ReferenceModelSpec& spec) {
  validate(spec);
  const double w2 = spec.omega_n * spec.omega_n;
  return {lti::Polynomial{w2}, lti::Polynomial{1.0, 2.0 * spec.zeta * spec.omega_n, w2}};
}

std::string_view to_string(ReferenceHold hold) { return core::name_of(kReferenceHoldNames, hold); }

ReferenceHold parse_reference_hold(std::string_view text) {
  return core::parse_name(kReferenceHoldNames, text, "reference hold");
}

ReferenceModel::ReferenceModel(const ReferenceModelSpec& spec, double sample_period,
                               ReferenceHold hold)
    : spec_(spec), h_(sample_period), hold_(hold) {
  validate(spec);
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("reference model: sample period must be positive, got " +
                                format_ten_digits(sample_period));
  }
  const double w = spec.omega_n;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -w * w;
  m(1, 1) = -2.0 * spec.zeta * w;
  m(1, 2) = w * w;  // B
  m(2, 3) = 1.0;    // the input's rate drives the input
  const Eigen::Matrix4d e = (m * h_).exp();
  phi_ = e.topLeftCorner<2, 2>();
  gamma0_ = e.block<2, 1>(0, 2);
  gamma1_ = e.block<2, 1>(0, 3);
}

void ReferenceModel::reset(double y0) { x_ = Eigen::Vector2d(y0, 0.0); }

void ReferenceModel::step(double r, double r_rate) {
  const bool ramp = hold_ == ReferenceHold::kFirstOrder && std::isfinite(r_rate);
  Eigen::Vector2d next = phi_ * x_ + gamma0_ * r;
  if (ramp) next += gamma1_ * r_rate;
  x_ = next;
}

double ReferenceModel::acceleration(double r) const {
  const double w = spec_.omega_n;
  return -2.0 * spec_.zeta * w * x_(1) - w * w * x_(0) + w * w * r;
}

}  // namespace hevctl::control
