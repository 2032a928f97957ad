// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/hinf.h"

#include <cmath>
#include <complex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/lti/norms.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/test_support/linear_algebra.h"
#include "hevctl/test_support/source_tree.h"

namespace hevctl::robust {
namespace {

using lti::TransferFunction;

// The paper's problem, eqs (28) and (55) as printed (data/paper.toml holds the same numbers;
// the robust module does not link plant, so they are written out here).
TransferFunction paper_plant() {
  return TransferFunction::parse("5e7/(s^5 + 691.7s^4 + 1.95e4s^3 + 6.17e4s^2 + 5.08e4s + 25.4)");
}
MixsynWeights paper_weights() {
  return {TransferFunction::parse("2/(s^2 + s + 0.01)"), TransferFunction::parse("5"),
          TransferFunction::parse("(100s + 1)/(s + 100)")};
}
// Eq (56) as printed.
TransferFunction paper_controller() {
  return TransferFunction::parse(
      "(0.23s^7 + 183.7s^6 + 2.1e4s^5 + 5e5s^4 + 2.1e6s^3 + 3.1e6s^2 + 1.53e6s + 770.2)/"
      "(s^7 + 824.4s^6 + 1.15e5s^5 + 5.16e6s^4 + 1.12e8s^3 + 1.23e9s^2 + 1.13e9s + 1.13e7)");
}

const nlohmann::json& octave_reference() {
  return test_support::reference_json("tools/reference/hinf_reference.json");
}

double grid_peak(const lti::StateSpace& sys, double w_lo, double w_hi, int points) {
  double best = 0.0;
  for (int i = 0; i <= points; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / points);
    const Eigen::MatrixXcd h = sys(std::complex<double>(0.0, w));
    best = std::max(best, test_support::largest_singular_value(h));
  }
  return best;
}

TEST(Augw, ChannelsAreW1SandW2KSandW3T) {
  // Closing the augmented plant with a controller K must give [W1 S; W2 K S; W3 T] with
  // S = 1/(1 + G K), T = G K S, evaluated here by transfer-function algebra at a few s.
  const TransferFunction g = paper_plant();
  const MixsynWeights w = paper_weights();
  const TransferFunction k = paper_controller();
  const AugmentedPlant aug = augw(g, w);
  ASSERT_EQ(aug.nz, 3);
  EXPECT_EQ(aug.p.nstates(), 5 + 2 + 0 + 1);
  const lti::StateSpace closed = lti::lft(aug.p, lti::ss(k), 1, 1);
  for (double wv : {1e-3, 0.1, 1.0, 7.0, 300.0}) {
    const std::complex<double> s(0.0, wv);
    const std::complex<double> gs = g(s);
    const std::complex<double> ks = k(s);
    const std::complex<double> sens = 1.0 / (1.0 + gs * ks);
    const Eigen::MatrixXcd h = closed(s);
    EXPECT_LT(std::abs(h(0, 0) - (*w.w1)(s)*sens), 1e-8 * std::abs((*w.w1)(s)*sens)) << wv;
    EXPECT_LT(std::abs(h(1, 0) - (*w.w2)(s)*ks * sens), 1e-8 * std::abs((*w.w2)(s)*ks * sens));
    EXPECT_LT(std::abs(h(2, 0) - (*w.w3)(s)*gs * ks * sens),
              1e-8 * std::abs((*w.w3)(s)*gs * ks * sens));
  }
  EXPECT_EQ(aug.z_names, (std::vector<std::string>{"W1S", "W2KS", "W3T"}));
}

TEST(Augw, RejectsImproperAndEmpty) {
  EXPECT_THROW(augw(paper_plant(), MixsynWeights{}), std::invalid_argument);
  MixsynWeights w = paper_weights();
  w.w1 = TransferFunction::parse("s^2 + 1");
  EXPECT_THROW(augw(paper_plant(), w), std::invalid_argument);
}

TEST(Hinfopt, ReproducesThePapersTrace) {
  // Section 5.1: "Iteration 7 out of 9 gives the best answer under the tolerance of 0.0100,
  // which has ϑ = 0.76563" — MATLAB's legacy hinfopt bisecting ϑ on [0, 1] from ϑ = 1.
  const HinfoptResult r = hinfopt(paper_plant(), paper_weights());
  ASSERT_EQ(r.status, HinfStatus::kOk) << r.message;
  const double expected[] = {1.0,     0.5,      0.75,      0.875,     0.8125,
                             0.78125, 0.765625, 0.7734375, 0.76953125};
  const bool feasible[] = {false, true, true, false, false, false, true, false, false};
  ASSERT_EQ(r.iterations.size(), 9U);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(r.iterations[i].vartheta, expected[i]) << i;
    EXPECT_EQ(r.iterations[i].feasible, feasible[i]) << i;
  }
  EXPECT_EQ(r.best_iteration, 7);
  EXPECT_NEAR(r.vartheta, 0.76563, 0.000005 + 1e-12);  // the paper's printed 5 decimals
  // Certificate, independent of SB10FD: stable, and ‖M‖∞ ≤ 1/ϑ.
  EXPECT_TRUE(r.certificate.closed_loop_stable);
  EXPECT_LE(r.certificate.closed_loop_norm, (1.0 / r.vartheta) * (1.0 + 1e-6));
  ASSERT_EQ(r.certificate.channel_norms.size(), 3U);
  for (double c : r.certificate.channel_norms)
    EXPECT_LE(c, r.certificate.closed_loop_norm * (1 + 1e-9));
  EXPECT_EQ(r.controller.nstates(), 8);  // the augmented plant's order (the paper prints 7)
}

