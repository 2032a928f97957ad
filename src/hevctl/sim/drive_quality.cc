// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/drive_quality.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/sim/profiles.h"

namespace hevctl::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string value_text(double x) { return core::format_value(x); }

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// (a − b)/b × 100, NaN when b = 0.
double rating_pct(double a, double b) { return b == 0.0 ? kNaN : (a - b) / b * 100.0; }

// Number of points of the grid start + k step, k = 0.., that lie in [start, end] (the end
// included up to rounding).
std::size_t grid_points(double start, double end, double step) {
  return static_cast<std::size_t>(std::floor((end - start) / step + 1e-9)) + 1;
}

std::vector<double> sample(const PiecewiseLinear& f, double start, double step, std::size_t n) {
  std::vector<double> out(n);
  // Increasing arguments: the hinted evaluation, O(1) a point, the same values to the bit.
  std::size_t hint = 0;
  for (std::size_t k = 0; k < n; ++k) out[k] = f(start + static_cast<double>(k) * step, hint);
  return out;
}

// Sliding extreme over the window [i − half, i + half] ∩ [0, n − 1] (monotone deque, O(n)).
template <class Better>
std::vector<double> sliding_extreme(const std::vector<double>& x, std::size_t half, Better better) {
  const std::size_t n = x.size();
  std::vector<double> out(n);
  std::deque<std::size_t> window;  // indices, their values in "better" order from the front
  std::size_t next = 0;            // next index to enter the window
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t last = std::min(n - 1, i + half);
    for (; next <= last; ++next) {
      while (!window.empty() && !better(x[window.back()], x[next])) window.pop_back();
      window.push_back(next);
    }
    const std::size_t first = i >= half ? i - half : 0;
    while (window.front() < first) window.pop_front();
    out[i] = x[window.front()];
  }
  return out;
}

struct CommonSpan {
  double start;
  double end;
};

CommonSpan common_span(const SpeedTrace& target, const SpeedTrace& driven,
                       const DriveQualityOptions& o) {
  const double slack = 0.5 / o.sample_rate_hz + 1e-9;
  const double t0 = target.t.front();
  const double t1 = target.t.back();
  const double d0 = driven.t.front();
  const double d1 = driven.t.back();
  require(std::abs(t0 - d0) <= slack,
          "drive quality: the traces do not cover the same time span: the target starts at " +
              value_text(t0) + " s, the driven trace at " + value_text(d0) + " s (more than " +
              value_text(0.5 / o.sample_rate_hz) + " s apart)");
  require(std::abs(t1 - d1) <= slack,
          "drive quality: the traces do not cover the same time span: the target ends at " +
              value_text(t1) + " s, the driven trace at " + value_text(d1) + " s (more than " +
              value_text(0.5 / o.sample_rate_hz) + " s apart)");
  // Bounded before anything is allocated: the tolerance grid covers the target's span, the
  // 10 Hz grid the common one.
  const double step = std::min(o.tolerance_grid_s, 1.0 / o.sample_rate_hz);
  const double points = (std::max(t1, d1) - std::min(t0, d0)) / step + 1.0;
  require(points <= o.max_samples,
          "drive quality: the traces span " + value_text(std::min(t0, d0)) + " to " +
              value_text(std::max(t1, d1)) + " s, " + value_text(std::ceil(points)) +
              " grid points at " + value_text(step) + " s, beyond the limit of " +
              value_text(o.max_samples) + " (core::kMaxDriveQualitySamples; --max-samples N)");
  const CommonSpan span{std::max(t0, d0), std::min(t1, d1)};
  require(span.end - span.start >= 1.0 / o.sample_rate_hz - 1e-9,
          "drive quality: the common span [" + value_text(span.start) + ", " +
              value_text(span.end) + "] s is shorter than one sample period (" +
              value_text(1.0 / o.sample_rate_hz) + " s)");
  return span;
}

}  // namespace

void validate(const SpeedTrace& trace, std::string_view what) {
  const std::string name(what);
  require(trace.t.size() == trace.v.size(), name + ": " + std::to_string(trace.t.size()) +
                                                " times but " + std::to_string(trace.v.size()) +
                                                " speeds (sizes differ)");
  require(trace.t.size() >= 2,
          name + ": " + std::to_string(trace.t.size()) + " samples; at least 2 are needed");
  // The messages are built only for a failing sample: a logged run has 10^5 or more.
  for (std::size_t i = 0; i < trace.t.size(); ++i) {
    const double t = trace.t[i];
    const double v = trace.v[i];
    const bool increasing = i == 0 || t > trace.t[i - 1];
    if (std::isfinite(t) && std::isfinite(v) && v >= 0.0 && increasing) continue;
    const std::string at = name + ": sample " + std::to_string(i) + ": ";
    require(std::isfinite(t), at + "time t = " + value_text(t) + " is not finite");
    require(std::isfinite(v), at + "speed v = " + value_text(v) + " is not finite");
    require(v >= 0.0, at + "speed v = " + value_text(v) + " m/s is negative (no reverse gear)");
    require(increasing, at + "time t = " + value_text(t) +
                            " s does not increase (the one before is " +
                            value_text(trace.t[i - 1]) + " s)");
  }
}

