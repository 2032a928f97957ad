// SPDX-License-Identifier: GPL-3.0-or-later
// The realizations of codegen (realization.h) and the kernels that mirror the generated C
// (kernel.h), against hevctl's own controllers (control::LtiController, PidController) and
// analytic transfer functions.
#include "hevctl/codegen/realization.h"

#include <cmath>
#include <complex>
#include <ostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/codegen/c_writer.h"
#include "hevctl/codegen/kernel.h"
#include "hevctl/codegen/module.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/test_support/test_name.h"

namespace hevctl::codegen {
namespace {

using Complex = std::complex<double>;

lti::DiscreteStateSpace c_hinf_at_1khz() {
  const lti::StateSpace law = lti::balanced_realization(plant::paper_transfer_function("C_hinf"));
  return lti::c2d(law, 1e-3, {});
}

// Every candidate realizes the same law: its response on the unit circle and inside it equals
// the state space's to the conditioning of the transformation.
TEST(Realization, EveryCandidateRealizesTheSameLaw) {
  const lti::DiscreteStateSpace law = c_hinf_at_1khz();
  const Realization reference = state_space_realization(law);
  for (const Realization& r : {modal_realization(law), sos_realization(law)}) {
    EXPECT_EQ(r.nstates(), 7) << to_string(r.kind);
    for (const Complex z : {Complex(1.0, 0.0), Complex(0.0, 1.0), Complex(-1.0, 0.0),
                            std::polar(1.0, 0.01), std::polar(0.5, 2.0)}) {
      const Complex h = reference.response(z);
      EXPECT_LT(std::abs(r.response(z) - h), 1e-7 * std::abs(h)) << to_string(r.kind) << " " << z;
    }
    EXPECT_NEAR(r.feedthrough(), law.d()(0, 0), 1e-9) << to_string(r.kind);
  }
}

TEST(Realization, ModalFormIsBlockDiagonalWithThePoles) {
  const lti::DiscreteStateSpace law = c_hinf_at_1khz();
  const Realization m = modal_realization(law);
  // C_hinf's poles at 1 kHz: five real ones and one pair (0.9861 ± 0.0184j).
  int off_block = 0;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      if (std::abs(i - j) > 1 && m.a(i, j) != 0.0) ++off_block;
  EXPECT_EQ(off_block, 0);
  const std::vector<Complex> poles = law.poles();
  const Eigen::VectorXcd modal_poles = m.a.eigenvalues();
  for (const Complex p : poles) {
    double nearest = 1.0;
    for (Eigen::Index k = 0; k < modal_poles.size(); ++k)
      nearest = std::min(nearest, std::abs(modal_poles(k) - p));
    EXPECT_LT(nearest, 1e-12) << p;
  }
}

TEST(Realization, SectionsOfAKnownFactorization) {
  // H(z) = 2 (z − 0.5) / ((z − 0.9)(z − 0.8)): one section, b = 2 [0, 1, −0.5] (one delay for
  // the missing zero), a = [−1.7, 0.72].
  const lti::TransferFunction g = lti::TransferFunction::parse("2(s-0.5)/((s-0.9)(s-0.8))");
  const lti::StateSpace ss = lti::ss(g);
  const lti::DiscreteStateSpace law(ss.a(), ss.b(), ss.c(), ss.d(), 0.1);
  const Realization r = sos_realization(law);
  ASSERT_EQ(r.sections.size(), 1u);
  const Section& s = r.sections[0];
  EXPECT_NEAR(s.a1, -1.7, 1e-12);
  EXPECT_NEAR(s.a2, 0.72, 1e-12);
  EXPECT_NEAR(r.gain * s.b0, 0.0, 1e-12);
  EXPECT_NEAR(r.gain * s.b1, 2.0, 1e-12);
  EXPECT_NEAR(r.gain * s.b2, -1.0, 1e-12);
}

TEST(Realization, DoublePrecisionKeepsTheStateSpaceAndFloatMeasuresAll) {
  const lti::DiscreteStateSpace law = c_hinf_at_1khz();
  const RealizationChoice d = choose_realization(law, Precision::kDouble);
  EXPECT_EQ(d.chosen.kind, RealizationKind::kStateSpace);
  ASSERT_EQ(d.candidates.size(), 3u);
  EXPECT_EQ(d.candidates[0].relative_error, 0.0);  // the reference itself
  const RealizationChoice f = choose_realization(law, Precision::kFloat);
  for (const Sensitivity& s : f.candidates) {
    EXPECT_TRUE(s.available);
    // Rounding to float moves every realization's response by more than float's unit
    // roundoff (5.96e-8) and, for this law, by less than 1 %.
    EXPECT_GT(s.relative_error, 6e-8) << to_string(s.kind);
    EXPECT_LT(s.relative_error, 1e-2) << to_string(s.kind);
  }
  // Direct-form sections with poles at 0.99999 and 0.999 are the most sensitive (Franklin,
  // Powell & Workman, "Digital Control of Dynamic Systems", 3rd ed., §13.5): the choice never
  // falls on them here.
  EXPECT_GT(f.candidates[2].relative_error, 10.0 * f.candidates[0].relative_error);
  EXPECT_NE(f.chosen.kind, RealizationKind::kSos);
  const RealizationChoice forced =
      choose_realization(law, Precision::kFloat, RealizationKind::kSos);
  EXPECT_EQ(forced.chosen.kind, RealizationKind::kSos);
}

TEST(Realization, AStaticGainHasOnlyTheStateSpace) {
  const lti::DiscreteStateSpace law(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1),
                                    Eigen::MatrixXd(1, 0), Eigen::MatrixXd::Constant(1, 1, 1e-4),
                                    1e-3);
  const RealizationChoice c = choose_realization(law, Precision::kFloat);
  EXPECT_EQ(c.chosen.kind, RealizationKind::kStateSpace);
  EXPECT_EQ(c.candidates.size(), 1u);
  EXPECT_THROW(sos_realization(law), std::domain_error);
}

std::vector<double> random_errors(int n, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  std::vector<double> e(static_cast<std::size_t>(n));
  double drift = 0.0;
  for (double& x : e) {
    drift += normal(rng) * 0.1;
    x = drift + normal(rng);
  }
  return e;
}

struct AntiWindupCase {
  control::LtiAntiWindup anti_windup;
  const char* name;
};
// ctest names show the case's name, not a byte dump of the struct.
void PrintTo(const AntiWindupCase& c, std::ostream* os) { *os << c.name; }

class LtiKernelTest : public testing::TestWithParam<AntiWindupCase> {};

// The double kernel of the state-space realization is LtiController::update, saturation and
// anti-windup included: the same operations up to the order of Eigen's sums (1e-15 relative).
// The modal and SOS kernels realize the same law to their transformation's conditioning.
TEST_P(LtiKernelTest, DoubleKernelsFollowTheController) {
  control::LtiControllerParameters p;
  // A lead-lag PI-like law that saturates: 2 (s + 0.5)(s + 3) / ((s + 0.01)(s + 20)).
  p.law = lti::balanced_realization(lti::TransferFunction::parse("2(s+0.5)(s+3)/((s+0.01)(s+20))"));
  p.sample_period = 1e-3;
  p.u_min = -1.5;
  p.u_max = 2.0;
  p.anti_windup = GetParam().anti_windup;
  const control::LtiController controller(p);
  for (const RealizationKind kind :
       {RealizationKind::kStateSpace, RealizationKind::kModal, RealizationKind::kSos}) {
    const RealizationChoice choice =
        choose_realization(controller.discrete(), Precision::kDouble, kind);
    const LtiModule m = lti_module(controller, choice.chosen);
    LtiKernel<double> kernel(m);
    control::LtiController c = controller;
    c.reset({0.0, 0.0, 0.0, 0.25, true});
    kernel.init(0.25);
    const std::vector<double> e = random_errors(4000, 0.6, 7);
    double worst = 0.0;
    long saturated = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      const double u = c.update({static_cast<double>(k) * 1e-3, e[k], 0.0});
      saturated += c.diagnostics().saturated ? 1 : 0;
      worst = std::max(worst, std::abs(kernel.step(e[k]) - u));
    }
    EXPECT_GT(saturated, 100) << "the case must exercise the limits";
    const double tolerance = kind == RealizationKind::kStateSpace ? 1e-13 : 1e-9;
    EXPECT_LT(worst, tolerance) << to_string(kind) << ", " << GetParam().name;
  }
}

