// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/vehicle_model.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hevctl/plant/hev_model.h"

// Counts global allocations, to check that the right-hand sides allocate nothing.
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hevctl::plant {
namespace {

constexpr double kPi = std::numbers::pi;

VehicleOptions with_map(EngineMap map) {
  VehicleOptions options;
  options.engine_map = map;
  return options;
}

TEST(VehicleModel, DerivativesAreEqs18To26) {
  // Reference: eqs (18)–(25) by hand at Table 1 nominal, V = 20 m/s, F_e = 2000 N, θ = 0.3 rad,
  // β = 0.1 rad: resistance = μ m g cos β + α V² + b_w V/r + m g sin β
  //   = 107.8 cos 0.1 + 192 + 10 + 9800 sin 0.1; the map at V = 20 (fade = 1 exactly):
  //   as-written 6400 + 12500 √0.3, idle-as-braking −6400 + 12500 √0.3,
  //   regenerative 6400 − 12800 + 12500 √0.3. Tolerance: rounding of ~1e4 N terms.
  const double resistance = 107.8 * std::cos(0.1) + 192.0 + 10.0 + 9800.0 * std::sin(0.1);
  const double offsets[] = {6400.0, -6400.0, 6400.0 - 12800.0};
  const EngineMap maps[] = {EngineMap::kAsWritten, EngineMap::kIdleAsBraking,
                            EngineMap::kRegenerative};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(to_string(maps[k]));
    const VehicleModel model(nominal_parameters(), with_map(maps[k]));
    VehicleModel::State dx;
    model.derivatives({20.0, 2000.0}, 0.3, 0.1, dx);
    EXPECT_NEAR(dx.v, (2000.0 - resistance) / 1000.0, 1e-14);
    EXPECT_NEAR(dx.f_e, (offsets[k] + 12500.0 * std::sqrt(0.3) - 2000.0) / 0.5, 1e-11);
    // The inlined right-hand side agrees with the named force functions.
    EXPECT_NEAR(dx.v, (2000.0 - model.resistance(20.0, 0.1)) / 1000.0, 1e-14);
    EXPECT_NEAR(dx.f_e, (model.engine_map(0.3, 20.0) - 2000.0) / 0.5, 1e-11);
  }
}

TEST(VehicleModel, TireRadiusIsInMetres) {
  // Table 1 prints r_tire = 70 mm; eq (27)'s pole b_w/(r_tire m) = 0.0005 needs 0.07 m.
  const Parameters p = nominal_parameters();
  EXPECT_EQ(p.r_tire, 0.07);
  EXPECT_NEAR(p.b_w / (p.r_tire * p.m), 0.0005, 1e-18);
}

TEST(VehicleModel, LowSpeedFade) {
  const VehicleModel model(nominal_parameters());
  EXPECT_EQ(model.fade(0.0), 0.0);
  EXPECT_EQ(model.fade_slope(0.0), 0.0);
  EXPECT_EQ(model.fade(5.0), 1.0);  // tanh(20) = 1 in double precision
  EXPECT_EQ(model.fade(20.0), 1.0);
  EXPECT_EQ(model.fade(-0.3), -model.fade(0.3));
  EXPECT_GT(model.fade(2.3), 1.0 - 1e-7);
  // Beyond |V/v_eps| = 22 fade() returns ±1 without tanh: the value tanh gives there.
  const VehicleOptions defaults;
  const double v_eps = defaults.v_eps;
  for (const double u : {19.0, 21.999999, 22.0, 22.000001, 30.0, 1e6}) {
    for (const double sign : {1.0, -1.0}) {
      const double t = std::tanh(sign * u);
      EXPECT_EQ(model.fade(sign * u * v_eps), t * t * t) << "u = " << sign * u;
    }
  }
  // Slope against central differences (h = 1e-6: truncation ~ h² s''' ~ 1e-11).
  for (double v : {0.05, 0.25, 0.6}) {
    const double h = 1e-6;
    EXPECT_NEAR(model.fade_slope(v), (model.fade(v + h) - model.fade(v - h)) / (2 * h), 1e-8);
  }
}

TEST(VehicleModel, BehavesAtStandstill) {
  // A parked car on a level road with no engine force: the smooth rolling resistance and the
  // faded engine braking are zero, so nothing moves. The rolling resistance as written
  // (eq 23) pushes it backwards at μ g.
  VehicleOptions smooth;
  const VehicleModel model(nominal_parameters(), smooth);
  VehicleModel::State dx;
  model.derivatives({0.0, 0.0}, 0.0, 0.0, dx);
  EXPECT_EQ(dx.v, 0.0);
  EXPECT_EQ(dx.f_e, 0.0);
  VehicleOptions as_written = smooth;
  as_written.rolling = RollingResistance::kAsWritten;
  const VehicleModel literal(nominal_parameters(), as_written);
  literal.derivatives({0.0, 0.0}, 0.0, 0.0, dx);
  EXPECT_NEAR(dx.v, -0.011 * 9.8, 1e-15);
  // Reversing: drag, damping and smooth rolling all oppose the motion.
  model.derivatives({-1.0, 0.0}, 0.0, 0.0, dx);
  EXPECT_GT(dx.v, 0.0);
  // Above 20 v_eps the smooth form is eq (23) exactly.
  EXPECT_EQ(model.rolling_force(5.0, 0.2), literal.rolling_force(5.0, 0.2));
}

TEST(VehicleModel, ThrottleForForceInvertsTheMap) {
  for (EngineMap map :
       {EngineMap::kAsWritten, EngineMap::kIdleAsBraking, EngineMap::kRegenerative}) {
    SCOPED_TRACE(to_string(map));
    const VehicleModel model(nominal_parameters(), with_map(map));
    for (double theta : {0.0, 0.02, 0.4, 1.0, kPi / 2.0}) {
      const double force = model.engine_map(theta, 24.0);
      EXPECT_NEAR(model.throttle_for_force(force, 24.0), theta, 1e-12);
    }
    EXPECT_TRUE(std::isnan(model.throttle_for_force(model.min_engine_force(24.0) - 1.0, 24.0)));
    EXPECT_TRUE(std::isnan(model.throttle_for_force(model.max_engine_force(24.0) + 1.0, 24.0)));
    EXPECT_NEAR(model.throttle_for_force(model.max_engine_force(24.0), 24.0), kPi / 2.0, 1e-12);
  }
  // Below the closed stop (contact penetration) the map stays at its closed value.
  const VehicleModel model(nominal_parameters());
  EXPECT_EQ(model.engine_map(-1e-4, 20.0), model.engine_map(0.0, 20.0));
  EXPECT_EQ(model.engine_map_slope(-1e-4), 0.0);
  EXPECT_TRUE(std::isinf(model.engine_map_slope(0.0)));
  EXPECT_NEAR(model.engine_map_slope(0.25), 12500.0, 1e-9);  // γ/(2√0.25)
}

TEST(VehicleModel, SlopesMatchDifferences) {
  // Central differences, h = 1e-6 (V) and 1e-7 (β): truncation ~ h² f'''/6 is ~1e-9 here.
  for (RollingResistance rolling : {RollingResistance::kAsWritten, RollingResistance::kSmooth}) {
    VehicleOptions options;
    options.rolling = rolling;
    const VehicleModel model(nominal_parameters(), options);
    for (double v : {0.1, 0.4, 20.0}) {
      for (double beta : {-0.3, 0.0, 0.17}) {
        const double h = 1e-6, hb = 1e-7;
        const double dv = (model.resistance(v + h, beta) - model.resistance(v - h, beta)) / (2 * h);
        const double db =
            (model.resistance(v, beta + hb) - model.resistance(v, beta - hb)) / (2 * hb);
        EXPECT_NEAR(model.resistance_speed_slope(v, beta), dv, 1e-5);
        EXPECT_NEAR(model.resistance_grade_slope(v, beta), db, 1e-4);
        const double de = (model.engine_offset(v + h) - model.engine_offset(v - h)) / (2 * h);
        EXPECT_NEAR(model.engine_offset_slope(v), de, 1e-3);
      }
    }
  }
}

TEST(VehicleModel, NamesAndOptions) {
  for (const std::string& name : core::names_of(kEngineMapNames)) {
    EXPECT_EQ(to_string(engine_map_from_string(name)), name);
  }
  for (const std::string& name : core::names_of(kRollingResistanceNames)) {
    EXPECT_EQ(to_string(rolling_resistance_from_string(name)), name);
  }
  EXPECT_EQ(to_string(VehicleOptions{}.engine_map), "idle-as-braking");
  EXPECT_EQ(to_string(VehicleOptions{}.rolling), "smooth");
  EXPECT_THAT(
      [] { (void)engine_map_from_string("turbo"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "unknown engine map 'turbo'; valid names: as-written, idle-as-braking, regenerative")));
  EXPECT_THAT(
      [] { (void)rolling_resistance_from_string(""); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("unknown rolling-resistance model ''")));
  VehicleOptions bad;
  bad.v_eps = 0.0;
  EXPECT_THAT([&] { VehicleModel m(nominal_parameters(), bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("v_eps = 0 must be finite and > 0")));
  bad = {};
  bad.regen_force = -1.0;
  EXPECT_THAT([&] { VehicleModel m(nominal_parameters(), bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("regen_force = -1 must be")));
  Parameters p = nominal_parameters();
  p.m = 0.0;
  EXPECT_THAT([&] { VehicleModel m(p); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("parameter m = 0 must be > 0")));
  p = nominal_parameters();
  p.tau_e = -0.5;
  EXPECT_THAT([&] { HevModel m(p); }, ThrowsMessage<std::invalid_argument>(
                                          HasSubstr("parameter tau_e = -0.5 must be > 0")));
}

TEST(HevModel, DerivativesAreThrottleThenVehicle) {
  const Parameters p = nominal_parameters();
  const HevModel model(p);
  const HevModel::State x = {1.2, 0.4, -0.5, 22.0, 1500.0};
  const HevInput u{3.0, 0.05};
  HevModel::State dx;
  model.derivatives(x, u, dx);
  ThrottleModel::State dt;
  model.throttle().derivatives({x[0], x[1], x[2]}, u.e_a, dt);
  VehicleModel::State dv;
  model.vehicle().derivatives({x[3], x[4]}, x[1], u.beta, dv);
  EXPECT_EQ(dx[HevModel::kCurrent], dt.i_a);
  EXPECT_EQ(dx[HevModel::kAngle], dt.theta);
  EXPECT_EQ(dx[HevModel::kRate], dt.omega);
  EXPECT_EQ(dx[HevModel::kSpeed], dv.v);
  EXPECT_EQ(dx[HevModel::kForce], dv.f_e);
  EXPECT_EQ(HevModel::state_names()[HevModel::kSpeed], "V [m/s]");
}

TEST(HevModel, DerivativesAllocateNothing) {
  const HevModel model(nominal_parameters());
  HevModel::State x = {1.0, 0.3, 0.0, 20.0, 2000.0};
  HevModel::State dx{};
  const HevInput u{2.0, 0.1};
  auto rhs = [&model, &u](double, const double* xs, double* dxs) { model.derivatives(xs, u, dxs); };
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int n = 0; n < 1000; ++n) {
    x[HevModel::kAngle] = 0.001 * n - 0.1;  // crosses the closed stop
    rhs(0.0, x.data(), dx.data());
    sum += dx[HevModel::kForce];
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace hevctl::plant
