// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Inputs of a closed-loop run: the speed (or throttle-angle) reference r(t) and the road grade
// β(t) or β(x). Each profile exposes its breakpoints — the times (or distances) where it is not
// smooth — so that an integrator can stop and restart there.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hevctl::sim {

/// Malformed CSV input. what() reads "FILE:LINE: reason 'value'"; line is 1-based, 0 when the
/// file as a whole is at fault (missing, empty).
class CsvError : public std::invalid_argument {
 public:
  CsvError(std::string file, int line, std::string value, const std::string& reason);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  /// The offending text (a cell, a header, a row), verbatim; what() quotes at most
  /// core::kMaxQuotedChars characters of it (core::excerpt).
  const std::string& value() const { return value_; }

 private:
  std::string file_;
  int line_;
  std::string value_;
};

/// A continuous piecewise-linear function through the knots (x_i, y_i), linear in between
/// and held constant outside [x_0, x_{n-1}]: y(x) = y_0 for x <= x_0, y_{n-1} for x >= x_{n-1}.
/// A value type; evaluation is a binary search, O(log n), and allocates nothing.
class PiecewiseLinear {
 public:
  /// Throws std::invalid_argument when x and y differ in size or are empty, an entry is not
  /// finite, or x is not strictly increasing (naming the index and values).
  PiecewiseLinear(std::vector<double> x, std::vector<double> y);

  double operator()(double x) const;
  /// The slope of the segment containing x (the right derivative at a knot); 0 outside.
  double derivative(double x) const;
  /// The same two with a search hint, for arguments that mostly increase (a simulation's
  /// sample instants): `hint` is the segment the previous call found (start with 0) and is
  /// updated; O(1) when x lies in that segment or the next, a search otherwise. The values are
  /// those of the calls without a hint, to the bit.
  double operator()(double x, std::size_t& hint) const;
  double derivative(double x, std::size_t& hint) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  /// The knots where the function is not smooth: where the slope changes (the two end
  /// knots count when the adjacent segment is not flat, since the function is held beyond).
  std::vector<double> kinks() const;

 private:
  std::size_t segment(double x) const;  // i with x_i <= x < x_{i+1}, clamped to [0, n-2]
  std::size_t segment(double x, std::size_t& hint) const;  // the same, trying hint first
  double interpolate(double x, std::size_t i) const;       // on segment i
  double slope(std::size_t i) const { return slopes_[i]; }
  std::vector<double> x_;
  std::vector<double> y_;
  // (y_{i+1} − y_i) / (x_{i+1} − x_i) of each segment, computed once: a simulation asks for
  // the slope at every sample (empty for a single knot).
  std::vector<double> slopes_;
};

/// r(t) = offset + amplitude sin(2π frequency t + phase).
struct SineReference {
  double offset = 0.0;
  double amplitude = 0.0;
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
};

/// A scalar reference signal of time: a speed reference in m/s, or a throttle-angle
/// reference in rad. A value type; evaluation allocates nothing.
class ReferenceProfile {
 public:
  ReferenceProfile(PiecewiseLinear shape, std::string name);
  ReferenceProfile(const SineReference& shape, std::string name);

  double value(double t) const;
  /// dr/dt (the right derivative at a breakpoint).
  double derivative(double t) const;
  /// value(), derivative() and next_breakpoint() with a search hint for times that mostly
  /// increase (PiecewiseLinear's hinted calls; one hint per sequence of times, start with 0):
  /// the same values to the bit, O(1) from one sample instant to the next.
  double value(double t, std::size_t& hint) const;
  double derivative(double t, std::size_t& hint) const;
  double next_breakpoint(double t, std::size_t& hint) const;
  /// Whether r is piecewise linear (linear between breakpoints()); false for the sine.
  bool piecewise_linear() const { return std::holds_alternative<PiecewiseLinear>(shape_); }
  /// Sorted times where value() is not smooth (jumps of dr/dt); empty for the sine.
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// The first breakpoint strictly after t, or +inf.
  double next_breakpoint(double t) const;
  const std::string& name() const { return name_; }
  /// The shape, for callers that need it (the step-metric window uses the knots).
  const std::variant<PiecewiseLinear, SineReference>& shape() const { return shape_; }

 private:
  std::variant<PiecewiseLinear, SineReference> shape_;
  std::vector<double> breakpoints_;
  std::string name_;
};

