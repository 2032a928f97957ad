// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/sm_mras.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/plant/paper_data.h"

namespace hevctl::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SmMrasOptions, PaperValues) {
  // data/paper.toml [sm_mras] (Section 6: k = 2·10¹⁰, M = 0.01) and eq (28).
  const SmMrasOptions o = paper_sm_mras_options("rm2");
  EXPECT_EQ(o.k, 2e10);
  EXPECT_EQ(o.hitting_gain, 0.01);
  EXPECT_EQ(o.reference_model.name, "rm2");
  ASSERT_EQ(o.model_denominator.size(), 6u);
  EXPECT_EQ(o.model_denominator[1], 691.7);
  EXPECT_EQ(o.model_denominator[5], 25.4);
  EXPECT_EQ(o.model_gain, 5e7);
  const SmMrasController c(o);
  EXPECT_EQ(c.f2(), 5e7);  // "the numerical value of f2": k1
  EXPECT_EQ(c.name(), "sm-mras");
}

TEST(SmMrasOptions, Validation) {
  SmMrasOptions o;
  o.k = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.switching = SwitchingFunction::kSaturation;
  EXPECT_THROW(validate(o), std::invalid_argument);  // φ = 0
  o.boundary_layer = 1.0;
  EXPECT_NO_THROW(validate(o));
  o.model_denominator = {2.0, 1.0};
  EXPECT_THROW(validate(o), std::invalid_argument);  // not monic
  o = {};
  o.f2 = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.u_min = 1.0;
  o.u_max = 0.0;
  EXPECT_THROW(SmMrasController{o}, std::invalid_argument);
  EXPECT_EQ(parse_switching_function("sat"), SwitchingFunction::kSaturation);
  EXPECT_EQ(parse_f1_terms("reference"), F1Terms::kReferenceOnly);
  EXPECT_THROW(parse_switching_function("tanh"), std::invalid_argument);
}

// A steady start (y = r = y0) is bumpless: y_e = 0, s = 0, sign(0) = 0, f1 = 0.
TEST(SmMrasController, BumplessSteadyStart) {
  SmMrasController c(paper_sm_mras_options("rm1"));
  c.reset({0.0, 20.0, 20.0, 0.3, true});
  EXPECT_EQ(c.update({0.0, 20.0, 20.0, 0.0}), 0.3);
  EXPECT_EQ(c.update({1e-3, 20.0, 20.0, 0.0}), 0.3);
  const Diagnostics d = c.diagnostics();
  EXPECT_EQ(d.adaptation_error, 0.0);
  EXPECT_EQ(d.sliding_variable, 0.0);
  EXPECT_EQ(d.model_output, 20.0);
  EXPECT_THROW(c.update({0.0, std::nan(""), 20.0}), std::invalid_argument);
  EXPECT_THROW(c.reset({0.0, 20.0, 20.0, 2.0, true}), std::invalid_argument);  // > π/2
}

// A first-order plant ẏ = −a y + k1 u: the design model (35) with n = 1, for which eq (43) is
// exact (f1 = ẏ_m + a y, f2 = k1 is the operator itself), so the paper's derivation holds
// literally. From an initial error y_e(0) = e0 < 0, s(0) = e0, and with the exact u_eq
// ṡ = −f2 M sign(s) (eq 44): the reaching phase lasts t_r = |e0|/(f2 M), during which
// ẏ_e + k y_e = f2 M gives y_e(t) = c + (e0 − c) e^{−kt}, c = f2 M/k; on the surface s = 0,
// ẏ_e = −k y_e (eq 39): y_e(t) = y_e(t_r) e^{−k (t − t_r)}.
struct FirstOrderLoop {
  double a = 1.0;
  double k1 = 2.0;
  double h = 1e-3;
  double y = 0.0;
  std::vector<double> t, e, u, s;

  void run(SmMrasController& c, double y_start, double r, double t_end) {
    c.reset({0.0, r, 0.0, 0.0, false});
    y = y_start;
    const double phi = std::exp(-a * h);
    const long n = std::lround(t_end / h);
    for (long k = 0; k <= n; ++k) {
      const double tk = h * static_cast<double>(k);
      const double uk = c.update({tk, r, y, 0.0});
      t.push_back(tk);
      e.push_back(c.diagnostics().adaptation_error);
      s.push_back(c.diagnostics().sliding_variable);
      u.push_back(uk);
      y = phi * y + (1.0 - phi) * k1 / a * uk;  // exact ZOH step
    }
  }
};

SmMrasOptions first_order_options(double k, double m) {
  SmMrasOptions o;
  o.reference_model = {"test", 1.0, 4.0};
  o.k = k;
  o.hitting_gain = m;
  o.model_denominator = {1.0, 1.0};
  o.model_gain = 2.0;
  o.u_min = -kInf;
  o.u_max = kInf;
  return o;
}

