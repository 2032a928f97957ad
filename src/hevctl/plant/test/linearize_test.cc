// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/linearize.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/plant/paper_data.h"
#include "hevctl/plant/paper_models.h"
#include "hevctl/plant/test/printed_digits.h"

namespace hevctl::plant {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

using testing::Comparison;

// Compares `g` with the published transfer function `name`, both polynomials divided by the
// leading coefficient of the denominator first: the published ones are monic.
Comparison compare_with_paper(const lti::TransferFunction& g, const std::string& name) {
  const double scale = g.den().leading();
  std::vector<double> num = g.num().coefficients(), den = g.den().coefficients();
  for (double& x : num) x /= scale;
  for (double& x : den) x /= scale;
  return testing::compare_with_paper(num, den, name);
}

using Indices = std::vector<int>;

// Eq (16)'s structure with the spring stiffness k (N m/rad) as a parameter: eliminating i_a
// from eqs (5)–(6) linearized with dT/dθ = k gives
//   θ/E_a = (N K_t/(L_a J)) / (s³ + (R_a J + B L_a)/(L_a J) s² + (R_a B + N² K_t K_b + k L_a)/(L_a
//   J) s
//                              + k R_a/(L_a J)).
// Eq (16) is k = 2 K_sp; the nonlinear model's Jacobian is k = K_sp + dT_a/dθ.
lti::TransferFunction throttle_tf_with_stiffness(const Parameters& p, double j, double b,
                                                 double k) {
  const double lj = p.L_a * j;
  return lti::TransferFunction(
      lti::Polynomial{p.N * p.K_t / lj},
      lti::Polynomial{1.0, (p.R_a * j + b * p.L_a) / lj,
                      (p.R_a * b + p.N * p.N * p.K_t * p.K_b + k * p.L_a) / lj, k * p.R_a / lj});
}

void expect_same_tf(const lti::TransferFunction& a, const lti::TransferFunction& b, double rel) {
  const lti::TransferFunction an = a.normalized(), bn = b.normalized();
  ASSERT_EQ(an.num().degree(), bn.num().degree()) << an.to_string() << " vs " << bn.to_string();
  ASSERT_EQ(an.den().degree(), bn.den().degree()) << an.to_string() << " vs " << bn.to_string();
  for (int k = 0; k <= an.num().degree(); ++k) {
    EXPECT_NEAR(an.num().coefficient(k), bn.num().coefficient(k),
                rel * std::abs(bn.num().coefficient(k)))
        << "num s^" << k << ": " << an.to_string() << " vs " << bn.to_string();
  }
  for (int k = 0; k <= an.den().degree(); ++k) {
    EXPECT_NEAR(an.den().coefficient(k), bn.den().coefficient(k),
                rel * std::abs(bn.den().coefficient(k)))
        << "den s^" << k << ": " << an.to_string() << " vs " << bn.to_string();
  }
}

TEST(Linearize, VehicleLinmodAtOriginReproducesEq27) {
  // Eq (27): 7906/(s² + 2s + 0.001), to the printed digits. Ours: γ/(√δ m τ_e) = 7905.69 and
  // (s + 2)(s + 0.0005) = s² + 2.0005 s + 0.001 (prints as 2).
  const Linearization lin =
      linmod(HevModel(nominal_parameters()), Subsystem::kVehicle, origin_point());
  const Comparison c = compare_with_paper(lin.tf, "G_vehicle");
  EXPECT_TRUE(c.num.empty()) << c.log;
  EXPECT_TRUE(c.den.empty()) << c.log;
  // And to 6 digits against the closed form (forward-difference error of the other entries is
  // O(δ) ~ 1e-5 relative at most; the √θ secant is the closed form itself).
  EXPECT_NEAR(lin.tf.num().coefficient(0) / lin.tf.den().leading(),
              12500.0 / std::sqrt(1e-5) / 500.0, 1e-6 * 7905.69);
  EXPECT_EQ(lin.input_name, "theta [rad]");
  EXPECT_EQ(lin.output_name, "V [m/s]");
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"V [m/s]", "F_e [N]"}));
  // The same with every engine map and both rolling models: F_i is an offset and the fades
  // have zero slope at V = 0, so eq (27) does not depend on these choices.
  for (EngineMap map :
       {EngineMap::kAsWritten, EngineMap::kIdleAsBraking, EngineMap::kRegenerative}) {
    for (RollingResistance rolling : {RollingResistance::kAsWritten, RollingResistance::kSmooth}) {
      VehicleOptions options;
      options.engine_map = map;
      options.rolling = rolling;
      const Comparison cm = compare_with_paper(
          paper_vehicle_transfer_function(nominal_parameters(), options), "G_vehicle");
      EXPECT_TRUE(cm.num.empty() && cm.den.empty()) << to_string(map) << cm.log;
    }
  }
}