/// The paper's drive profile (§6, Figs 8–11): 20 m/s for 0–6 s, +6 m/s² to 32 m/s reached at
/// 8 s, 32 m/s for 8–12 s, −4 m/s² to 24 m/s reached at 14 s, 24 m/s to 20 s (and held after).
/// Knots (0, 20), (6, 20), (8, 32), (12, 32), (14, 24), (20, 24); breakpoints 6, 8, 12, 14 s.
ReferenceProfile paper_drive_profile();

/// The sinusoidal throttle-angle reference of Fig. 7 (rad). The paper says only that the
/// desired throttle angle is a sinusoid and that the plot spans 0 to about 1.5 rad of the
/// valve's travel [0, π/2]; the figure is missing. Defaults (hevctl's interpretation):
/// θ_ref(t) = 0.75 + 0.7 sin(2π 0.5 t − π/2), i.e. from 0.05 rad (near closed, where the run
/// starts, so there is no initial jump) to 1.45 rad, period 2 s, staying clear of the stops.
struct ThrottleSineOptions {
  double offset_rad = 0.75;
  double amplitude_rad = 0.7;
  double frequency_hz = 0.5;
  double phase_rad = -std::numbers::pi / 2.0;
};
/// Throws std::invalid_argument (naming the values) unless every option is finite,
/// amplitude >= 0, frequency > 0 and [offset − amplitude, offset + amplitude] ⊂ [0, π/2].
ReferenceProfile throttle_sine_reference(const ThrottleSineOptions& options = {});

/// A speed profile from CSV text: a header line `t,v_ref` (s, m/s), then one `t,v_ref` row
/// per knot; linear interpolation, held constant past the ends. Accepted: surrounding
/// whitespace in cells, CRLF line ends, a UTF-8 byte-order mark, blank lines, a leading '+'.
/// Throws CsvError naming `source`, the line and the value for: an empty file, a missing or
/// wrong header, no data rows, a row without exactly two cells, a non-numeric cell, NaN or
/// ±inf (or a number out of double range), a time not strictly greater than the one before,
/// and a negative speed (the vehicle model has no reverse gear).
ReferenceProfile parse_speed_profile_csv(std::string_view text, std::string_view source);
/// Streams `path` and parses it as above: memory for the knots only (16 bytes a row), at most
/// core::kMaxCsvRows rows of at most core::kMaxCsvLineBytes bytes (so /dev/zero is refused
/// after a kilobyte). CsvError with line 0 when the file is missing, a directory or unreadable.
ReferenceProfile read_speed_profile_csv(const std::filesystem::path& path);

/// The knots of a speed CSV under the header `t,SPEED_COLUMN` (the rules of
/// parse_speed_profile_csv, the speeds >= 0): the reference profile's `t,v_ref` and the
/// driven trace's `t,v` (drive_quality.h).
struct SpeedKnots {
  std::vector<double> t;
  std::vector<double> v;
};
SpeedKnots parse_speed_csv(std::string_view text, std::string_view source,
                           std::string_view speed_column);
/// As above, streamed from `path` (read_speed_profile_csv's bounds and errors).
SpeedKnots read_speed_csv(const std::filesystem::path& path, std::string_view speed_column);

/// What a grade profile is a function of.
enum class GradeDomain {
  kTime,      ///< β(t), t in s
  kDistance,  ///< β(x), x the distance travelled in m (the closed loop integrates dx/dt = V)
};

/// Largest accepted |β|: 89° (a grade of 90° is a wall; the model's cos β rolling force
/// vanishes). Grades beyond Table 1's ±30° are accepted with a warning.
inline constexpr double kMaxGradeDeg = 89.0;
/// Table 1's bound on |β|, deg: data/paper.toml table1.beta.magnitude_hi_deg, kept a constant
/// for default arguments (study/test/paper_defaults_test.cc checks that they agree).
inline constexpr double kTable1GradeDeg = 30.0;