TEST(SmMrasController, ErrorDecaysAsTheSlidingSurfacePredicts) {
  const double k = 5.0;
  const double m = 0.5;
  SmMrasController c(first_order_options(k, m));
  FirstOrderLoop loop;
  const double e0 = -0.5;  // plant starts 0.5 above the model (y_m(0) = 0)
  loop.run(c, 0.5, 1.0, 3.0);
  const double f2 = 2.0;
  const double cst = f2 * m / k;
  const double t_r = std::abs(e0) / (f2 * m);
  const double e_r = cst + (e0 - cst) * std::exp(-k * t_r);
  double worst = 0.0;
  for (std::size_t i = 0; i < loop.t.size(); ++i) {
    const double t = loop.t[i];
    const double predicted =
        t < t_r ? cst + (e0 - cst) * std::exp(-k * t) : e_r * std::exp(-k * (t - t_r));
    worst = std::max(worst, std::abs(loop.e[i] - predicted));
  }
  // The sampled law switches once per sample around s = 0: |s| stays within f2 M h (1e-3),
  // and the held u_eq adds O(h) to the reaching time; both give y_e errors of order f2 M h.
  EXPECT_LT(worst, 3.0 * f2 * m * loop.h);
  // On the surface the error is 0.2·|e_r| or less after 1/k... and at t = 3 s it has decayed.
  EXPECT_LT(std::abs(loop.e.back()), 2.0 * f2 * m * loop.h);
}

// Chattering: with sign(s) the control jumps by up to 2M from sample to sample on the
// surface; with a boundary layer wider than the band the sampled law reaches (|s| <= f2 M h)
// it is continuous and the jumps vanish.
TEST(SmMrasController, BoundaryLayerShrinksChattering) {
  auto chatter = [](const FirstOrderLoop& loop) {
    double worst = 0.0;
    for (std::size_t i = 2000; i + 1 < loop.u.size(); ++i) {
      worst = std::max(worst, std::abs(loop.u[i + 1] - loop.u[i]));
    }
    return worst;
  };
  SmMrasOptions o = first_order_options(5.0, 0.5);
  SmMrasController sign_law(o);
  FirstOrderLoop a;
  a.run(sign_law, 0.5, 1.0, 4.0);
  o.switching = SwitchingFunction::kSaturation;
  o.boundary_layer = 0.01;  // 10 × f2 M h
  SmMrasController sat_law(o);
  FirstOrderLoop b;
  b.run(sat_law, 0.5, 1.0, 4.0);
  const double sign_chatter = chatter(a);
  const double sat_chatter = chatter(b);
  EXPECT_GT(sign_chatter, 0.5);  // jumps of order 2M = 1
  EXPECT_LT(sat_chatter, 0.05 * sign_chatter);
  // Both still track: the error settles within the layer's band.
  EXPECT_LT(std::abs(b.e.back()), 0.01);
}

// The fifth-order nominal linear plant of eq (28), V/E_a = k1/den(s), driven by the SM-MRAS
// with the paper's design model (f1 in full, f2 = k1, sign switching) and a resolvable k: y
// tracks y_m through a 20 → 32 m/s ramp of the drive-profile kind.
Eigen::MatrixXd companion(const std::vector<double>& den) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) a(n - 1, j) = -den[static_cast<std::size_t>(n - j)];
  return a;
}

struct LinearPlant {
  Eigen::MatrixXd phi;
  Eigen::VectorXd gamma;
  Eigen::VectorXd x;
  double k1;
  LinearPlant(const std::vector<double>& den, double gain, double h) : k1(gain) {
    const int n = static_cast<int>(den.size()) - 1;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = companion(den);
    m(n - 1, n) = 1.0;
    const Eigen::MatrixXd e = (m * h).exp();
    phi = e.topLeftCorner(n, n);
    gamma = e.block(0, n, n, 1);
    x = Eigen::VectorXd::Zero(n);
  }
  double output() const { return k1 * x(0); }
  void step(double u) { x = phi * x + gamma * u; }
};

