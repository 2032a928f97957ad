// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/throttle_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hevctl::plant {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Eq (10) with the sine-ratio ΔP, written out independently of the model:
// T_a = R_af · P_atm (1 − r0)(1 − sin θ) · π R_p² · cos²θ.
double airflow_reference(const Parameters& p, double theta) {
  return p.R_af * 101325.0 * (1.0 - 0.3) * (1.0 - std::sin(theta)) * kPi * p.R_p * p.R_p *
         std::cos(theta) * std::cos(theta);
}

TEST(ThrottleModel, DerivativesAreEqs5To10) {
  // Reference: eqs (5)–(10) evaluated by hand at Table 1 nominal, x = (1 A, 0.5 rad, 2 rad/s),
  // e_a = 5 V: di_a/dt = (−2·1 − 0.11·4·2 + 5)/0.003 = 706.667 A/s;
  // dω/dt = (−0.482·2 + 4·0.1·1 − 0.4 (0.5 + π/2) − T_a(0.5)) / 0.021.
  // Tolerance: a few ulps of the largest term.
  const Parameters p = nominal_parameters();
  const ThrottleModel model(p);
  ThrottleModel::State dx;
  model.derivatives({1.0, 0.5, 2.0}, 5.0, dx);
  EXPECT_NEAR(dx.i_a, 2.12 / 0.003, 1e-12 * 1e3);
  EXPECT_EQ(dx.theta, 2.0);
  const double torque = -0.482 * 2.0 + 0.4 - 0.4 * (0.5 + kPi / 2.0) - airflow_reference(p, 0.5);
  EXPECT_NEAR(dx.omega, torque / 0.021, 1e-13 * 50.0);
  // The raw-array overload agrees bit for bit.
  const double x[3] = {1.0, 0.5, 2.0};
  double out[3];
  model.derivatives(x, 5.0, out);
  EXPECT_EQ(out[0], dx.i_a);
  EXPECT_EQ(out[1], dx.theta);
  EXPECT_EQ(out[2], dx.omega);
}

TEST(ThrottleModel, SpringClosesEvenAtZeroAngle) {
  // Eq (7) with θ0 = π/2: T_sp(0) = K_sp π/2 = 0.6283 N m (closing), T_sp(π/2) = K_sp π.
  const ThrottleModel model(nominal_parameters());
  EXPECT_NEAR(model.spring_torque(0.0), 0.4 * kPi / 2.0, 4 * kEps);
  EXPECT_NEAR(model.spring_torque(kPi / 2.0), 0.4 * kPi, 4 * kEps);
}

TEST(ThrottleModel, AirflowTorqueSineRatioModel) {
  const Parameters p = nominal_parameters();
  const ThrottleModel model(p);
  // Reference: the closed form above. At θ = 0: R_af π R_p² P_atm (1 − r0) = 0.002 · π ·
  // 2.25e-6 · 70927.5 = 1.002714e-3 N m ("a small torque", as eq 8's text says).
  EXPECT_NEAR(model.airflow_torque(0.0), 1.002714e-3, 5e-10);
  for (double theta : {0.0, 0.1, 0.5, 1.0, 1.4}) {
    SCOPED_TRACE(theta);
    EXPECT_NEAR(model.airflow_torque(theta), airflow_reference(p, theta), 1e-15);
    // ΔP: P_atm (1 − r0) at closed, falling to 0 at wide open (P_m → P_atm).
    EXPECT_NEAR(model.pressure_drop(theta), 70927.5 * (1.0 - std::sin(theta)), 1e-9);
    // Slopes against central differences, h = 1e-5: truncation h² T''' / 6 ~ 1e-13.
    const double h = 1e-5;
    EXPECT_NEAR(model.airflow_torque_slope(theta),
                (model.airflow_torque(theta + h) - model.airflow_torque(theta - h)) / (2 * h),
                1e-9);
    EXPECT_NEAR(model.pressure_drop_slope(theta),
                (model.pressure_drop(theta + h) - model.pressure_drop(theta - h)) / (2 * h), 1e-4);
  }
  // Eq (14)'s T_a = 0 at wide open holds for this model: (1 − sin θ) cos²θ = 0 at π/2.
  EXPECT_NEAR(model.airflow_torque(kPi / 2.0), 0.0, 1e-30);
  ThrottleOptions none;
  none.manifold = ManifoldPressureModel::kNone;
  const ThrottleModel without(p, none);
  EXPECT_EQ(without.airflow_torque(0.3), 0.0);
  EXPECT_EQ(without.airflow_torque_slope(0.3), 0.0);
}

