// SPDX-License-Identifier: GPL-3.0-or-later
// SAE J2951 ratings, EPA trace tolerance and energy per km (sim/drive_quality.h) against results
// derived by hand: every reference value below is a closed form, with its derivation, and the
// tolerances are rounding (ε-scaled) unless a discretization error is derived.
#include "hevctl/sim/drive_quality.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hevctl/plant/parameters.h"
#include "hevctl/sim/profiles.h"

namespace hevctl::sim {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A small urban cycle with every phase: idle 0-5 s, +1 m/s² to 15 m/s at 20 s, cruise to 40 s,
// +0.5 m/s² to 25 m/s at 60 s, cruise to 80 s, −1.25 m/s² to 0 at 100 s, idle to 110 s.
SpeedTrace urban_cycle() {
  return {{0, 5, 20, 40, 60, 80, 100, 110}, {0, 0, 15, 15, 25, 25, 0, 0}};
}

SpeedTrace scaled(const SpeedTrace& trace, double factor) {
  SpeedTrace out = trace;
  for (double& v : out.v) v *= factor;
  return out;
}

RoadLoad nominal_road_load() { return road_load_from_parameters(plant::nominal_parameters()); }

double rms(const std::vector<double>& v) {
  double sq = 0.0;
  for (double x : v) sq += x * x;
  return std::sqrt(sq / static_cast<double>(v.size()));
}

std::string thrown_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(DriveQuality, TraceEqualToTargetHasZeroRatingsAndNoViolation) {
  const SpeedTrace target = urban_cycle();
  const DriveQualityResult r = drive_quality(target, target, nominal_road_load());
  EXPECT_EQ(r.ratings.er_pct, 0.0);
  EXPECT_EQ(r.ratings.dr_pct, 0.0);
  EXPECT_EQ(r.ratings.eer_pct, 0.0);
  EXPECT_EQ(r.ratings.ascr_pct, 0.0);
  EXPECT_EQ(r.ratings.iwr_pct, 0.0);
  EXPECT_EQ(r.ratings.rmsse_mps, 0.0);
  EXPECT_EQ(r.tolerance.violations, 0);
  EXPECT_EQ(r.tolerance.violation_time_s, 0.0);
  EXPECT_EQ(r.tolerance.short_excursions, 0);
  EXPECT_EQ(r.samples, 1101u);  // 110 s at 10 Hz, both ends included
  // The distance of the cycle, trapezoid areas: 0.5·15·15 + 15·20 + 0.5·(15+25)·20 + 25·20 +
  // 0.5·25·20 = 112.5 + 300 + 400 + 500 + 250 = 1562.5 m. The 5-sample average rounds each of
  // the five corners by the same area on both sides (a symmetric kernel), except where the
  // standstill cut-off removes the speeds below 0.03 m/s at the two corners at 0 m/s: at most
  // 2 samples × 0.03 m/s × 0.1 s per corner.
  EXPECT_NEAR(r.target.distance_m, 1562.5, 2 * 2 * 0.03 * 0.1);
}

TEST(DriveQuality, TraceTwoPercentFasterEverywhere) {
  // v_D = c v_T with c = 1.02 at every knot, hence at every 10 Hz sample; the moving average is
  // linear and the cut-off at 0.03 m/s keeps or removes the same samples (the smoothed target
  // has no sample in [0.03/c, 0.03)), so after pre-processing v_D,k = c v_T,k and a_D,k = c a_T,k:
  //   D_D = c D_T                              → DR   = (c − 1) 100 = 2 %
  //   ASC_D = Σ w |c a| = c ASC_T              → ASCR = 2 %
  //   IW_D = Σ w max(m (c a)(c v), 0) = c² IW_T → IWR = (c² − 1) 100 = 4.04 %
  //   RMSSE = sqrt(mean((c − 1)² v_T²)) = (c − 1) RMS(v_T) = 0.02 RMS(v_T).
  const double c = 1.02;
  const SpeedTrace target = urban_cycle();
  const DriveQualityResult r = drive_quality(target, scaled(target, c), nominal_road_load());
  // Rounding: each sum of n terms carries n ε of relative error, times 100 for a percentage.
  const double tol = 100.0 * static_cast<double>(r.samples) * kEps;
  EXPECT_NEAR(r.ratings.dr_pct, 2.0, tol);
  EXPECT_NEAR(r.ratings.ascr_pct, 2.0, tol);
  EXPECT_NEAR(r.ratings.iwr_pct, (c * c - 1.0) * 100.0, tol);
  const std::vector<double> vt = j2951_preprocess(target, 0.0, r.samples);
  EXPECT_NEAR(r.ratings.rmsse_mps, 0.02 * rms(vt), 100 * kEps * rms(vt));
  // Against the RMS of the raw 10 Hz target: the smoothing changes a few samples at each corner.
  std::vector<double> raw(r.samples);
  const PiecewiseLinear f(target.t, target.v);
  for (std::size_t k = 0; k < raw.size(); ++k) raw[k] = f(0.1 * static_cast<double>(k));
  EXPECT_NEAR(r.ratings.rmsse_mps / (0.02 * rms(raw)), 1.0, 1e-3);
  // 2 % of at most 25 m/s is 0.5 m/s, inside the 0.894 m/s band.
  EXPECT_EQ(r.tolerance.violations, 0);
  EXPECT_EQ(r.tolerance.short_excursions, 0);
  // With the inertia alone (F0 = F1 = F2 = 0), F v = m a v: CE = IW, so ER = IWR = 4.04 % and
  // EER = (1 − (c D/c² CE)/(D/CE)) 100 = (1 − 1/c) 100.
  const DriveQualityResult inertial =
      drive_quality(target, scaled(target, c), RoadLoad{0.0, 0.0, 0.0, 1000.0});
  EXPECT_NEAR(inertial.ratings.er_pct, (c * c - 1.0) * 100.0, tol);
  EXPECT_NEAR(inertial.ratings.eer_pct, (1.0 - 1.0 / c) * 100.0, tol);
}

TEST(DriveQuality, EnergyRatingAtCruiseIsTheRoadLoadPowerRatio) {
  // At a constant v (a = 0), F v = F0 v + F1 v² + F2 v³ at every sample, so
  //   CE_D / CE_T = (c F0 v + c² F1 v² + c³ F2 v³) / (F0 v + F1 v² + F2 v³).
  // Table 1 nominal road load (107.8 N, 0.5 N s/m, 0.48 N s²/m²) at v = 20 m/s:
  //   F0 v = 2156 W, F1 v² = 200 W, F2 v³ = 3840 W; sum 6196 W;
  //   2 % faster: 1.02·2156 + 1.0404·200 + 1.061208·3840 = 2199.12 + 208.08 + 4075.03872
  //   = 6482.23872 W → ER = 4.6197 %, EER = (1 − 1.02 / 1.046197) 100 = 2.504 %.
  const double c = 1.02;
  const SpeedTrace target{{0.0, 30.0}, {20.0, 20.0}};
  const DriveQualityResult r = drive_quality(target, scaled(target, c), nominal_road_load());
  const double ratio = 6482.23872 / 6196.0;
  EXPECT_NEAR(r.ratings.er_pct, (ratio - 1.0) * 100.0, 1e-10);
  EXPECT_NEAR(r.ratings.eer_pct, (1.0 - c / ratio) * 100.0, 1e-10);
  EXPECT_NEAR(r.ratings.dr_pct, 2.0, 100.0 * static_cast<double>(r.samples) * kEps);
  // No acceleration anywhere: ASC and IW of the target are 0 and their ratings do not exist.
  EXPECT_TRUE(std::isnan(r.ratings.ascr_pct));
  EXPECT_TRUE(std::isnan(r.ratings.iwr_pct));
  // Tractive work per km at cruise: the road-load force times 1000 m, 6196 W / 20 m/s = 309.8 N.
  // Driven at 20.4 m/s: 107.8 + 0.5·20.4 + 0.48·20.4² = 317.7568 N.
  EXPECT_NEAR(r.energy.tractive_j_per_km, 317756.8, 1e-9 * 317756.8);
  const DriveQualityResult same = drive_quality(target, target, nominal_road_load());
  EXPECT_NEAR(same.energy.tractive_j_per_km, 309.8e3, 1e-9 * 309.8e3);
  EXPECT_EQ(same.energy.closed_throttle_j_per_km, 0.0);
}

TEST(DriveQuality, DelayOnARampGivesSlopeTimesDelay) {
  // v_T = 10 + 0.5 t on [0, 60] s; the driven trace 1.5 s late, v_D(t) = v_T(t − 1.5) = v_T −
  // 0.75. Both are affine, which the symmetric average and the differences leave unchanged, so
  // v_T,k − v_D,k = 0.5 · 1.5 = 0.75 m/s at every sample: RMSSE = 0.75 m/s.
  const SpeedTrace target{{0.0, 60.0}, {10.0, 40.0}};
  const SpeedTrace driven{{0.0, 60.0}, {9.25, 39.25}};
  const DriveQualityResult r = drive_quality(target, driven, nominal_road_load());
  EXPECT_NEAR(r.ratings.rmsse_mps, 0.75, 100 * kEps * 40.0);
  // Same acceleration, so ASC is equal; distance 0.75 m/s × 60 s = 45 m short of 1500 m.
  EXPECT_NEAR(r.ratings.ascr_pct, 0.0, 1e-10);
  EXPECT_NEAR(r.ratings.dr_pct, -45.0 / 1500.0 * 100.0, 1e-10);
  // 0.75 m/s behind is inside the 2 mph band.
  EXPECT_EQ(r.tolerance.violations, 0);
}

TEST(DriveQuality, ToleranceBandUsesTheTargetExtremesWithinOneSecond) {
  // On a 1 m/s² ramp, a trace 1.5 s late is 1.5 m/s slow, more than 2 mph (0.894 m/s), but the
  // band's lower edge is the lowest target speed within ±1 s, v_T(t − 1) − 0.894 = v_T − 1.894:
  // inside. A trace 2.5 s late (2.5 m/s slow) is outside over the whole ramp (10 → 40 m/s,
  // 30 s), and again from the start of the cruise until the lag is back under 1.894 m/s.
  const SpeedTrace target{{0.0, 30.0, 60.0}, {10.0, 40.0, 40.0}};
  const SpeedTrace late{{0.0, 31.5, 60.0}, {8.5, 40.0, 40.0}};
  EXPECT_EQ(trace_tolerance(target, late).violations, 0);
  const SpeedTrace later{{0.0, 32.5, 60.0}, {7.5, 40.0, 40.0}};
  const TraceTolerance t = trace_tolerance(target, later);
  EXPECT_EQ(t.violations, 1);
  // The lower edge is v_T(max(t − 1, 0)) − 0.89408, and v_D = 7.5 + t up to 32.5 s:
  //   t < 1 s:        10 − 0.89408 = 9.10592 > 7.5 + t            → outside;
  //   1 <= t <= 31 s: 9 + t − 0.89408 = 8.10592 + t > 7.5 + t    → outside;
  //   t > 31 s:       40 − 0.89408 = 39.10592 > 7.5 + t iff t < 31.60592 s.
  // So one excursion over [0, 31.60592) s: the grid points 0.00 ... 31.60, 3161 × 0.01 s.
  EXPECT_NEAR(t.violation_time_s, 31.61, 1e-9);
}

// A 30 s trace at 20 m/s but for `speed` at the grid points 10.00 s ... `last` (back at 20 m/s at
// `back`, the next grid point), for the 20 m/s target kSteadyTarget.
const SpeedTrace kSteadyTarget{{0.0, 30.0}, {20.0, 20.0}};
SpeedTrace excursion(double last, double back, double speed) {
  return {{0.0, 9.99, 10.0, last, back, 30.0}, {20.0, 20.0, speed, speed, 20.0, 20.0}};
}

TEST(DriveQuality, ThreeSecondExcursionIsOneViolation) {
  // The trace is 1.5 m/s fast (outside the 0.894 m/s band) at the grid points 10.00 ... 12.99 s:
  // 300 points of 0.01 s = 3 s.
  const SpeedTrace driven = excursion(12.99, 13.0, 21.5);
  const TraceTolerance t = trace_tolerance(kSteadyTarget, driven);
  EXPECT_EQ(t.violations, 1);
  EXPECT_NEAR(t.violation_time_s, 3.0, 1e-9);
  EXPECT_EQ(t.short_excursions, 0);
  EXPECT_EQ(drive_quality(kSteadyTarget, driven, nominal_road_load()).tolerance.violations, 1);
}

TEST(DriveQuality, OneSecondExcursionIsShort) {
  // 100 points (10.00 ... 10.99 s) 1.5 m/s slow: an excursion of 1 s < 2 s, the allowance.
  const TraceTolerance t = trace_tolerance(kSteadyTarget, excursion(10.99, 11.0, 18.5));
  EXPECT_EQ(t.violations, 0);
  EXPECT_EQ(t.violation_time_s, 0.0);
  EXPECT_EQ(t.short_excursions, 1);
  EXPECT_NEAR(t.short_excursion_time_s, 1.0, 1e-9);
}

TEST(DriveQuality, ClosedThrottleWorkOfAConstantDeceleration) {
  // 20 → 0 m/s at −2 m/s² over 10 s (100 m), nominal road load: F = 107.8 + 0.5 v + 0.48 v² −
  // 2000 < 0 throughout, so the tractive work is 0 and the closed throttle absorbs
  //   ∫ (1892.2 − 0.5 v − 0.48 v²) v dt,  dt = dv/2:
  //   = ½ [1892.2 v²/2 − 0.5 v³/3 − 0.48 v⁴/4] at v = 20 = ½ (378440 − 1333.33 − 19200)
  //   = 178953.33 J over 0.1 km → 1789533.3 J/km.
  // The trapezoid rule's error on the cubic f(t) = (...)v is h²/12 |f'(10) − f'(0)| =
  // 0.01/12 · 2 |1296.2 − 1892.2| ≈ 1.0 J (0.1 % of a J per m: 10 J/km); the ends are affine.
  const SpeedTrace target{{0.0, 10.0}, {20.0, 0.0}};
  const DriveQualityResult r = drive_quality(target, target, nominal_road_load());
  EXPECT_NEAR(r.driven.distance_m, 100.0, 1e-10);
  EXPECT_EQ(r.energy.tractive_j_per_km, 0.0);
  const double exact = 0.5 * (1892.2 * 200.0 - 0.5 * 8000.0 / 3.0 - 0.12 * 160000.0) * 10.0;
  EXPECT_NEAR(r.energy.closed_throttle_j_per_km, exact, 11.0);
}

TEST(DriveQuality, RoadLoadDefaultsAreTable1) {
  // data/paper.toml table1: mu = 0.011, m = 1000 kg, g = 9.8 m/s², b_w = 0.035 N s, r_tire =
  // 0.07 m, alpha = 0.48 N/(m/s)²: F0 = 0.011·1000·9.8 = 107.8 N, F1 = 0.035/0.07 = 0.5 N s/m.
  const RoadLoad r = nominal_road_load();
  EXPECT_NEAR(r.f0_n, 107.8, 4 * kEps * 107.8);
  EXPECT_NEAR(r.f1_n_per_mps, 0.5, 4 * kEps);
  EXPECT_EQ(r.f2_n_per_mps2, 0.48);
  EXPECT_EQ(r.test_mass_kg, 1000.0);
  // Upper column: mu 0.012, m 1250, b_w 0.04, r_tire 0.09, alpha 0.56.
  const RoadLoad u = road_load_from_parameters(plant::upper_parameters());
  EXPECT_NEAR(u.f0_n, 0.012 * 1250.0 * 9.8, 4 * kEps * 147.0);
  EXPECT_NEAR(u.f1_n_per_mps, 0.04 / 0.09, 4 * kEps);
  EXPECT_EQ(u.f2_n_per_mps2, 0.56);
  EXPECT_EQ(u.test_mass_kg, 1250.0);
}

TEST(DriveQuality, PreprocessingKeepsAffineSpeedsAndCutsStandstillNoise) {
  const SpeedTrace ramp{{0.0, 1.0}, {3.0, 4.0}};
  const std::vector<double> v = j2951_preprocess(ramp, 0.0, 11);
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_NEAR(v[k], 3.0 + 0.1 * static_cast<double>(k), 8 * kEps * 4.0) << k;
  }
  // 0.02 m/s of noise at standstill is no distance.
  const SpeedTrace idle{{0.0, 5.0}, {0.02, 0.02}};
  for (double x : j2951_preprocess(idle, 0.0, 51)) EXPECT_EQ(x, 0.0);
  // A 5-sample window: a single 1 m/s spike in 0 spreads to 0.2 m/s over 5 samples.
  const SpeedTrace spike{{0.0, 0.9, 1.0, 1.1, 2.0}, {0.0, 0.0, 1.0, 0.0, 0.0}};
  const std::vector<double> s = j2951_preprocess(spike, 0.0, 21);
  for (std::size_t k = 8; k <= 12; ++k) EXPECT_NEAR(s[k], 0.2, 4 * kEps) << k;
  EXPECT_EQ(s[7], 0.0);
  EXPECT_EQ(s[13], 0.0);
}