/// The paper's random road grade (§2: "β is taken as a random value with variance of π/10
/// radian"), read as variance π/10 rad² (σ = 0.5605 rad = 32.1°) and clipped to Table 1's
/// ±30°, so that about 35 % of the time the grade sits at a clip. The paper gives no
/// spectrum; hevctl uses a stationary first-order Gauss–Markov (Ornstein–Uhlenbeck) process,
/// autocorrelation R(s) = σ² exp(−|s|/τ), i.e. a first-order low-pass spectrum
/// S(ω) = 2σ²τ / (1 + ω²τ²), sampled exactly on a uniform grid,
///   β_0 = μ + σ z_0,   β_{k+1} = μ + φ (β_k − μ) + σ √(1 − φ²) z_{k+1},   φ = exp(−Δ/τ),
/// with z_k standard normal (Box–Muller on 53-bit uniforms from std::mt19937_64, whose
/// output the C++ standard fixes — unlike std::normal_distribution's — so the same seed gives
/// the same bytes on a platform and the same numbers up to libm rounding on any), then
/// clipped and linearly
/// interpolated (held constant past the end of the record). Defaults: by time, τ = 2 s,
/// Δ = 10 ms, over 20 s (the paper's horizon); by distance, τ = 50 m, Δ = 0.25 m, over
/// 1000 m. variance_rad2 and duration_s are data/paper.toml [road] random_variance_rad and
/// [drive_profile] duration (study/test/paper_defaults_test.cc checks); the rest is hevctl's.
struct RandomGradeOptions {
  GradeDomain domain = GradeDomain::kTime;
  double variance_rad2 = std::numbers::pi / 10.0;
  double mean_rad = 0.0;
  /// Symmetric clip, degrees; 0 < clip_deg <= kMaxGradeDeg.
  double clip_deg = kTable1GradeDeg;
  double correlation_time_s = 2.0;
  double grid_step_s = 0.01;
  double duration_s = 20.0;
  double correlation_length_m = 50.0;
  double grid_step_m = 0.25;
  double distance_m = 1000.0;
};

/// `count` samples of the unclipped Gauss–Markov process above with mean 0 (the grid
/// behind GradeProfile::random; exposed for tests of its statistics). Throws
/// std::invalid_argument for count = 0 or a non-positive or non-finite step, correlation or
/// variance.
std::vector<double> gauss_markov_samples(std::size_t count, double step, double correlation,
                                         double variance, std::uint64_t seed);

/// Road grade β in rad (positive uphill), as a function of time or of distance travelled.
/// A value type; evaluation allocates nothing.
class GradeProfile {
 public:
  /// β = 0.
  static GradeProfile none();
  /// β = deg · π/180 throughout. Throws std::invalid_argument for a non-finite value or
  /// |deg| > kMaxGradeDeg; warns beyond ±30°.
  static GradeProfile constant_deg(double deg);
  /// The paper's random grade, documented at RandomGradeOptions. Throws
  /// std::invalid_argument for non-positive or non-finite variance, correlation, step or
  /// length, or a clip outside (0, kMaxGradeDeg].
  static GradeProfile random(std::uint64_t seed, const RandomGradeOptions& options = {});
  /// Piecewise-linear β (rad) through knots in time (s) or distance (m), with notes for
  /// warnings(). Throws std::invalid_argument for a knot beyond ±kMaxGradeDeg.
  static GradeProfile piecewise_linear(GradeDomain domain, PiecewiseLinear beta_rad,
                                       std::string description,
                                       std::vector<std::string> warnings = {});

  GradeDomain domain() const { return domain_; }
  /// β in rad at time t (s) with distance travelled x (m); uses the argument its domain names.
  double beta(double t, double x) const;
  /// The knots where β is not smooth, in s or m by domain; empty for none and constants.
  /// A random grade is kinked at every grid point: its breakpoints are not listed (it is
  /// continuous, and restarting every 10 ms would cost more than the error control does).
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// Notes for the run's assumptions (grades beyond Table 1's ±30°, the clip fraction).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// One line: "none", "constant 10 deg", "random seed=7 (Gauss-Markov, ...)", "file:...".
  const std::string& description() const { return description_; }
  /// The knots (s or m) and β at them (rad); a single knot at 0 for none and constants.
  const std::vector<double>& knots() const { return shape_.x(); }
  const std::vector<double>& knot_values_rad() const { return shape_.y(); }

 private:
  GradeProfile(GradeDomain domain, PiecewiseLinear shape, std::string description);
  GradeDomain domain_ = GradeDomain::kTime;
  PiecewiseLinear shape_;
  std::vector<double> breakpoints_;
  std::vector<std::string> warnings_;
  std::string description_;
};

