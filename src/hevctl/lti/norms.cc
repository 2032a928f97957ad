// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/norms.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/core/scalar_search.h"
#include "hevctl/lti/slicot.h"

namespace hevctl::lti {
namespace {

std::string ab13dd_meaning(int info) {
  switch (info) {
    case 1:
      return "the matrix E is numerically singular";
    case 2:
      return "the QR/QZ algorithm for the eigenvalues did not converge";
    case 3:
      return "the SVD algorithm did not converge";
    case 4:
      return "the tolerance is too small, the iteration did not converge";
    default:
      return info < 0 ? "illegal value of argument " + std::to_string(-info) : "";
  }
}

double sigma_max(const StateSpace& sys, double w) {
  const Eigen::MatrixXcd h = sys(std::complex<double>(0.0, w));
  if (h.rows() == 1 && h.cols() == 1) return std::abs(h(0, 0));
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(h).singularValues()(0);
}

// Independent lower bound: σ_max on a log grid spanning two decades beyond the pole
// magnitudes, with the best grid point refined by Brent's method.
struct Peak {
  double value = 0.0;
  double frequency = 0.0;
  core::SearchResult refinement;  // of the best grid point (converged when none was refined)
};

Peak grid_peak(const StateSpace& sys, const std::vector<std::complex<double>>& poles) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (const auto& z : poles) {
    const double mag = std::abs(z);
    if (mag <= 1e-13) continue;
    lo = std::min(lo, mag);
    hi = std::max(hi, mag);
  }
  if (!(hi > 0.0)) {
    lo = 1.0;
    hi = 1.0;
  }
  const double a = std::floor(std::log10(lo)) - 2.0;
  const double b = std::ceil(std::log10(hi)) + 2.0;
  const int points = 200 * static_cast<int>(b - a);
  Peak best;
  best.value = sigma_max(sys, 0.0);
  int best_index = -1;
  std::vector<double> grid(static_cast<std::size_t>(points));
  for (int k = 0; k < points; ++k) {
    grid[static_cast<std::size_t>(k)] = std::pow(10.0, a + (b - a) * k / (points - 1));
    const double v = sigma_max(sys, grid[static_cast<std::size_t>(k)]);
    if (v > best.value) {
      best.value = v;
      best.frequency = grid[static_cast<std::size_t>(k)];
      best_index = k;
    }
  }
  if (best_index >= 0) {
    best.refinement =
        core::find_maximum([&](double x) { return sigma_max(sys, x); },
                           grid[static_cast<std::size_t>(std::max(best_index - 1, 0))],
                           grid[static_cast<std::size_t>(std::min(best_index + 1, points - 1))]);
    if (best.refinement.converged() && best.refinement.f > best.value) {
      best.value = best.refinement.f;
      best.frequency = best.refinement.x;
    }
  }
  return best;
}

}  // namespace