void validate(const RoadLoad& r) {
  const auto check = [](const char* name, double value, bool positive) {
    require(std::isfinite(value) && (positive ? value > 0.0 : value >= 0.0),
            std::string("road load: ") + name + " = " + value_text(value) + " must be finite and " +
                (positive ? "> 0" : ">= 0"));
  };
  check("F0 (N)", r.f0_n, false);
  check("F1 (N/(m/s))", r.f1_n_per_mps, false);
  check("F2 (N/(m/s)^2)", r.f2_n_per_mps2, false);
  check("test mass (kg)", r.test_mass_kg, true);
}

RoadLoad road_load_from_parameters(const plant::Parameters& p) {
  plant::validate(p);
  return {p.mu * p.m * p.g, p.b_w / p.r_tire, p.alpha, p.m};
}

void validate(const DriveQualityOptions& o) {
  const auto positive = [](const char* name, double value) {
    require(std::isfinite(value) && value > 0.0, std::string("drive quality options: ") + name +
                                                     " = " + value_text(value) +
                                                     " must be finite and > 0");
  };
  positive("sample_rate_hz", o.sample_rate_hz);
  positive("tolerance_mps", o.tolerance_mps);
  positive("tolerance_window_s", o.tolerance_window_s);
  positive("short_excursion_s", o.short_excursion_s);
  positive("tolerance_grid_s", o.tolerance_grid_s);
  positive("max_samples", o.max_samples);
  require(std::isfinite(o.standstill_speed_mps) && o.standstill_speed_mps >= 0.0,
          "drive quality options: standstill_speed_mps = " + value_text(o.standstill_speed_mps) +
              " must be finite and >= 0");
  require(o.smoothing_samples >= 1 && o.smoothing_samples % 2 == 1,
          "drive quality options: smoothing_samples = " + std::to_string(o.smoothing_samples) +
              " must be odd and >= 1 (a centred window)");
}

std::vector<double> j2951_preprocess(const SpeedTrace& trace, double start_s, std::size_t samples,
                                     const DriveQualityOptions& o) {
  validate(o);
  const PiecewiseLinear f(trace.t, trace.v);
  const std::vector<double> raw = sample(f, start_s, 1.0 / o.sample_rate_hz, samples);
  const std::size_t n = raw.size();
  const auto half = static_cast<std::size_t>(o.smoothing_samples / 2);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min({half, i, n - 1 - i});  // the window shrinks at the ends
    double sum = 0.0;
    for (std::size_t j = i - k; j <= i + k; ++j) sum += raw[j];
    const double v = sum / static_cast<double>(2 * k + 1);
    out[i] = v < o.standstill_speed_mps ? 0.0 : v;
  }
  return out;
}

TraceSums j2951_sums(const std::vector<double>& v, const RoadLoad& r,
                     const DriveQualityOptions& o) {
  validate(r);
  validate(o);
  require(v.size() >= 2,
          "j2951_sums: " + std::to_string(v.size()) + " samples; at least 2 are needed");
  const double dt = 1.0 / o.sample_rate_hz;
  const std::size_t n = v.size();
  TraceSums s;
  for (std::size_t k = 0; k < n; ++k) {
    double a = 0.0;
    if (k == 0) {
      a = (v[1] - v[0]) / dt;
    } else if (k == n - 1) {
      a = (v[n - 1] - v[n - 2]) / dt;
    } else {
      a = (v[k + 1] - v[k - 1]) / (2.0 * dt);
    }
    const double w = (k == 0 || k == n - 1) ? 0.5 * dt : dt;
    const double force =
        r.f0_n + r.f1_n_per_mps * v[k] + r.f2_n_per_mps2 * v[k] * v[k] + r.test_mass_kg * a;
    const double power = force * v[k];
    const double inertial_power = r.test_mass_kg * a * v[k];
    s.cycle_energy_j += w * std::max(power, 0.0);
    s.negative_work_j += w * std::max(-power, 0.0);
    s.distance_m += w * v[k];
    s.abs_speed_change_mps += w * std::abs(a);
    s.inertial_work_j += w * std::max(inertial_power, 0.0);
  }
  return s;
}

