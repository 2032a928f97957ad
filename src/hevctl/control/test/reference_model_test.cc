// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/reference_model.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hevctl::control {
namespace {

// Unit-step response of ωn²/(s² + 2ξωn s + ωn²) from rest (Ogata, "Modern Control
// Engineering", 5th ed., eqs 5-10 and 5-12).
double step_response(double zeta, double w, double t) {
  if (zeta < 1.0) {
    const double wd = w * std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-zeta * w * t) *
                     (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  }
  return 1.0 - (1.0 + w * t) * std::exp(-w * t);
}

// Unit-ramp response of ω²/(s + ω)² (ξ = 1) from rest, by partial fractions of
// ω²/(s²(s + ω)²) = 1/s² − (2/ω)/s + (2/ω)/(s + ω) + 1/(s + ω)².
double ramp_response_critical(double w, double t) {
  return t - 2.0 / w + (2.0 / w) * std::exp(-w * t) + t * std::exp(-w * t);
}

TEST(PaperReferenceModel, Table3Parameters) {
  // Table 3: RM-1 ξ = 0.7, ωn = 2; RM-2 ξ = 1, ωn = 2 (printed to these digits).
  const ReferenceModelSpec rm1 = paper_reference_model("RM-1");
  EXPECT_EQ(rm1.name, "rm1");
  EXPECT_NEAR(rm1.zeta, 0.7, 1e-12);
  EXPECT_NEAR(rm1.omega_n, 2.0, 1e-12);
  const ReferenceModelSpec rm2 = paper_reference_model("rm2");
  EXPECT_NEAR(rm2.zeta, 1.0, 1e-12);
  EXPECT_NEAR(rm2.omega_n, 2.0, 1e-12);
  const lti::TransferFunction g = reference_model_transfer_function(rm1);
  EXPECT_NEAR(g.dcgain(), 1.0, 1e-15);
  EXPECT_THROW(paper_reference_model("rm3"), std::invalid_argument);
}

TEST(ReferenceModel, RejectsBadSpec) {
  EXPECT_THROW(ReferenceModel({"x", 0.0, 2.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(ReferenceModel({"x", 0.7, -1.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(ReferenceModel({"x", 0.7, 2.0}, 0.0), std::invalid_argument);
  EXPECT_EQ(parse_reference_hold(to_string(ReferenceHold::kZeroOrder)), ReferenceHold::kZeroOrder);
  EXPECT_THROW(parse_reference_hold("tustin"), std::invalid_argument);
}

// The exact discretization reproduces the continuous step response at every sample (the ZOH
// of a step is exact): the error is the matrix exponential's rounding, ~1e-15 per step.
TEST(ReferenceModel, StepIsExactAtSamples) {
  for (const char* name : {"rm1", "rm2"}) {
    const ReferenceModelSpec spec = paper_reference_model(name);
    for (ReferenceHold hold : {ReferenceHold::kZeroOrder, ReferenceHold::kFirstOrder}) {
      ReferenceModel m(spec, 1e-3, hold);
      m.reset(0.0);
      double worst = 0.0;
      for (int k = 1; k <= 10000; ++k) {
        m.step(1.0, 0.0);
        worst = std::max(worst,
                         std::abs(m.output() - step_response(spec.zeta, spec.omega_n, 1e-3 * k)));
      }
      EXPECT_LT(worst, 1e-12) << name << " " << to_string(hold);
    }
  }
}

// First-order hold with the ramp's rate is exact for a ramp; the zero-order hold lags it by
// h/2 (its error tends to h/2 times the slope, 5e-4 here).
TEST(ReferenceModel, RampExactWithFirstOrderHold) {
  const ReferenceModelSpec spec = paper_reference_model("rm2");
  const double h = 1e-3;
  ReferenceModel foh(spec, h, ReferenceHold::kFirstOrder);
  ReferenceModel zoh(spec, h, ReferenceHold::kZeroOrder);
  foh.reset(0.0);
  zoh.reset(0.0);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = h * k;
    foh.step(t, 1.0);
    zoh.step(t, 1.0);
    worst = std::max(worst, std::abs(foh.output() - ramp_response_critical(2.0, t + h)));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(ramp_response_critical(2.0, 5.0) - zoh.output(), 0.5 * h, 1e-5);
  // ẏ_m and ÿ_m from the state agree with the ramp response's derivatives at t = 5 s.
  const double t = 5.0;
  EXPECT_NEAR(foh.rate(), 1.0 - 2.0 * std::exp(-2.0 * t) + std::exp(-2.0 * t) * (1.0 - 2.0 * t),
              1e-12);
  EXPECT_NEAR(foh.acceleration(t), std::exp(-2.0 * t) * (4.0 - 2.0 - 2.0 * (1.0 - 2.0 * t)), 1e-9);
}

TEST(ReferenceModel, ResetIsEquilibrium) {
  ReferenceModel m(paper_reference_model("rm1"), 1e-3);
  m.reset(20.0);
  for (int k = 0; k < 1000; ++k) m.step(20.0, 0.0);
  EXPECT_NEAR(m.output(), 20.0, 1e-12);
  EXPECT_NEAR(m.rate(), 0.0, 1e-12);
}

}  // namespace
}  // namespace hevctl::control
