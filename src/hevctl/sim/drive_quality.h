// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Drive quality of a driven speed trace against its target: the SAE J2951 ratings, EPA's
// speed-trace tolerance and the energy at the wheels per km (docs/drive-quality.md).
//
// Sources. SAE J2951 (2011, revised 2014), "Drive Quality Evaluation for Chassis Dynamometer
// Testing", is not freely published; the definitions below follow its published descriptions:
// the WLTP GTR No. 15 / EU 2017/1151 Sub-Annex 6 drive-trace indices (which take IWR and RMSSE
// from J2951), JARI's WLTP-06-16e "Study on Applicability of Driving Index (defined in SAE
// J2951) to WLTC" (2014), Ford's WLTP-11-22e "Driving Trace Index", and TN Lab's "A Guide to
// SAE J2951". Subscripts D (driven) and T (target):
//
//   cycle energy        CE  = Σ_k w_k max(F_k v_k, 0),  F_k = F0 + F1 v_k + F2 v_k² + m a_k
//   distance            D   = Σ_k w_k v_k
//   absolute speed ch.  ASC = Σ_k w_k |a_k|
//   inertial work       IW  = Σ_k w_k max(m a_k v_k, 0)
//   ER   = (CE_D − CE_T) / CE_T × 100 %         energy rating
//   DR   = (D_D − D_T) / D_T × 100 %            distance rating
//   EER  = (1 − (D_D/CE_D) / (D_T/CE_T)) × 100 % energy economy rating
//                                                = (1 − (1 + DR/100)/(1 + ER/100)) × 100
//   ASCR = (ASC_D − ASC_T) / ASC_T × 100 %      absolute speed change rating
//   IWR  = (IW_D − IW_T) / IW_T × 100 %         inertial work rating
//   RMSSE = sqrt(mean_k (v_D,k − v_T,k)²), m/s  root-mean-square speed error
//
// Signs: a positive rating means the driven trace has more (energy, distance, speed change,
// inertial work) than the target; a positive EER means less distance per unit of energy than
// the target, i.e. a less economical drive. A rating whose reference (CE_T, D_T, ASC_T, IW_T) is
// zero does not exist and is NaN.
//
// Pre-processing, applied to each trace separately (J2951 as published; the window and the
// cut-off are hevctl's reading, stated in J2951Options):
//   1. linear interpolation to 10 Hz on the common grid t_k = t_0 + k/10 s over the span both
//      traces cover;
//   2. a centred moving average of 5 samples (0.5 s), shrinking symmetrically at the ends;
//   3. speeds below 0.03 m/s set to 0 (standstill noise), then
//   4. a_k by central differences (v_{k+1} − v_{k−1})/(2Δt), one-sided at the two ends, and the
//      sums with trapezoid weights w_k = Δt (interior), Δt/2 (ends).
// A symmetric average maps an affine speed to itself, so a ramp keeps its slope; the
// trapezoid weights make D exact for a speed linear between grid points.

#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

#include "hevctl/core/limits.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::sim {

/// A speed trace: times t (s, strictly increasing) and speeds v (m/s, >= 0) at them, linear in
/// between. A target (cycle) or a driven (recorded) trace.
struct SpeedTrace {
  std::vector<double> t;
  std::vector<double> v;
};

/// Throws std::invalid_argument, naming `what` and the offending index and value, when t and v
/// differ in size, there are fewer than 2 samples, a value is not finite, t is not strictly
/// increasing, or a speed is negative.
void validate(const SpeedTrace& trace, std::string_view what);

/// Chassis-dynamometer road load F(v) = F0 + F1 v + F2 v² (N) and the test mass whose inertia
/// m a the dynamometer simulates (J2951's "target coefficients" A, B, C and ETW).
struct RoadLoad {
  double f0_n = 0.0;           ///< F0, N
  double f1_n_per_mps = 0.0;   ///< F1, N/(m/s)
  double f2_n_per_mps2 = 0.0;  ///< F2, N/(m/s)²
  double test_mass_kg = 0.0;   ///< m, kg (> 0)
};

/// Throws std::invalid_argument naming the coefficient unless F0, F1, F2 >= 0 and m > 0, all
/// finite.
void validate(const RoadLoad& road_load);

/// The road load of the vehicle model (plant/vehicle_model.h, eqs 18, 23-25) on a level road
/// above the low-speed fade: F0 = μ m g (eq 23), F1 = b_w / r_tire (eq 25), F2 = α (eq 24),
/// test mass m (eq 18, no rotating-inertia allowance: the model has none; J2951's effective
/// mass 1.015 m can be passed as the test mass instead). Table 1 nominal: F0 = 107.8 N,
/// F1 = 0.5 N s/m, F2 = 0.48 N s²/m², m = 1000 kg. Validates p (plant::validate).
RoadLoad road_load_from_parameters(const plant::Parameters& p);