INSTANTIATE_TEST_SUITE_P(AntiWindup, LtiKernelTest,
                         testing::Values(AntiWindupCase{control::LtiAntiWindup::kNone, "none"},
                                         AntiWindupCase{control::LtiAntiWindup::kHanus, "hanus"},
                                         AntiWindupCase{control::LtiAntiWindup::kClamping,
                                                        "clamping"}),
                         test_support::ParamName<&AntiWindupCase::name>());

// The PID kernel performs PidController::update's operations exactly: bit for bit, for every
// discretization and anti-windup.
TEST(PidKernel, BitForBitWithThePidController) {
  using control::AntiWindup;
  using control::Discretization;
  int cases = 0;
  for (const Discretization integral :
       {Discretization::kForwardEuler, Discretization::kBackwardEuler, Discretization::kTustin}) {
    for (const Discretization derivative : {Discretization::kBackwardEuler, Discretization::kTustin,
                                            Discretization::kZeroOrderHold}) {
      for (const AntiWindup aw :
           {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
        control::PidParameters p;
        p.gains = {9.0, 0.1, 0.3};
        p.sample_period = 1e-3;
        p.u_min = 0.0;
        p.u_max = 1.5707963267948966;
        p.anti_windup = aw;
        p.integral_method = integral;
        p.derivative_method = derivative;
        control::PidController c(p);
        PidKernel<double> kernel(pid_module(c));
        c.reset({0.0, 0.0, 0.0, 0.4, true});
        kernel.init(0.4);
        const std::vector<double> e = random_errors(3000, 0.05, 11);
        for (std::size_t k = 0; k < e.size(); ++k) {
          const double u = c.update({static_cast<double>(k) * 1e-3, e[k], 0.0});
          ASSERT_EQ(kernel.step(e[k]), u) << k << " " << to_string(integral) << "/"
                                          << to_string(derivative) << "/" << to_string(aw);
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 27);
}

TEST(PidModule, RefusesSetpointWeights) {
  control::PidParameters p;
  p.gains = {1.0, 1.0, 0.0};
  p.setpoint_weight_b = 0.5;
  EXPECT_THROW(pid_module(control::PidController(p)), std::invalid_argument);
}

TEST(CWriter, LiteralsReadBackExactly) {
  for (const double x : {0.1, -2.0, 1e-300, 6.815929244308183e-05, 12.0, 0.0, 1.0 / 3.0}) {
    const std::string d = c_literal(x, Precision::kDouble);
    EXPECT_EQ(std::stod(d), x) << d;
    EXPECT_NE(d.find_first_of(".e"), std::string::npos) << d;
    std::string f = c_literal(x, Precision::kFloat);
    ASSERT_EQ(f.back(), 'f') << f;
    f.pop_back();
    EXPECT_EQ(std::stof(f), static_cast<float>(x)) << f;
  }
  EXPECT_EQ(c_literal(12.0, Precision::kDouble), "12.0");
  EXPECT_EQ(c_literal(12.0, Precision::kFloat), "12.0f");
}

TEST(CWriter, Names) {
  EXPECT_TRUE(is_valid_c_name("hevctl_controller"));
  EXPECT_TRUE(is_valid_c_name("C1"));
  for (const char* bad : {"", "1abc", "_x", "a-b", "double", "while", "x y"})
    EXPECT_FALSE(is_valid_c_name(bad)) << bad;
  EXPECT_THROW(write_c(PidModule{}, Precision::kDouble, "static", {}), std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::codegen