TEST(ThrottleModel, HoldIsAnEquilibrium) {
  // Certificate: at the static balance of hold(θ), every derivative is zero up to rounding of
  // the torque terms (~1 N m, so a few ε relative to J = 0.021).
  for (TableColumn column : {TableColumn::kLower, TableColumn::kNominal, TableColumn::kUpper}) {
    const ThrottleModel model(table1_parameters(column));
    for (double theta : {0.0, 0.01, 0.3, 0.8, 1.2, kPi / 2.0}) {
      SCOPED_TRACE(theta);
      const ThrottleModel::Hold hold = model.hold(theta);
      ThrottleModel::State dx;
      model.derivatives({hold.i_a, theta, 0.0}, hold.e_a, dx);
      EXPECT_NEAR(dx.i_a, 0.0, 16 * kEps * hold.e_a / model.parameters().L_a);
      EXPECT_EQ(dx.theta, 0.0);
      EXPECT_NEAR(dx.omega, 0.0, 16 * kEps * 2.0 / model.lumped().J);
    }
  }
  // Nominal wide open: i_a = K_sp π / (N K_t) = π A, e_a = 2π V (T_a(π/2) = 0).
  const ThrottleModel model(nominal_parameters());
  EXPECT_NEAR(model.hold(kPi / 2.0).i_a, kPi, 1e-12);
  EXPECT_NEAR(model.hold(kPi / 2.0).e_a, 2.0 * kPi, 1e-12);
  EXPECT_THAT([&] { (void)model.hold(1.6); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("theta = 1.6 rad")));
  EXPECT_THAT([&] { (void)model.hold(-0.1); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must be in [0, pi/2]")));
}

TEST(ThrottleModel, StopTorqueIsOneSidedAndZeroInside) {
  const ThrottleModel model(nominal_parameters());
  const double k = 1e4;
  const double c = 2.0 * std::sqrt(k * 0.021);  // ζ = 1, J = 0.021
  EXPECT_NEAR(model.stop_damping(), c, 1e-12);
  for (double theta : {0.0, 0.2, 1.0, kPi / 2.0}) {
    EXPECT_EQ(model.stop_torque(theta, -5.0), 0.0);
    EXPECT_EQ(model.stop_torque(theta, 5.0), 0.0);
  }
  // Penetration 1e-4 rad at rest: k p = 1 N m, pushing back inside.
  EXPECT_NEAR(model.stop_torque(-1e-4, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(model.stop_torque(kPi / 2.0 + 1e-4, 0.0), -1.0, 1e-9);
  // Moving further in: damping adds; leaving fast: the clamp keeps it from pulling.
  EXPECT_NEAR(model.stop_torque(-1e-4, -0.1), 1.0 + 0.1 * c, 1e-12);
  EXPECT_EQ(model.stop_torque(-1e-4, 10.0), 0.0);
  EXPECT_EQ(model.stop_torque(kPi / 2.0 + 1e-4, -10.0), -0.0);
  double dth = 0.0, dom = 0.0;
  model.stop_torque_slopes(-1e-4, 0.0, dth, dom);
  EXPECT_EQ(dth, -k);
  EXPECT_NEAR(dom, -c, 1e-12);
  model.stop_torque_slopes(0.5, 0.0, dth, dom);
  EXPECT_EQ(dth, 0.0);
  EXPECT_EQ(dom, 0.0);
}

// Classical RK4 on the throttle alone (the integrators live in sim; this is a test fixture).
ThrottleModel::State simulate(const ThrottleModel& model, ThrottleModel::State x, double e_a,
                              double t_end, double h, double& theta_min, double& theta_max) {
  theta_min = x.theta;
  theta_max = x.theta;
  auto add = [](const ThrottleModel::State& a, const ThrottleModel::State& d, double s) {
    return ThrottleModel::State{a.i_a + s * d.i_a, a.theta + s * d.theta, a.omega + s * d.omega};
  };
  const int steps = static_cast<int>(std::lround(t_end / h));
  for (int n = 0; n < steps; ++n) {
    ThrottleModel::State k1, k2, k3, k4;
    model.derivatives(x, e_a, k1);
    model.derivatives(add(x, k1, h / 2), e_a, k2);
    model.derivatives(add(x, k2, h / 2), e_a, k3);
    model.derivatives(add(x, k3, h), e_a, k4);
    x.i_a += h / 6 * (k1.i_a + 2 * k2.i_a + 2 * k3.i_a + k4.i_a);
    x.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    x.omega += h / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
    theta_min = std::min(theta_min, x.theta);
    theta_max = std::max(theta_max, x.theta);
  }
  return x;
}

TEST(ThrottleModel, FrozenContactAgreesWithTheStopsWhereItHolds) {
  // The mode-frozen torque and derivatives (event-located integration) equal the one-sided
  // ones wherever the frozen contact is the actual one, and the contact is exactly where
  // stop_surfaces() says: closed for (θ < 0, push > 0), open for (θ > π/2, push > 0).
  const ThrottleModel m(nominal_parameters());
  for (double theta : {-3e-3, -1e-5, 0.0, 0.4, ThrottleModel::kOpenAngle, 1.5709, 1.575}) {
    for (double omega : {-20.0, -1e-3, 0.0, 1e-3, 20.0}) {
      SCOPED_TRACE(std::to_string(theta) + ", " + std::to_string(omega));
      const StopContact contact = m.stop_contact(theta, omega);
      EXPECT_EQ(m.stop_torque(theta, omega, contact), m.stop_torque(theta, omega));
      const std::array<double, 4> g = m.stop_surfaces(theta, omega);
      EXPECT_EQ(contact == StopContact::kClosed, g[0] < 0.0 && g[1] > 0.0);
      EXPECT_EQ(contact == StopContact::kOpen, g[2] > 0.0 && g[3] > 0.0);
      const double x[3] = {1.5, theta, omega};
      double frozen[3];
      double plain[3];
      m.derivatives(x, 6.0, contact, frozen);
      m.derivatives(x, 6.0, plain);
      for (int i = 0; i < 3; ++i) EXPECT_EQ(frozen[i], plain[i]);
    }
  }
  // Frozen in contact, the closed stop keeps pushing (and pulling) past its boundary: the
  // smooth continuation k (0 − θ) − c ω.
  EXPECT_DOUBLE_EQ(m.stop_torque(1e-3, 2.0, StopContact::kClosed),
                   -m.options().stop_stiffness * 1e-3 - m.stop_damping() * 2.0);
  EXPECT_EQ(m.stop_torque(-1e-3, -2.0, StopContact::kNone), 0.0);
}

TEST(ThrottleModel, StopsHoldThePlateUnderSaturatedVoltage) {
  // ±12 V (a 12 V supply, the test's choice) drives the plate into each stop for 1 s, from the
  // middle and from the other stop. The plate must stay within [0, π/2] up to the contact
  // penetration, and settle at the static penetration p = (net torque)/k (analytic):
  //   +12 V: p = (N K_t 12/R_a − K_sp (π/2 + θ0) − T_a(π/2)) / k
  //   −12 V: p = (N K_t 12/R_a + K_sp θ0 + T_a(0)) / k
  // RK4 with h = 1e-4 s (|λ h| < 0.2 for the fastest mode, the lower column's contact at
  // 2 √(k/J) ≈ 2500 rad/s); tolerance 1 % of p.
  // While slamming into a stop at the no-load speed (up to 12/(K_b N) = 86 rad/s, lower
  // column) the plate penetrates up to ~5 mrad (0.3°) for a few milliseconds; the allowance
  // below is 0.01 rad (0.6 % of the travel). At rest the penetration is ~1e-4 rad.
  const double tolerance = 1e-2;  // rad
  for (TableColumn column : {TableColumn::kLower, TableColumn::kNominal, TableColumn::kUpper}) {
    const Parameters p = table1_parameters(column);
    const ThrottleModel model(p);
    const double stall = p.N * p.K_t * 12.0 / p.R_a;
    const double p_open = (stall - p.K_sp * (kPi / 2.0 + p.theta_0)) / 1e4;
    const double p_closed = (stall + p.K_sp * p.theta_0 + model.airflow_torque(0.0)) / 1e4;
    ASSERT_GT(p_open, 0.0);
    double lo = 0.0, hi = 0.0;
    ThrottleModel::State x = simulate(model, {0.0, 0.8, 0.0}, 12.0, 1.0, 1e-4, lo, hi);
    EXPECT_GE(lo, 0.0 - tolerance);
    EXPECT_LE(hi, kPi / 2.0 + tolerance);
    EXPECT_NEAR(x.theta - kPi / 2.0, p_open, 0.01 * p_open);
    EXPECT_NEAR(x.omega, 0.0, 1e-6);
    x = simulate(model, x, -12.0, 1.0, 1e-4, lo, hi);
    EXPECT_GE(lo, 0.0 - tolerance);
    EXPECT_LE(hi, kPi / 2.0 + tolerance);
    EXPECT_NEAR(-x.theta, p_closed, 0.01 * p_closed);
    // Released (e_a = 0) from wide open: the spring shuts the plate (overdamped for the upper
    // column: time constant (B + N² K_t K_b/R_a)/K_sp ≈ 3.4 s, hence 20 s); it stays closed.
    x = simulate(model, {0.0, kPi / 2.0, 0.0}, 0.0, 20.0, 1e-4, lo, hi);
    EXPECT_GE(lo, 0.0 - tolerance);
    EXPECT_LE(hi, kPi / 2.0 + tolerance);
    EXPECT_NEAR(-x.theta, (p.K_sp * p.theta_0 + model.airflow_torque(0.0)) / 1e4, 1e-6);
  }
}

TEST(ThrottleModel, LumpedMechanicsOverride) {
  // Table 1 prints J = 0.009, B = 0.082 for the lower column; eq (6) gives 0.0062, 0.081.
  const Parameters p = lower_parameters();
  EXPECT_NEAR(ThrottleModel(p).lumped().J, 4 * 0.0008 + 0.003, 1e-15);
  ThrottleOptions options;
  options.lumped = printed_lumped_mechanics(TableColumn::kLower);
  const ThrottleModel model(p, options);
  EXPECT_EQ(model.lumped().J, 0.009);
  EXPECT_EQ(model.lumped().B, 0.082);
  ThrottleModel::State dx;
  model.derivatives({0.0, 0.5, 1.0}, 0.0, dx);
  const double torque = -0.082 * 1.0 - p.K_sp * (0.5 + p.theta_0) - model.airflow_torque(0.5);
  EXPECT_NEAR(dx.omega, torque / 0.009, 1e-12);
}

TEST(ThrottleModel, InvalidInputsNameTheParameter) {
  Parameters p = nominal_parameters();
  p.J_m = -1.0;
  EXPECT_THAT([&] { ThrottleModel m(p); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("parameter J_m = -1 must be > 0")));
  p = nominal_parameters();
  p.L_a = std::nan("");
  EXPECT_THAT([&] { ThrottleModel m(p); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("parameter L_a = nan")));
  struct Case {
    ThrottleOptions options;
    const char* expected;
  };
  ThrottleOptions bad_pressure, bad_ratio, bad_k, bad_zeta, bad_j;
  bad_pressure.atmospheric_pressure = 0.0;
  bad_ratio.idle_pressure_ratio = 1.5;
  bad_k.stop_stiffness = -3.0;
  bad_zeta.stop_damping_ratio = std::numeric_limits<double>::infinity();
  bad_j.lumped = LumpedMechanics{0.0, 0.1};
  const Case cases[] = {
      {bad_pressure, "atmospheric_pressure = 0 must be"},
      {bad_ratio, "idle_pressure_ratio = 1.5 must be in [0, 1]"},
      {bad_k, "stop_stiffness = -3 must be"},
      {bad_zeta, "stop_damping_ratio = inf must be"},
      {bad_j, "lumped.J = 0 must be"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    EXPECT_THAT([&] { ThrottleModel m(nominal_parameters(), c.options); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(c.expected)));
  }
}

TEST(ThrottleModel, ManifoldModelNames) {
  for (const std::string& name : core::names_of(kManifoldPressureModelNames)) {
    EXPECT_EQ(to_string(manifold_pressure_model_from_string(name)), name);
  }
  EXPECT_EQ(to_string(ThrottleOptions{}.manifold), "sine-ratio");
  EXPECT_THAT([] { (void)manifold_pressure_model_from_string("table"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "unknown manifold-pressure model 'table'; valid names: sine-ratio, none")));
}

}  // namespace
}  // namespace hevctl::plant
