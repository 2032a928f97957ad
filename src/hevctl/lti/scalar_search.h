// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl::lti (not installed as API): one-dimensional searches shared by
// step_info, stability_margins and hinf_norm.
#pragma once

#include <algorithm>
#include <cmath>

namespace hevctl::lti::internal {

/// Golden-section search for a maximizer of f on [a, b], f unimodal there (Kiefer 1953; Press
/// et al., Numerical Recipes §10.2). One new evaluation per iteration; stops when
/// b − a <= rel_tol · max(scale_floor, |b|) or after 200 iterations. Returns the midpoint.
template <typename F>
double golden_section_max(F f, double a, double b, double rel_tol, double scale_floor = 0.0) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a);
  double d = a + r * (b - a);
  double fc = f(c);
  double fd = f(d);
  for (int i = 0; i < 200 && (b - a) > rel_tol * std::max(scale_floor, std::abs(b)); ++i) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

/// A root of f in [a, b], where f(a) and f(b) differ in sign (or one is zero), by Brent's method
/// (R. P. Brent, "Algorithms for Minimization without Derivatives", 1973, Ch. 4: inverse
/// quadratic interpolation or secant steps, falling back to bisection whenever they would not
/// shrink the bracket fast enough). Keeps a bracket throughout; superlinear on smooth f, never
/// worse than about twice bisection's evaluations. Stops when the bracket is below
/// 2·(eps |b| + abs_tol/2).
template <typename F>
double brent_root(F f, double a, double b, double abs_tol) {
  constexpr double kEps = 2.220446049250313e-16;
  double fa = f(a);
  double fb = f(b);
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  double c = a;
  double fc = fa;
  double d = b - a;
  double e = d;
  for (int iter = 0; iter < 200; ++iter) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * kEps * std::abs(b) + 0.5 * abs_tol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p;
      double q;
      const double s = fb / fa;
      if (a == c) {  // secant
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc;
        const double r = fb / fc;
        p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
  }
  return b;
}

}  // namespace hevctl::lti::internal