TEST(DriveQuality, BadInputThrowsNamingTheValue) {
  const SpeedTrace good = urban_cycle();
  const RoadLoad rl = nominal_road_load();
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, SpeedTrace{{0, 1, 2}, {0, 1}}, rl);
            }).find("sizes differ"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(SpeedTrace{{0, 2, 2}, {0, 1, 1}}, good, rl);
            }).find("t = 2 s does not increase"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, SpeedTrace{{0, 110}, {std::nan(""), 0}}, rl);
            }).find("v = nan"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, SpeedTrace{{0}, {0}}, rl);
            }).find("1 samples; at least 2"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, SpeedTrace{{0, 100}, {0, 0}}, rl);
            }).find("the driven trace at 100 s"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, SpeedTrace{{0, 110}, {0, -1}}, rl);
            }).find("v = -1 m/s is negative"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, good, RoadLoad{-1.0, 0.5, 0.48, 1000});
            }).find("F0 (N) = -1"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] {
              drive_quality(good, good, RoadLoad{1.0, 0.5, 0.48, 0.0});
            }).find("test mass (kg) = 0"),
            std::string::npos);
  DriveQualityOptions even;
  even.smoothing_samples = 4;
  EXPECT_NE(thrown_message([&] { drive_quality(good, good, rl, even); }).find("= 4 must be odd"),
            std::string::npos);
  // Within half a 10 Hz period, the spans count as the same.
  EXPECT_NO_THROW(drive_quality(good, SpeedTrace{{0.04, 109.96}, {0, 0}}, rl));
}

