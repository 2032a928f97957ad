// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/step_info.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/core/scalar_search.h"
#include "hevctl/lti/time_response.h"

namespace hevctl::lti {

namespace {

StepInfo all_nan(StepStatus status, std::string message, double final_value) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  StepInfo info;
  info.rise_time = info.settling_time = info.settling_min = info.settling_max = kNaN;
  info.overshoot = info.undershoot = info.peak = info.peak_time = kNaN;
  info.final_value = final_value;
  info.status = status;
  info.message = std::move(message);
  return info;
}

}  // namespace

StepInfo step_info(const StateSpace& sys, const StepInfoOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (sys.ninputs() != 1 || sys.noutputs() != 1) {
    throw std::invalid_argument("step_info: needs a SISO system, got " +
                                std::to_string(sys.noutputs()) + "x" +
                                std::to_string(sys.ninputs()));
  }
  if (!(options.settling_threshold > 0.0 && options.settling_threshold < 1.0) ||
      !(options.rise_low >= 0.0 && options.rise_low < options.rise_high &&
        options.rise_high <= 1.0)) {
    std::ostringstream msg;
    msg << "step_info: thresholds must satisfy 0 < settling < 1 and 0 <= rise_low < rise_high <= 1,"
        << " got settling " << options.settling_threshold << ", rise [" << options.rise_low << ", "
        << options.rise_high << "]";
    throw std::invalid_argument(msg.str());
  }
  if (options.max_iterations < 1) {
    throw std::invalid_argument("step_info: max_iterations must be >= 1, got " +
                                std::to_string(options.max_iterations));
  }
  for (const auto& p : sys.poles()) {
    if (p.real() >= 0.0) {
      std::ostringstream msg;
      msg << "unstable: pole " << p.real() << (p.imag() >= 0 ? "+" : "-") << std::abs(p.imag())
          << "j has a non-negative real part, the step response has no final value";
      return all_nan(StepStatus::kUnstable, msg.str(), kNaN);
    }
  }
  const double yf = sys.dcgain()(0, 0);
  if (yf == 0.0) {
    return all_nan(StepStatus::kZeroFinalValue,
                   "the final value (dcgain) is 0: percentages of it are undefined", 0.0);
  }
  const double thr = options.settling_threshold;
  // Normalized response z = y / yf, final value 1.
  auto z_of = [&](double t) { return step_value(sys, t) / yf; };
  // dz/dt = C e^{At} B / yf (the impulse response; D enters only at t = 0).
  auto dz_of = [&](double t) {
    const Eigen::MatrixXd e = (sys.a() * t).exp();
    return (sys.c() * e * sys.b())(0, 0) / yf;
  };
  // The first refinement that did not converge, and what it refined: the result is then
  // kSolverFailure rather than the unconverged estimate.
  core::SearchResult failed;
  std::string failed_what;
  auto accept = [&](const core::SearchResult& r, const char* what) {
    if (!r.converged() && failed_what.empty()) {
      failed = r;
      failed_what = what;
    }
    return r.x;
  };
  // Root of f on [a, b] where f(a) and f(b) have opposite signs (or one is zero): TOMS 748 to
  // 1e-13 relative (each evaluation is a matrix exponential, so the count matters).
  auto root = [&](auto&& f, double a, double b, const char* what) {
    const core::RootTolerance tolerance{.absolute = 1e-13 * std::max(1.0, std::abs(b))};
    core::SearchResult r = core::find_root(f, a, b, tolerance, options.max_iterations);
    // The grid and the exact response can disagree at rounding level next to a crossing: an
    // end that meets the level to 1e-12 (z is normalized to a final value of 1) is the crossing.
    if (r.status == core::SearchStatus::kNoSignChange && std::abs(r.f) <= 1e-12) {
      r.status = core::SearchStatus::kConverged;
    }
    return accept(r, what);
  };
  // The time of the extremum of z in [a, b] (a maximum when `maximum`, else a minimum): the
  // zero of dz/dt, bracketed by the grid, found by TOMS 748 (well conditioned, unlike a search
  // on the flat top of z itself); Brent's minimizer when dz/dt does not change sign there.
  auto extremum_time = [&](double a, double b, bool maximum, const char* what) {
    const double da = dz_of(a);
    const double db = dz_of(b);
    if ((maximum && da >= 0.0 && db <= 0.0) || (!maximum && da <= 0.0 && db >= 0.0)) {
      return root(dz_of, a, b, what);
    }
    return accept(core::find_maximum([&](double t) { return maximum ? z_of(t) : -z_of(t); }, a, b,
                                     options.max_iterations),
                  what);
  };

  Horizon h = default_horizon(sys);
  if (options.tfinal > 0.0) h.tfinal = options.tfinal;
  TimeResponse r;
  Eigen::Index last_out = -1;
  for (int attempt = 0; attempt < 8; ++attempt) {
    r = step_response_graded(sys, h.tfinal);
    last_out = -1;
    for (Eigen::Index k = r.t.size() - 1; k >= 0; --k) {
      if (std::abs(r.y(k, 0) / yf - 1.0) > thr) {
        last_out = k;
        break;
      }
    }
    // Settled when the last excursion is well inside the horizon.
    if (last_out < 0 || r.t(last_out) < 0.9 * h.tfinal) break;
    if (options.tfinal > 0.0) break;
    h.tfinal *= 2.0;
  }
  const Eigen::Index nt = r.t.size();
  if (last_out == nt - 1) {
    StepInfo info = all_nan(StepStatus::kNotSettled, "", yf);
    std::ostringstream msg;
    msg << "not settled: |y - yfinal| > " << 100 * thr << " % of |yfinal| at t = " << r.t(nt - 1)
        << " s, the end of the horizon";
    info.message = msg.str();
    return info;
  }
  Eigen::VectorXd z = r.y.col(0) / yf;

  StepInfo info;
  info.final_value = yf;
  // Rise time: first crossings of rise_low and rise_high.
  auto first_crossing = [&](double level) -> double {
    for (Eigen::Index k = 0; k < nt; ++k) {
      if (z(k) >= level) {
        if (k == 0) return r.t(0);
        return root([&](double t) { return z_of(t) - level; }, r.t(k - 1), r.t(k),
                    "a rise-threshold crossing");
      }
    }
    return kNaN;
  };
  const double t_low = first_crossing(options.rise_low);
  const double t_high = first_crossing(options.rise_high);
  info.rise_time = t_high - t_low;

  // Settling time: the last exit from the band, refined on the exact response.
  if (last_out < 0) {
    info.settling_time = 0.0;
  } else {
    info.settling_time = root([&](double t) { return std::abs(z_of(t) - 1.0) - thr; },
                              r.t(last_out), r.t(last_out + 1), "the settling time");
  }

  // MATLAB's stepinfo on the normalized response z = y / yfinal (so a negative yfinal is
  // mirrored): Overshoot = 100 max(0, max z - 1), Undershoot = 100 max(0, -min z) and Peak =
  // max |y|. The three extremes are found apart: a deep undershoot of a non-minimum-phase
  // response is the peak of |y| without being an overshoot.
  auto argmax = [&](auto&& key) {
    Eigen::Index best = 0;
    for (Eigen::Index k = 1; k < nt; ++k)
      if (key(z(k)) > key(z(best))) best = k;
    return best;
  };
  // The grid's extreme at index k, refined on the exact response when it is interior (an end
  // of the grid is t = 0, where D makes the jump, or the horizon's end, where it is a limit).
  struct Extreme {
    double z;
    double t;
    Eigen::Index k;
  };
  auto refine = [&](Eigen::Index k, bool maximum, const char* what) {
    Extreme e{z(k), r.t(k), k};
    if (k > 0 && k < nt - 1) {
      e.t = extremum_time(r.t(k - 1), r.t(k + 1), maximum, what);
      const double zt = z_of(e.t);
      // The refinement cannot be worse than the grid point it started from.
      if (maximum ? zt >= e.z : zt <= e.z) {
        e.z = zt;
      } else {
        e.t = r.t(k);
      }
    }
    return e;
  };

  // Overshoot: the largest z, attained before the horizon's end (a response that approaches 1
  // from below attains its supremum only as t → ∞: no overshoot).
  const Extreme zmax = refine(argmax([](double v) { return v; }), true, "the overshoot");
  const bool overshoots = zmax.z > 1.0 + 1e-9 && zmax.k < nt - 1;
  info.overshoot = overshoots ? 100.0 * (zmax.z - 1.0) : 0.0;

  // Undershoot: the most negative z.
  const Extreme zmin = refine(argmax([](double v) { return -v; }), false, "the undershoot");
  info.undershoot = 100.0 * std::max(0.0, -zmin.z);

  // Peak of |y|: the larger of the two excursions from zero (the maximum of |z| is the maximum
  // of z or the minimum of z). When neither exceeds the final value, the supremum is the final
  // value, approached as t → ∞: report it with peak time +inf instead of the horizon's end.
  if (-zmin.z > 1.0 + 1e-9 && -zmin.z > zmax.z) {
    info.peak = -zmin.z * std::abs(yf);
    info.peak_time = zmin.t;
  } else if (overshoots) {
    info.peak = zmax.z * std::abs(yf);
    info.peak_time = zmax.t;
  } else {
    info.peak = std::abs(yf);
    info.peak_time = kInf;
  }

  // Settling min/max: extremes of y after the rise (from the rise_high crossing on).
  double smin = kInf;
  double smax = -kInf;
  for (Eigen::Index k = 0; k < nt; ++k) {
    if (r.t(k) < t_high) continue;
    smin = std::min(smin, z(k));
    smax = std::max(smax, z(k));
  }
  if (overshoots && zmax.t >= t_high) smax = std::max(smax, zmax.z);
  if (yf > 0) {
    info.settling_min = smin * yf;
    info.settling_max = smax * yf;
  } else {
    info.settling_min = smax * yf;
    info.settling_max = smin * yf;
  }
  if (!failed_what.empty()) {
    return all_nan(StepStatus::kSolverFailure,
                   "the refinement of " + failed_what +
                       " on the exact response did not converge: " + core::describe(failed),
                   yf);
  }
  return info;
}

StepInfo step_info(const TransferFunction& sys, const StepInfoOptions& options) {
  return step_info(ss(sys), options);
}

}  // namespace hevctl::lti