// Eqs (28)–(30) as eq (16) × eq (27) at the Table 1 columns (with the J, B Table 1 prints):
// G_U and G_L reproduce every printed coefficient; G_N all but the s⁴ one, the known eq (17)
// discrepancy (ours 691.619, printed 691.7; see paper_models_test
// Eq17DiscrepancyInTwoCoefficients).
TEST(Linearize, PaperPlantReproducesEqs28To30) {
  {
    const Comparison c =
        compare_with_paper(paper_plant_transfer_function(TableColumn::kUpper), "G_U");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_TRUE(c.den.empty()) << c.log;
  }
  {
    const Comparison c =
        compare_with_paper(paper_plant_transfer_function(TableColumn::kLower), "G_L");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_TRUE(c.den.empty()) << c.log;
  }
  {
    const Comparison c =
        compare_with_paper(paper_plant_transfer_function(TableColumn::kNominal), "G_N");
    EXPECT_TRUE(c.num.empty()) << c.log;
    EXPECT_EQ(c.den, (Indices{1})) << c.log;
  }
  // With eq (6)'s derived J, B at the lower column (0.0062, 0.081) eq (29) is NOT reproduced.
  const Parameters lower = lower_parameters();
  const Comparison c = compare_with_paper(
      paper_plant_transfer_function(lower, derived_lumped_mechanics(lower)), "G_L");
  EXPECT_FALSE(c.num.empty());
}

// FINDING — the nonlinear throttle's Jacobian is NOT eq (16). Its spring stiffness is
// dT_sp/dθ = K_sp (θ0 only offsets the torque) plus the airflow slope dT_a/dθ, where eq (16)
// has 2 K_sp (eq 14 substitutes θ0 = θ = π/2). At the origin (linmod), nominal:
// k = 0.4 − 1.0027e-3 N m/rad, so the constant term is 12666.6 instead of eq (16)'s 25396.8 and
// the s term 18114.2 instead of 18133.3; the numerator and s² term agree.
TEST(Linearize, ThrottleJacobianVersusEq16) {
  const Parameters p = nominal_parameters();
  const HevModel model(p);
  const Linearization lin = linmod(model, Subsystem::kThrottle, origin_point());
  const double k = p.K_sp + model.throttle().airflow_torque_slope(0.0);
  EXPECT_NEAR(k, 0.4 - 1.002714e-3, 5e-10);
  // Forward differences: the only curvature is T_a's (~1e-3 N m/rad²) over δ = 1e-5, so the
  // result agrees with the analytic stiffness to ~1e-8 relative; 1e-7 allowed.
  expect_same_tf(lin.tf, throttle_tf_with_stiffness(p, p.J(), p.B(), k), 1e-7);
  expect_same_tf(throttle_tf_with_stiffness(p, p.J(), p.B(), 2 * p.K_sp), etcs_transfer_function(p),
                 1e-12);
  const lti::TransferFunction g = lin.tf.normalized();
  EXPECT_NEAR(g.den().coefficient(0), 12666.58, 0.005);
  EXPECT_NEAR(g.den().coefficient(1), 18114.24, 0.005);
  // The exact and central Jacobians agree with linmod here (the throttle alone is smooth at θ = 0
  // on the open side; central sees half the stop at θ − h < 0, so only exact is compared).
  const Linearization exact =
      linearize(model, Subsystem::kThrottle, origin_point(), LinearizationMethod::kExact);
  expect_same_tf(exact.tf, lin.tf, 1e-7);
}