TEST(DriveQuality, SpanIsBoundedBeforeAnythingIsAllocated) {
  // Two rows 0 and 1e9 s apart (issue 28: exit 3, out of memory; 1e7 s needed ~24 GB): the
  // tolerance grid of 0.01 s would hold 1e11 points, beyond core::kMaxDriveQualitySamples =
  // 1e7; refused with the span and the limit named, as bad input.
  const SpeedTrace far{{0.0, 1e9}, {0.0, 0.0}};
  const RoadLoad rl = nominal_road_load();
  const std::string m = thrown_message([&] { drive_quality(far, far, rl); });
  EXPECT_NE(m.find("100000000001 grid points at 0.01 s, beyond the limit of 1e+07"),
            std::string::npos)
      << m;
  EXPECT_NE(thrown_message([&] { trace_tolerance(far, far); }).find("beyond the limit"),
            std::string::npos);
  // The limit is an option (--max-samples): urban_cycle() spans 110 s, 11,001 points.
  DriveQualityOptions small;
  small.max_samples = 11000;
  EXPECT_NE(thrown_message([&] {
              drive_quality(urban_cycle(), urban_cycle(), rl, small);
            }).find("11001 grid points"),
            std::string::npos);
  small.max_samples = 11001;
  EXPECT_NO_THROW(drive_quality(urban_cycle(), urban_cycle(), rl, small));
}

TEST(DriveQuality, TraceCsvHasTheHeaderTV) {
  const SpeedTrace t = parse_speed_trace_csv("\xEF\xBB\xBF\nt, v\r\n0,1\n2,3\n", "mem");
  EXPECT_EQ(t.t, (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(t.v, (std::vector<double>{1.0, 3.0}));
  EXPECT_THROW(parse_speed_trace_csv("t,v_ref\n0,1\n", "mem"), CsvError);
  try {
    parse_speed_trace_csv("t,v\n0,1\n1,-2\n", "trace.csv");
    FAIL() << "no throw";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(std::string(e.what()),
              "trace.csv:3: negative speed in column v (m/s; the vehicle has no reverse) '-2'");
  }
  EXPECT_THROW(parse_speed_trace_csv("\n\n", "mem"), CsvError);
}

}  // namespace
}  // namespace hevctl::sim