TEST(Mixsyn, GammaIsCertifiedAndNearOptimal) {
  HinfOptions options;
  options.tol = 1e-4;
  const HinfResult r = mixsyn(paper_plant(), paper_weights(), options);
  ASSERT_EQ(r.status, HinfStatus::kOk) << r.message;
  EXPECT_TRUE(r.certificate.closed_loop_stable);
  EXPECT_LE(r.certificate.closed_loop_norm, r.gamma * (1.0 + options.tol));
  // Near-optimal: no admissible controller 2·tol below.
  const AugmentedPlant aug = augw(paper_plant(), paper_weights());
  EXPECT_FALSE(hinf_at_gamma(aug.p, 1, 1, r.gamma * (1.0 - 2.0 * options.tol)).feasible);
  // Octave's mixsyn (tools/reference/hinf_reference.m) stops at a suboptimal γ above ours.
  const nlohmann::json& ref = octave_reference();
  const double octave_gamma = ref.at("mixsyn_gamma").get<double>();
  EXPECT_LE(r.gamma, octave_gamma);
  EXPECT_NEAR(r.gamma, octave_gamma, 0.005 * octave_gamma);
  // And 1/ϑ of the hinfopt emulation brackets it to its 1 % tolerance.
  EXPECT_NEAR(r.gamma, 1.0 / 0.765625, 0.01 * r.gamma);
  // Every iterate is recorded; the feasible ones never drop below the final γ.
  for (const GammaTrial& t : r.iterations) {
    if (t.feasible) {
      EXPECT_GE(t.gamma, r.gamma * (1.0 - 1e-12));
    }
  }
  // The bisection starts from the doubling's bracket [1, 2] (γ = 1 infeasible, 2 feasible),
  // not from [0, 2]: 2 + 13 trials to 1e-4, one pass (the final candidate passed the
  // bounded-real test, so no second pass with the test on every trial).
  ASSERT_GE(r.iterations.size(), 3U);
  EXPECT_EQ(r.iterations[0].gamma, 1.0);
  EXPECT_FALSE(r.iterations[0].feasible);
  EXPECT_EQ(r.iterations[1].gamma, 2.0);
  EXPECT_TRUE(r.iterations[1].feasible);
  EXPECT_EQ(r.iterations[2].gamma, 1.5);
  EXPECT_EQ(r.iterations.size(), 15U);
}

TEST(Mixsyn, GammaGrowsWithTheWeights) {
  HinfOptions options;
  options.tol = 1e-3;
  MixsynWeights heavier = paper_weights();
  heavier.w1 = TransferFunction::parse("4/(s^2 + s + 0.01)");
  const HinfResult base = mixsyn(paper_plant(), paper_weights(), options);
  const HinfResult more = mixsyn(paper_plant(), heavier, options);
  ASSERT_EQ(base.status, HinfStatus::kOk);
  ASSERT_EQ(more.status, HinfStatus::kOk);
  EXPECT_GT(more.gamma, base.gamma);
}