TEST(Linearize, PlantLinmodAtOriginIsThrottleJacobianTimesEq27) {
  // The full nonlinear model linearized as Simulink would (one linmod of the 5-state plant):
  // the throttle part with k = K_sp + T_a'(0), times eq (27). Compared with eq (28) it differs
  // in s⁴ (the eq 17 discrepancy) and, through the halved stiffness, in s², s¹ and s⁰:
  // 48905 vs 6.17e4, 25358 vs 5.08e4, 12.67 vs 25.4 (s³: 19494 still rounds to 1.95e4).
  const Parameters p = nominal_parameters();
  const HevModel model(p);
  const Linearization lin = linmod(model, Subsystem::kPlant, origin_point());
  const double k = p.K_sp + model.throttle().airflow_torque_slope(0.0);
  const lti::TransferFunction expected =
      throttle_tf_with_stiffness(p, p.J(), p.B(), k) * paper_vehicle_transfer_function(p);
  expect_same_tf(lin.tf, expected, 1e-6);
  const Comparison c = compare_with_paper(lin.tf, "G_N");
  EXPECT_TRUE(c.num.empty()) << c.log;
  EXPECT_EQ(c.den, (Indices{1, 3, 4, 5})) << c.log;
  EXPECT_EQ(lin.state_names.size(), 5u);
  EXPECT_EQ(lin.input_name, "e_a [V]");
}

// Central differences against the exact Jacobian at trim points, every subsystem. Error model:
// central truncation h² f'''/6 with h = ε^(1/3)(1 + |x|) ≈ 6e-6 (1 + |x|), and rounding
// ε |f| / h; both below 1e-6 of the row's largest entry here, which is the tolerance.
TEST(Linearize, CentralMatchesExactAtTrim) {
  for (TableColumn column : {TableColumn::kLower, TableColumn::kNominal, TableColumn::kUpper}) {
    const HevModel model(table1_parameters(column));
    for (double v : {20.0, 24.0, 32.0}) {
      for (double grade_deg : {-30.0, 0.0, 10.0, 30.0}) {
        const TrimResult t = trim(model, v, grade_deg * kDeg);
        ASSERT_TRUE(t.feasible()) << t.message;
        const OperatingPoint point = trim_point(t);
        for (Subsystem s : {Subsystem::kThrottle, Subsystem::kVehicle, Subsystem::kPlant}) {
          SCOPED_TRACE(point.label + " " + to_string(s));
          const Linearization central = linearize(model, s, point, LinearizationMethod::kCentral);
          const Linearization exact = linearize(model, s, point, LinearizationMethod::kExact);
          const Eigen::MatrixXd ab_c =
              (Eigen::MatrixXd(central.ss.a().rows(), central.ss.a().cols() + 1) << central.ss.a(),
               central.ss.b())
                  .finished();
          const Eigen::MatrixXd ab_e =
              (Eigen::MatrixXd(exact.ss.a().rows(), exact.ss.a().cols() + 1) << exact.ss.a(),
               exact.ss.b())
                  .finished();
          for (int i = 0; i < ab_e.rows(); ++i) {
            const double scale = std::max(1.0, ab_e.row(i).cwiseAbs().maxCoeff());
            for (int j = 0; j < ab_e.cols(); ++j) {
              EXPECT_NEAR(ab_c(i, j), ab_e(i, j), 1e-6 * scale) << "entry " << i << "," << j;
            }
          }
        }
      }
    }
  }
}

