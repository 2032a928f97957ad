// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl::sim: the metric integrals of an event-located run by Gauss quadrature
// of the solver's dense output.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/core/scalar_search.h"
#include "hevctl/sim/metrics.h"

namespace hevctl::sim::detail {

// The integrals of sim::MetricQuadrature for the event-located run, by quadrature of the
// solver's dense output over each internal step instead of six more ODE states (which would
// enlarge CVODE's Newton system from 9 to 15 unknowns). Over a step the dense output is a
// polynomial of degree q <= 5 in t, and so are e = r − V (r is linear inside a step: the
// integration restarts at its breakpoints), e_a (linear in the state, or frozen at a limit)
// and dθ/dt: 3-point Gauss–Legendre integrates them exactly, and e², e_a², t|e| (degree <= 10)
// to far below the interpolation error. The kinks of |e|, |e_a|, |dθ/dt| are located on the
// dense output (TOMS 748, Boost.Math toms748_solve, through core/scalar_search.h) and each
// piece between them integrated separately, so they cost the solver nothing. A zero crossing
// is detected as a sign change among the step's end points and Gauss nodes: a pair of
// crossings between two of these samples, an area of the order of the interpolation error, is
// not split. A crossing whose search does not converge is not split either, and ok() turns
// false (the caller reports a solver failure).
class StepQuadrature {
 public:
  using Values = std::array<double, 3>;  // e, e_a, dθ/dt
  enum : int { kError = 0, kVoltage, kRate };

  // max_iterations: evaluations of the dense output each crossing search may make.
  explicit StepQuadrature(int max_iterations = 60) : max_iterations_(max_iterations) {}

  // False once a crossing search has not converged; failure_message() says where.
  bool ok() const { return !failed_; }
  std::string failure_message() const {
    static constexpr std::array<const char*, 3> kNames = {"e", "e_a", "dtheta/dt"};
    return std::string("the zero crossing of ") + kNames[static_cast<std::size_t>(failure_k_)] +
           " near t = " + core::format_value(failure_time_) +
           " s (for the |.| metric integrals) was not located: " + core::describe(failure_);
  }

  // The integrands at the start, or after a mode change at t (e_a can jump there).
  void start(double t, const Values& v) {
    t_ = t;
    v_ = v;
  }

  // Adds the integrals over the step [a, b]; vb: the integrands at b; at(t): the integrands
  // from the dense output, for t in [a, b].
  template <class At>
  void add_step(double a, double b, const Values& vb, At&& at) {
    if (!(b > a)) {
      start(b, vb);
      return;
    }
    const std::array<double, 3> tn = gauss_nodes(a, b);
    const std::array<Values, 3> vn = {at(tn[0]), at(tn[1]), at(tn[2])};
    const double half = 0.5 * (b - a);
    for (int i = 0; i < 3; ++i) {
      const double w = kWeights[static_cast<std::size_t>(i)] * half;
      const Values& v = vn[static_cast<std::size_t>(i)];
      ise_ += w * v[kError] * v[kError];
      effort_sq_ += w * v[kVoltage] * v[kVoltage];
    }
    const std::array<double, 5> ts = {a, tn[0], tn[1], tn[2], b};
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::array<double, 5> samples = {v_[kk], vn[0][kk], vn[1][kk], vn[2][kk], vb[kk]};
      double abs_integral = 0.0;
      double weighted = 0.0;  // ∫ t |s| dt, for ITAE
      if (!changes_sign(samples)) {
        double sum = 0.0;
        double sum_t = 0.0;
        for (int i = 0; i < 3; ++i) {
          const double w = kWeights[static_cast<std::size_t>(i)] * half;
          sum += w * vn[static_cast<std::size_t>(i)][kk];
          sum_t += w * tn[static_cast<std::size_t>(i)] * vn[static_cast<std::size_t>(i)][kk];
        }
        abs_integral = std::abs(sum);
        weighted = std::abs(sum_t);
      } else {
        // Split at the crossings and integrate each piece.
        double piece_start = a;
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
          double crossing = std::numeric_limits<double>::quiet_NaN();
          if (samples[i + 1] == 0.0 && i + 2 < samples.size()) {
            crossing = ts[i + 1];
          } else if (samples[i] * samples[i + 1] < 0.0) {
            crossing = find_zero(ts[i], samples[i], ts[i + 1], samples[i + 1], k, at);
          }
          if (std::isnan(crossing) || !(crossing > piece_start)) continue;
          add_piece(piece_start, crossing, k, at, abs_integral, weighted);
          piece_start = crossing;
        }
        if (b > piece_start) add_piece(piece_start, b, k, at, abs_integral, weighted);
      }
      if (k == kError) {
        iae_ += abs_integral;
        itae_ += weighted;
      } else if (k == kVoltage) {
        effort_abs_ += abs_integral;
      } else {
        travel_ += abs_integral;
      }
    }
    start(b, vb);
  }

  IntegralMetrics metrics() const { return {iae_, ise_, itae_, effort_abs_, effort_sq_, travel_}; }

 private:
  static constexpr std::array<double, 3> kWeights = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

  static std::array<double, 3> gauss_nodes(double a, double b) {
    const double mid = 0.5 * (a + b);
    const double offset = 0.5 * (b - a) * 0.77459666924148337704;  // √(3/5)
    return {mid - offset, mid, mid + offset};
  }

  static bool changes_sign(const std::array<double, 5>& s) {
    bool positive = false;
    bool negative = false;
    for (double v : s) {
      positive = positive || v > 0.0;
      negative = negative || v < 0.0;
    }
    return positive && negative;
  }

  // ∫|s_k| and ∫ t |s_k| over [a, b], where s_k keeps its sign.
  template <class At>
  static void add_piece(double a, double b, int k, At& at, double& abs_integral, double& weighted) {
    const std::array<double, 3> tn = gauss_nodes(a, b);
    const double half = 0.5 * (b - a);
    double sum = 0.0;
    double sum_t = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double w = kWeights[static_cast<std::size_t>(i)] * half;
      const double v = at(tn[static_cast<std::size_t>(i)])[static_cast<std::size_t>(k)];
      sum += w * v;
      sum_t += w * tn[static_cast<std::size_t>(i)] * v;
    }
    abs_integral += std::abs(sum);
    weighted += std::abs(sum_t);
  }

  // The zero of s_k in [tl, tr], where it changes sign, to 1e-12 (tr − tl) + 4 eps |t|; NaN
  // (and the failure recorded) when the search does not converge.
  template <class At>
  double find_zero(double tl, double sl, double tr, double sr, int k, At& at) {
    const core::RootTolerance tolerance{.absolute = 1e-12 * (tr - tl)};
    const core::SearchResult r =
        core::find_root([&](double t) { return at(t)[static_cast<std::size_t>(k)]; }, tl, sl, tr,
                        sr, tolerance, max_iterations_);
    if (r.converged()) return r.x;
    if (!failed_) {
      failed_ = true;
      failure_ = r;
      failure_k_ = k;
      failure_time_ = tl;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  int max_iterations_;
  core::SearchResult failure_;
  int failure_k_ = 0;
  double failure_time_ = 0.0;
  bool failed_ = false;
  double t_ = 0.0;
  Values v_{};
  double iae_ = 0.0, ise_ = 0.0, itae_ = 0.0, effort_abs_ = 0.0, effort_sq_ = 0.0, travel_ = 0.0;
};

}  // namespace hevctl::sim::detail