TEST(Mixsyn, PapersControllerMissesItsClaimedBound) {
  // Eq (56) in the loop of eq (55): its norm is 1.48985 (Octave,
  // tools/reference/hinf_reference.json), above the 1/ϑ = 1.306 the paper's ϑ implies.
  const AugmentedPlant aug = augw(paper_plant(), paper_weights());
  const HinfCertificate c = certify(aug.p, lti::ss(paper_controller()), 1, 1, aug.nz);
  const nlohmann::json& ref = octave_reference();
  EXPECT_TRUE(c.closed_loop_stable);
  EXPECT_NEAR(c.closed_loop_norm, ref.at("eq56_closed_loop_norm").get<double>(), 1e-4);
  EXPECT_NEAR(c.channel_norms[0], ref.at("eq56_channel_norms")[0].get<double>(), 1e-4);
  EXPECT_NEAR(c.channel_norms[1], ref.at("eq56_channel_norms")[1].get<double>(), 1e-4);
  EXPECT_GT(c.closed_loop_norm, 1.0 / 0.76563);
}

TEST(Hinfsyn, NamesTheAssumptionThatFails) {
  // W1 = 1/s puts an integrator on the imaginary axis: assumption A3/A4 fails for every γ.
  MixsynWeights w = paper_weights();
  w.w1 = TransferFunction::parse("1/s");
  const HinfResult r = mixsyn(paper_plant(), w);
  EXPECT_EQ(r.status, HinfStatus::kAssumptionFailed);
  EXPECT_NE(r.message.find("epsilon"), std::string::npos) << r.message;
  EXPECT_TRUE(r.controller.nstates() == 0);
  // Only W1: the control input reaches no weighted output directly (D12 = 0).
  const HinfResult d12 = mixsyn(paper_plant(), MixsynWeights{paper_weights().w1, {}, {}});
  EXPECT_EQ(d12.status, HinfStatus::kAssumptionFailed);
  EXPECT_NE(d12.message.find("D12"), std::string::npos) << d12.message;
}

TEST(Hinfsyn, RejectsBadOptions) {
  const AugmentedPlant aug = augw(paper_plant(), paper_weights());
  HinfOptions bad;
  bad.tol = 0.0;
  EXPECT_THROW(hinfsyn(aug.p, 1, 1, bad), std::invalid_argument);
  EXPECT_THROW(hinfsyn(aug.p, 0, 1), std::invalid_argument);
  EXPECT_THROW(hinf_at_gamma(aug.p, 1, 1, -1.0), std::invalid_argument);
}

TEST(HinfNorm, BoundedRealTestAndIllConditionedLoops) {
  // 1/(s + 1): ‖·‖∞ = 1 (analytic, at ω = 0).
  const lti::StateSpace first = lti::ss(TransferFunction::parse("1/(s + 1)"));
  EXPECT_TRUE(lti::hinf_norm_below(first, 1.001));
  EXPECT_FALSE(lti::hinf_norm_below(first, 0.999));
  // 1/(s^2 + 0.1 s + 1): peak 1/(2ζ√(1−ζ²)) = 10.0125 at ζ = 0.05 (second-order resonance).
  const lti::StateSpace reson = lti::ss(TransferFunction::parse("1/(s^2 + 0.1s + 1)"));
  EXPECT_TRUE(lti::hinf_norm_below(reson, 10.02));
  EXPECT_FALSE(lti::hinf_norm_below(reson, 10.0));
  // A near-optimal H∞ loop (poles from -5e-4 to -1e4): AB13DD alone reported 6.7 here,
  // a level σ_max never reaches; hinf_norm must agree with a dense grid.
  const AugmentedPlant aug = augw(paper_plant(), paper_weights());
  const GammaTrial t = hinf_at_gamma(aug.p, 1, 1, 1.3014);
  ASSERT_TRUE(t.feasible) << to_string(t.info);
  const lti::StateSpace closed = lti::lft(aug.p, t.controller, 1, 1);
  const double grid = grid_peak(closed, 1e-6, 1e6, 60000);
  EXPECT_NEAR(lti::hinf_norm(closed).value, grid, 1e-5 * grid);
  EXPECT_LE(grid, 1.3014 * (1.0 + 1e-6));
}

}  // namespace
}  // namespace hevctl::robust