HinfNorm hinf_norm(const StateSpace& sys, double tol) {
  if (!(tol >= 0.0 && tol < 1.0)) {
    throw std::invalid_argument("hinf_norm: tol must lie in [0, 1), got " + std::to_string(tol));
  }
  HinfNorm result;
  const int n = sys.nstates();
  const int m = sys.ninputs();
  const int p = sys.noutputs();
  if (m == 0 || p == 0) return result;
  if (n == 0) {
    result.value = Eigen::JacobiSVD<Eigen::MatrixXd>(sys.d()).singularValues()(0);
    return result;
  }
  if (!sys.is_stable()) {
    result.value = std::numeric_limits<double>::infinity();
    result.peak_frequency = std::numeric_limits<double>::quiet_NaN();
    result.message = "unstable: a pole has a non-negative real part";
    return result;
  }

  Eigen::MatrixXd a = sys.a();
  Eigen::MatrixXd b = sys.b();
  Eigen::MatrixXd c = sys.c();
  Eigen::MatrixXd d = sys.d();
  Eigen::MatrixXd e(1, 1);  // not referenced with JOBE = 'I'
  const bool with_d = (d.array() != 0.0).any();
  const int lda = slicot::leading_dimension(a);
  const int ldb = slicot::leading_dimension(b);
  const int ldc = slicot::leading_dimension(c);
  const int ldd = with_d ? slicot::leading_dimension(d) : 1;
  const int lde = 1;

  // Workspace: the "easily computable upper bound" of the AB13DD documentation (SLICOT 5.0),
  // plus room for blocked LAPACK calls (the routine has no workspace query).
  const long ln = n;
  const long lm = m;
  const long lp = p;
  const long dwork_bound =
      std::max(1L, 15 * ln * ln + lp * lp + lm * lm + (6 * ln + 3) * (lp + lm) + 4 * lp * lm +
                       ln * lm + 22 * ln + 7 * std::min(lp, lm));
  const long cwork_bound =
      std::max(1L, (ln + lm) * (ln + lp) + 2 * std::min(lp, lm) + std::max(lp, lm));
  const int ldwork = slicot::fortran_int(dwork_bound + 64 * (ln + lm + lp));
  const int lcwork = slicot::fortran_int(cwork_bound + 64 * (ln + lm + lp));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  std::vector<int> iwork(static_cast<std::size_t>(n));

  // AB13DD's level-set iteration can stop on a local maximum when the realization is poorly
  // scaled (seen on S = 1/(1 + C P) of paper eq 28: 1.0958 instead of 1.0968). Start it from the
  // peak of a dense grid and keep the larger of the two lower bounds.
  // The grid peak is only AB13DD's starting point and a lower bound (sigma_max at some
  // frequency, refined or not), so a refinement that did not converge does not fail the norm:
  // AB13DD's value is the result either way.
  const Peak grid = grid_peak(sys, sys.poles());
  double fpeak[2] = {grid.frequency, 1.0};
  double gpeak[2] = {0.0, 0.0};
  int info = 0;
  slicot::ab13dd_("C", "I", "S", with_d ? "D" : "Z", &n, &m, &p, fpeak, slicot::fortran_data(a),
                  &lda, e.data(), &lde, slicot::fortran_data(b), &ldb, slicot::fortran_data(c),
                  &ldc, slicot::fortran_data(d), &ldd, gpeak, &tol, iwork.data(), dwork.data(),
                  &ldwork, cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0) {
    result.ok = false;
    result.value = std::numeric_limits<double>::quiet_NaN();
    result.peak_frequency = std::numeric_limits<double>::quiet_NaN();
    result.message =
        "SLICOT AB13DD failed with INFO = " + std::to_string(info) + ": " + ab13dd_meaning(info);
    return result;
  }
  // GPEAK(2) = 0 codes an infinite norm (a pole on the imaginary axis), FPEAK(2) = 0 an
  // infinite frequency.
  result.value = gpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : gpeak[0];
  result.peak_frequency = fpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : fpeak[0];
  if (std::isfinite(result.value)) {
    // AB13DD's value must be attained at its own peak frequency. On ill-conditioned
    // realizations (near pole-zero cancellations, poles spread over eight decades, as in the
    // closed loop of a near-optimal H-inf controller) it can return a level that σ_max never
    // reaches; then the value attained there is used instead.
    const double attained = std::isfinite(result.peak_frequency)
                                ? sigma_max(sys, result.peak_frequency)
                                : Eigen::JacobiSVD<Eigen::MatrixXd>(sys.d()).singularValues()(0);
    if (std::abs(attained - result.value) > 1e-6 * std::max(result.value, 1e-300)) {
      result.message = "AB13DD's peak " + std::to_string(result.value) +
                       " is not attained at its frequency; using the attained value";
      result.value = attained;
    }
  }
  if (std::isfinite(result.value) && grid.value > result.value) {
    result.value = grid.value;
    result.peak_frequency = grid.frequency;
  }
  return result;
}

HinfNorm hinf_norm(const TransferFunction& sys, double tol) { return hinf_norm(ss(sys), tol); }

bool hinf_norm_below(const StateSpace& sys, double gamma) {
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    throw std::invalid_argument("hinf_norm_below: gamma must be finite and > 0, got " +
                                std::to_string(gamma));
  }
  if (sys.nstates() > 0 && !sys.is_stable()) return false;
  return hinf_norm_below_stable(sys, gamma);
}

bool hinf_norm_below_stable(const StateSpace& sys, double gamma) {
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    throw std::invalid_argument("hinf_norm_below_stable: gamma must be finite and > 0, got " +
                                std::to_string(gamma));
  }
  const int n = sys.nstates();
  const Eigen::MatrixXd& d = sys.d();
  const double d_norm =
      d.size() == 0 ? 0.0 : Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues()(0);
  if (!(d_norm < gamma)) return false;
  if (n == 0) return true;
  const Eigen::MatrixXd& a = sys.a();
  const Eigen::MatrixXd& b = sys.b();
  const Eigen::MatrixXd& c = sys.c();
  const Eigen::Index m = b.cols();
  const Eigen::Index p = c.rows();
  const Eigen::MatrixXd r = gamma * gamma * Eigen::MatrixXd::Identity(m, m) - d.transpose() * d;
  const Eigen::LDLT<Eigen::MatrixXd> r_inv(r);
  const Eigen::MatrixXd a_h = a + b * r_inv.solve(d.transpose() * c);
  Eigen::MatrixXd h(2 * n, 2 * n);
  h.topLeftCorner(n, n) = a_h;
  h.topRightCorner(n, n) = b * r_inv.solve(b.transpose());
  h.bottomLeftCorner(n, n) =
      -c.transpose() * (Eigen::MatrixXd::Identity(p, p) + d * r_inv.solve(d.transpose())) * c;
  h.bottomRightCorner(n, n) = -a_h.transpose();
  for (const std::complex<double>& lambda : slicot::eigenvalues(h)) {
    if (std::abs(lambda.real()) <= 1e-8 * (1.0 + std::abs(lambda))) return false;
  }
  return true;
}

}  // namespace hevctl::lti