/// A grade profile from CSV text: header `t,beta_deg` (by time, s), `x,beta_deg` (by
/// distance, m) or `x,altitude_m` (a route's elevation by distance, m), then rows; β in
/// degrees, linear interpolation, held constant past the ends. From an elevation profile h(x)
/// the grade at each knot is β_i = atan((h_{i+1} − h_{i−1})/(x_{i+1} − x_{i−1})) (one-sided at
/// the ends; at least 2 rows), linear in between: a continuous grade whose knots are the
/// route's (exact for a parabolic road with equally spaced knots, where the segments' own
/// atan(Δh/Δx) would jump). The same rejections as parse_speed_profile_csv (the first column
/// strictly increasing), plus |β| > kMaxGradeDeg = 89°; values beyond ±30° are accepted and listed
/// in warnings().
GradeProfile parse_grade_csv(std::string_view text, std::string_view source);
/// Streams `path` and parses it as above (read_speed_profile_csv's bounds and errors).
GradeProfile read_grade_csv(const std::filesystem::path& path);

// The evaluations a simulator's right-hand side makes, inline.

inline std::size_t PiecewiseLinear::segment(double x) const {
  const std::size_t n = x_.size();
  if (n <= 16) {
    // A short table (the paper's profile has 6 knots): a linear scan beats the search.
    std::size_t i = 0;
    while (i + 2 < n && x_[i + 1] <= x) ++i;
    return i;
  }
  // upper_bound: first knot > x; the segment starts one before it.
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const std::size_t i = it == x_.begin() ? 0 : static_cast<std::size_t>(it - x_.begin()) - 1;
  return std::min(i, x_.size() - 2);
}

inline std::size_t PiecewiseLinear::segment(double x, std::size_t& hint) const {
  // Segment i holds x when (i = 0 or x_i <= x) and (i = n − 2 or x < x_{i+1}): the clamped
  // answer of segment(x).
  const std::size_t last = x_.size() - 2;
  const auto holds = [&](std::size_t i) {
    return (i == 0 || x_[i] <= x) && (i == last || x < x_[i + 1]);
  };
  if (hint <= last && holds(hint)) return hint;
  if (hint < last && holds(hint + 1)) return ++hint;
  hint = segment(x);
  return hint;
}

inline double PiecewiseLinear::interpolate(double x, std::size_t i) const {
  const double w = (x - x_[i]) / (x_[i + 1] - x_[i]);
  return y_[i] + w * (y_[i + 1] - y_[i]);
}

inline double PiecewiseLinear::operator()(double x) const {
  if (x_.size() == 1 || x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  return interpolate(x, segment(x));
}

inline double PiecewiseLinear::operator()(double x, std::size_t& hint) const {
  if (x_.size() == 1 || x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  return interpolate(x, segment(x, hint));
}

inline double PiecewiseLinear::derivative(double x, std::size_t& hint) const {
  if (x_.size() == 1 || x < x_.front() || x >= x_.back()) return 0.0;
  return slope(segment(x, hint));
}

inline double ReferenceProfile::value(double t) const {
  if (const auto* p = std::get_if<PiecewiseLinear>(&shape_)) return (*p)(t);
  const auto& s = std::get<SineReference>(shape_);
  return s.offset +
         s.amplitude * std::sin(2.0 * std::numbers::pi * s.frequency_hz * t + s.phase_rad);
}

inline double ReferenceProfile::value(double t, std::size_t& hint) const {
  if (const auto* p = std::get_if<PiecewiseLinear>(&shape_)) return (*p)(t, hint);
  return value(t);
}

inline double ReferenceProfile::derivative(double t, std::size_t& hint) const {
  if (const auto* p = std::get_if<PiecewiseLinear>(&shape_)) return p->derivative(t, hint);
  return derivative(t);
}

inline double ReferenceProfile::next_breakpoint(double t, std::size_t& hint) const {
  // hint: the index of the first breakpoint > t (breakpoints_.size() when there is none).
  const std::size_t n = breakpoints_.size();
  const auto holds = [&](std::size_t j) {
    return j <= n && (j == 0 || breakpoints_[j - 1] <= t) && (j == n || t < breakpoints_[j]);
  };
  if (!holds(hint)) {
    if (holds(hint + 1)) {
      ++hint;
    } else {
      hint = static_cast<std::size_t>(
          std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t) - breakpoints_.begin());
    }
  }
  return hint == n ? std::numeric_limits<double>::infinity() : breakpoints_[hint];
}

inline double GradeProfile::beta(double t, double x) const {
  return shape_(domain_ == GradeDomain::kTime ? t : x);
}

}  // namespace hevctl::sim