TraceTolerance trace_tolerance(const SpeedTrace& target, const SpeedTrace& driven,
                               const DriveQualityOptions& o) {
  validate(target, "target trace");
  validate(driven, "driven trace");
  validate(o);
  const CommonSpan span = common_span(target, driven, o);
  const double h = o.tolerance_grid_s;
  const std::size_t m = grid_points(span.start, span.end, h);
  const PiecewiseLinear target_f(target.t, target.v);
  const PiecewiseLinear driven_f(driven.t, driven.v);
  // The window is clipped to the target's span: sample the target over all of it, on the
  // grid extended to the left of the common start.
  const auto offset = static_cast<std::size_t>(
      std::max(0.0, std::floor((span.start - target.t.front()) / h + 1e-9)));
  const double target_start = span.start - static_cast<double>(offset) * h;
  const std::size_t target_points = grid_points(target_start, target.t.back(), h);
  const std::vector<double> vt = sample(target_f, target_start, h, target_points);
  const auto half = static_cast<std::size_t>(std::llround(o.tolerance_window_s / h));
  const std::vector<double> hi = sliding_extreme(vt, half, std::greater<>());
  const std::vector<double> lo = sliding_extreme(vt, half, std::less<>());
  const auto allowance = static_cast<std::size_t>(std::llround(o.short_excursion_s / h));

  TraceTolerance out;
  std::size_t run = 0;
  const auto close_run = [&] {
    if (run == 0) return;
    const double duration = static_cast<double>(run) * h;
    if (run >= allowance) {
      ++out.violations;
      out.violation_time_s += duration;
    } else {
      ++out.short_excursions;
      out.short_excursion_time_s += duration;
    }
    run = 0;
  };
  std::size_t driven_hint = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = std::min(j + offset, target_points - 1);
    const double v = driven_f(span.start + static_cast<double>(j) * h, driven_hint);
    const bool outside = v > hi[i] + o.tolerance_mps || v < lo[i] - o.tolerance_mps;
    if (outside) {
      ++run;
    } else {
      close_run();
    }
  }
  close_run();
  return out;
}

DriveQualityResult drive_quality(const SpeedTrace& target, const SpeedTrace& driven,
                                 const RoadLoad& road_load, const DriveQualityOptions& o) {
  validate(target, "target trace");
  validate(driven, "driven trace");
  validate(road_load);
  validate(o);
  const CommonSpan span = common_span(target, driven, o);
  DriveQualityResult r;
  r.start_s = span.start;
  r.end_s = span.end;
  r.samples = grid_points(span.start, span.end, 1.0 / o.sample_rate_hz);
  const std::vector<double> vt = j2951_preprocess(target, span.start, r.samples, o);
  const std::vector<double> vd = j2951_preprocess(driven, span.start, r.samples, o);
  r.target = j2951_sums(vt, road_load, o);
  r.driven = j2951_sums(vd, road_load, o);

  DriveQualityRatings& q = r.ratings;
  q.er_pct = rating_pct(r.driven.cycle_energy_j, r.target.cycle_energy_j);
  q.dr_pct = rating_pct(r.driven.distance_m, r.target.distance_m);
  q.ascr_pct = rating_pct(r.driven.abs_speed_change_mps, r.target.abs_speed_change_mps);
  q.iwr_pct = rating_pct(r.driven.inertial_work_j, r.target.inertial_work_j);
  const bool eer_defined =
      r.driven.cycle_energy_j > 0.0 && r.target.cycle_energy_j > 0.0 && r.target.distance_m > 0.0;
  q.eer_pct = eer_defined ? (1.0 - (r.driven.distance_m / r.driven.cycle_energy_j) /
                                       (r.target.distance_m / r.target.cycle_energy_j)) *
                                100.0
                          : kNaN;
  double sq = 0.0;
  for (std::size_t k = 0; k < r.samples; ++k) sq += (vd[k] - vt[k]) * (vd[k] - vt[k]);
  q.rmsse_mps = std::sqrt(sq / static_cast<double>(r.samples));

  r.tolerance = trace_tolerance(target, driven, o);
  const double km = r.driven.distance_m / 1000.0;
  r.energy.tractive_j_per_km = km > 0.0 ? r.driven.cycle_energy_j / km : kNaN;
  r.energy.closed_throttle_j_per_km = km > 0.0 ? r.driven.negative_work_j / km : kNaN;
  return r;
}

SpeedTrace parse_speed_trace_csv(std::string_view text, std::string_view source) {
  SpeedKnots k = parse_speed_csv(text, source, "v");
  return {std::move(k.t), std::move(k.v)};
}

SpeedTrace read_speed_trace_csv(const std::filesystem::path& path) {
  SpeedKnots k = read_speed_csv(path, "v");
  return {std::move(k.t), std::move(k.v)};
}

}  // namespace hevctl::sim