/// The pre-processing and tolerance constants. The defaults are the published ones; tests
/// and studies may vary them.
struct DriveQualityOptions {
  /// J2951's analysis rate, Hz.
  double sample_rate_hz = 10.0;
  /// Length of the centred moving average, samples (odd; 1 = no smoothing). 5 samples =
  /// 0.5 s at 10 Hz: the window of the published J2951 implementations (JARI, the industry
  /// spreadsheets); odd, so that it is centred and does not shift the trace in time.
  int smoothing_samples = 5;
  /// Speeds below this after smoothing are set to 0, m/s (0.03 m/s = 0.108 km/h, the cut-off
  /// of the same implementations): a standing vehicle's sensor noise is not distance.
  double standstill_speed_mps = 0.03;
  /// EPA's speed tolerance: 2 mph = 0.89408 m/s exactly (40 CFR 86.115-78(b)(1), 1066.425(b)).
  double tolerance_mps = 0.89408;
  /// The ±window around each instant over which the target's highest and lowest speeds bound
  /// the band, s (1 s in the regulation).
  double tolerance_window_s = 1.0;
  /// Excursions shorter than this are allowed (the regulation's "less than 2 seconds on any
  /// occasion"), s.
  double short_excursion_s = 2.0;
  /// Step of the fine grid on which the tolerance is checked, s. The band is exact at the grid
  /// points when the target's knots lie on the grid (1 Hz and 10 Hz tables do).
  double tolerance_grid_s = 0.01;
  /// The most grid points an evaluation may take (the finer of the 10 Hz and the tolerance
  /// grid, over both traces' span): about 24 bytes each. drive_quality() and trace_tolerance()
  /// refuse longer spans before allocating (std::invalid_argument naming the span and the
  /// limit); `hevctl drive-quality --max-samples N` sets it.
  double max_samples = core::kMaxDriveQualitySamples;
};

/// Throws std::invalid_argument naming the option unless the rate, cut-off, tolerance, window,
/// allowance and grid step are finite and > 0 (cut-off >= 0) and smoothing_samples is odd and
/// >= 1.
void validate(const DriveQualityOptions& options);

/// The six J2951 ratings (percent, and m/s for RMSSE); NaN where the reference is zero.
struct DriveQualityRatings {
  double er_pct = 0.0;
  double dr_pct = 0.0;
  double eer_pct = 0.0;
  double ascr_pct = 0.0;
  double iwr_pct = 0.0;
  double rmsse_mps = 0.0;
};

/// The sums of one pre-processed trace (the terms of the ratings).
struct TraceSums {
  double cycle_energy_j = 0.0;        ///< CE = Σ w max(F v, 0), J
  double negative_work_j = 0.0;       ///< Σ w max(−F v, 0), J (a positive number)
  double distance_m = 0.0;            ///< D = Σ w v, m
  double abs_speed_change_mps = 0.0;  ///< ASC = Σ w |a|, m/s
  double inertial_work_j = 0.0;       ///< IW = Σ w max(m a v, 0), J
};

/// EPA's speed-trace tolerance (40 CFR 86.115-78(b), 1066.425(b)): at each instant t the driven
/// speed must lie in [min v_T − tol, max v_T + tol], min and max over [t − 1 s, t + 1 s] ∩
/// the target's span. Checked at the points of a grid of step h (tolerance_grid_s) over the
/// common span, both traces linearly interpolated (not smoothed). An excursion is a maximal run
/// of consecutive grid points strictly outside the band; its duration is (number of points) × h.
/// Excursions of less than 2 s are allowed by the regulation and counted apart.
struct TraceTolerance {
  int violations = 0;                   ///< excursions lasting >= 2 s
  double violation_time_s = 0.0;        ///< their total duration, s
  int short_excursions = 0;             ///< excursions of < 2 s (the allowance)
  double short_excursion_time_s = 0.0;  ///< their total duration, s
};

/// Work at the wheels per km of the driven trace (pre-processed as for J2951, with its road
/// load): the positive tractive work CE_D / D_D, and the work that the closed throttle (for a
/// recorded trace: the brakes, the engine's overrun drag, the road load) must absorb, the
/// negative part of the road-load + inertia work, Σ w max(−F v, 0) / D_D. J/km; NaN for D_D = 0.
struct TraceEnergy {
  double tractive_j_per_km = 0.0;
  double closed_throttle_j_per_km = 0.0;
};

struct DriveQualityResult {
  DriveQualityRatings ratings;
  TraceTolerance tolerance;
  TraceEnergy energy;
  TraceSums target;
  TraceSums driven;
  double start_s = 0.0;  ///< the common span analysed, s
  double end_s = 0.0;
  std::size_t samples = 0;  ///< 10 Hz samples in the span
};

/// Steps 1-3 of the pre-processing: `trace` at t_0 + k Δt, k = 0..n−1, Δt = 1/rate, smoothed
/// and cut off at standstill. `start_s` and `samples` define the grid.
std::vector<double> j2951_preprocess(const SpeedTrace& trace, double start_s, std::size_t samples,
                                     const DriveQualityOptions& options = {});

/// The sums of a pre-processed 10 Hz speed sequence (step 4), with the road load.
TraceSums j2951_sums(const std::vector<double>& v, const RoadLoad& road_load,
                     const DriveQualityOptions& options = {});

/// The tolerance check alone, over the common span of the two traces.
TraceTolerance trace_tolerance(const SpeedTrace& target, const SpeedTrace& driven,
                               const DriveQualityOptions& options = {});

/// Everything: ratings, tolerance and energy of `driven` against `target`.
///
/// Throws std::invalid_argument (naming the value) for an invalid trace (validate(trace)), road
/// load or options, or traces that do not cover the same time span: their first times, and
/// their last times, must agree to within half a 10 Hz period (0.05 s). The analysis runs over
/// the span both cover.
DriveQualityResult drive_quality(const SpeedTrace& target, const SpeedTrace& driven,
                                 const RoadLoad& road_load,
                                 const DriveQualityOptions& options = {});

/// A driven trace from CSV text: header `t,v` (s, m/s), then rows, read by
/// parse_speed_profile_csv's rules (CsvError naming the source, line and value).
SpeedTrace parse_speed_trace_csv(std::string_view text, std::string_view source);
/// Reads `path` and parses it as above.
SpeedTrace read_speed_trace_csv(const std::filesystem::path& path);

}  // namespace hevctl::sim