// On eq (28) itself the derivation does not hold: s = y_e + k∫y_e has relative degree 5 with
// respect to u (f2 = k1/p⁴ is an operator, not a number), so u_eq does not cancel ṡ and the
// sign term cannot enforce s = 0. With the paper's numbers k/f2 = 400 V per m/s on a plant
// whose DC gain is k1/a0 ≈ 2·10⁶ m/s per V, the loop is unstable and the output runs away
// to the ±12 V armature limit (documented in docs/sm_mras.md; the cascade of Fig. 3 is what
// hevctl runs). This test pins that diagnosis.
TEST(SmMrasController, FifthOrderNominalPlantIsNotSliding) {
  SmMrasOptions o = paper_sm_mras_options("rm1");
  o.u_min = -12.0;
  o.u_max = 12.0;
  LinearPlant plant(o.model_denominator, o.model_gain, o.sample_period);
  SmMrasController c(o);
  c.reset({0.0, 0.0, 0.0, 0.0, false});
  const double h = o.sample_period;
  double worst = 0.0;
  long saturated = 0;
  for (long k = 0; k <= 5000; ++k) {
    const double t = h * static_cast<double>(k);
    const double r = t < 1.0 ? 0.0 : 1.0;
    const double u = c.update({t, r, plant.output(), 0.0});
    worst = std::max(worst, std::abs(c.diagnostics().adaptation_error));
    if (c.diagnostics().saturated) ++saturated;
    plant.step(u);
  }
  EXPECT_GT(worst, 100.0);         // no tracking: |y_e| grows far beyond the 1 m/s step
  EXPECT_GT(saturated, 5000 / 2);  // the output sits at ±12 V most of the time
}

TEST(AdaptationErrorIntegrals, KnownSignals) {
  // A linear e over one interval is integrated exactly: e = t − 1 on [0, 3] crosses at t = 1;
  // ∫|e| = 1/2 + 2 = 2.5, ∫e² = ((t − 1)³/3)|₀³ = 3.
  AdaptationErrorIntegrals lin;
  lin.add(0.0, -1.0);
  lin.add(3.0, 2.0);
  EXPECT_NEAR(lin.iaae(), 2.5, 1e-15);
  EXPECT_NEAR(lin.isae(), 3.0, 1e-15);
  EXPECT_EQ(lin.max_abs(), 2.0);
  // e = sin t on [0, 2π]: ∫|e| = 4, ∫e² = π; the trapezoid-type rule errs by O(h²):
  // h = 2π/1000 gives ~(h²/12)·4 ≈ 1.3e-5.
  AdaptationErrorIntegrals s;
  const int n = 1000;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    s.add(t, std::sin(t));
  }
  EXPECT_NEAR(s.iaae(), 4.0, 3e-5);
  EXPECT_NEAR(s.isae(), std::numbers::pi, 3e-5);
  EXPECT_THROW(s.add(0.0, 1.0), std::invalid_argument);  // time going back
}

// The per-sample quadrature (h = 1 ms) against the same run's y_e evaluated 100 times per
// sample (the plant and the reference model stepped exactly between samples under the held u
// and the ramp-held r): the difference is the O(h²) quadrature error.
TEST(AdaptationErrorIntegrals, PerSampleMatchesFinerEvaluation) {
  SmMrasOptions o = first_order_options(5.0, 0.5);
  o.switching = SwitchingFunction::kSaturation;
  o.boundary_layer = 0.05;
  SmMrasController c(o);
  const double h = 1e-3;
  const int sub = 100;
  const double a = 1.0;
  const double k1 = 2.0;
  ReferenceModel fine_model(o.reference_model, h / sub);
  c.reset({0.0, 0.0, 0.0, 0.0, false});
  fine_model.reset(0.0);
  double y = 0.3;
  const double phi = std::exp(-a * h / sub);
  AdaptationErrorIntegrals coarse;
  AdaptationErrorIntegrals fine;
  for (long k = 0; k <= 4000; ++k) {
    const double t = h * static_cast<double>(k);
    const double r = std::sin(2.0 * t);
    const double rate = 2.0 * std::cos(2.0 * t);
    const double u = c.update({t, r, y, rate});
    coarse.add(t, c.diagnostics().adaptation_error);
    if (k == 4000) {
      fine.add(t, fine_model.output() - y);
      break;
    }
    for (int j = 0; j < sub; ++j) {
      const double tau = h * j / sub;
      fine.add(t + tau, fine_model.output() - y);
      fine_model.step(r + rate * tau, rate);
      y = phi * y + (1.0 - phi) * k1 / a * u;
    }
  }
  EXPECT_NEAR(coarse.iaae(), fine.iaae(), 1e-4 * fine.iaae());
  EXPECT_NEAR(coarse.isae(), fine.isae(), 1e-4 * fine.isae());
}

TEST(SmMrasController, CloneKeepsState) {
  SmMrasController c(first_order_options(5.0, 0.5));
  c.reset({0.0, 1.0, 0.0, 0.0, false});
  c.update({0.0, 1.0, 0.2, 0.0});
  const std::unique_ptr<Controller> copy = c.clone();
  EXPECT_EQ(copy->update({1e-3, 1.0, 0.2, 0.0}), c.update({1e-3, 1.0, 0.2, 0.0}));
}

}  // namespace
}  // namespace hevctl::control