TEST(Linearize, TrimLinearizationCertificates) {
  // Nominal, 20 m/s, 10°. Poles of the vehicle part (exact): −1/τ_e = −2 and
  // −(dresistance/dV)/m = −(2 α V + b_w/r)/m = −(19.2 + 0.5)/1000 = −0.0197 (the fades are
  // flat at 20 m/s). DC gain of the plant (static sensitivity, analytic):
  //   δθ/δe_a = N K_t/(R_a k_θ), k_θ = K_sp + T_a'(θ*);  δV/δθ = F_e1'(θ*)/(dresistance/dV),
  // so dcgain = N K_t F_e1'(θ*) / (R_a k_θ (2 α V + b_w/r)). Tolerance 1e-9 relative.
  const Parameters p = nominal_parameters();
  const HevModel model(p);
  const TrimResult t = trim(model, 20.0, 10.0 * kDeg);
  ASSERT_TRUE(t.feasible());
  const OperatingPoint point = trim_point(t);
  EXPECT_EQ(point.label, "trim: V = 20 m/s, grade = 10 deg");
  const Linearization vehicle =
      linearize(model, Subsystem::kVehicle, point, LinearizationMethod::kExact);
  std::vector<std::complex<double>> poles = vehicle.ss.poles();
  std::sort(poles.begin(), poles.end(), [](auto a, auto b) { return a.real() < b.real(); });
  EXPECT_NEAR(poles[0].real(), -2.0, 1e-12);
  EXPECT_NEAR(poles[1].real(), -0.0197, 1e-12);
  const double theta = t.state[HevModel::kAngle];
  const double k_theta = p.K_sp + model.throttle().airflow_torque_slope(theta);
  const double slope = 0.5 * p.gamma / std::sqrt(theta);
  const double dc = p.N * p.K_t * slope / (p.R_a * k_theta * (2 * p.alpha * 20.0 + 0.5));
  const Linearization plant =
      linearize(model, Subsystem::kPlant, point, LinearizationMethod::kExact);
  EXPECT_NEAR(plant.tf.dcgain(), dc, 1e-9 * dc);
  EXPECT_NEAR(plant.ss.dcgain()(0, 0), dc, 1e-9 * dc);
  EXPECT_TRUE(plant.ss.is_stable());
}

TEST(Linearize, ExactAtClosedThrottleThrows) {
  const HevModel model(nominal_parameters());
  for (Subsystem s : {Subsystem::kVehicle, Subsystem::kPlant}) {
    EXPECT_THAT(
        [&] { (void)linearize(model, s, origin_point(), LinearizationMethod::kExact); },
        ThrowsMessage<std::invalid_argument>(
            AllOf(HasSubstr("does not exist at theta = 0 rad"), HasSubstr("use method 'linmod'"))));
  }
}

TEST(Linearize, NamesAndBadPoints) {
  for (const std::string& name : core::names_of(kSubsystemNames)) {
    EXPECT_EQ(to_string(subsystem_from_string(name)), name);
  }
  for (const std::string& name : core::names_of(kLinearizationMethodNames)) {
    EXPECT_EQ(to_string(linearization_method_from_string(name)), name);
  }
  EXPECT_THROW((void)subsystem_from_string("engine"), std::invalid_argument);
  EXPECT_THROW((void)linearization_method_from_string("forward"), std::invalid_argument);
  HevOptions as_written;
  as_written.vehicle.engine_map = EngineMap::kAsWritten;
  const TrimResult t = trim(HevModel(nominal_parameters(), as_written), 20.0, 0.0);
  EXPECT_THAT(
      [&] { (void)trim_point(t); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("trim_point: no steady state at V = 20 m/s")));
  OperatingPoint bad = origin_point();
  bad.x[HevModel::kSpeed] = std::nan("");
  EXPECT_THROW((void)linmod(HevModel(nominal_parameters()), Subsystem::kPlant, bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace hevctl::plant
