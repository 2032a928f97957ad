// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/interval_plant.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace hevctl::robust {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string to_text(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

// The eq-58 selection k (0..3) of p's bounds, whatever the sign of p's leading interval: for
// every ω ≥ 0 it is the extreme of the even part (E_min for k = 0, 2; E_max for 1, 3) and of
// the odd part (O_min for k = 0, 1; O_max for 2, 3) over the family.
lti::Polynomial selection(const IntervalPolynomial& p, int k) {
  const int n = p.degree();
  std::vector<double> c(static_cast<std::size_t>(n + 1));
  for (int power = 0; power <= n; ++power) {
    c[static_cast<std::size_t>(n - power)] =
        kharitonov_uses_upper(k, power) ? p.upper_coefficient(power) : p.lower_coefficient(power);
  }
  return lti::Polynomial(std::move(c));
}

// p(jω) = E(ω²) + jω O(ω²): E(x) = Σ (−1)^k c_2k x^k, O(x) = Σ (−1)^k c_(2k+1) x^k.
struct EvenOdd {
  lti::Polynomial even;
  lti::Polynomial odd;
};

EvenOdd even_odd(const lti::Polynomial& p) {
  const int n = std::max(p.degree(), 0);
  std::vector<double> e(static_cast<std::size_t>(n / 2 + 1), 0.0);
  std::vector<double> o(static_cast<std::size_t>((n + 1) / 2 + 1), 0.0);
  for (int power = 0; power <= p.degree(); ++power) {
    const int k = power / 2;
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    auto& target = power % 2 == 0 ? e : o;
    target[target.size() - 1 - static_cast<std::size_t>(k)] = sign * p.coefficient(power);
  }
  return {lti::Polynomial(std::move(e)), lti::Polynomial(std::move(o))};
}

// Σ |c_k| x^k: the magnitude scale of the terms of q at x ≥ 0.
double term_scale(const lti::Polynomial& q, double x) {
  double s = 0.0;
  for (double c : q.coefficients()) s = s * x + std::abs(c);
  return s;
}

// Positive real zeros of q, from the companion eigenvalues (|Im| ≤ 1e-6 |x| accepted as real).
std::vector<double> positive_real_roots(const lti::Polynomial& q) {
  std::vector<double> out;
  if (q.degree() < 1) return out;
  for (const auto& r : q.roots()) {
    if (r.real() > 0.0 && std::abs(r.imag()) <= 1e-6 * std::abs(r)) out.push_back(r.real());
  }
  return out;
}

bool same_degree_and_sign(const lti::Polynomial& a, const lti::Polynomial& b) {
  return a.degree() == b.degree() && (a.leading() > 0) == (b.leading() > 0);
}

// D + K N per Kharitonov index, for K > 0 (D normalized to a positive leading interval).
struct GainFamily {
  std::array<lti::Polynomial, 4> a;  // selections of D
  std::array<lti::Polynomial, 4> b;  // selections of N
  int degree = 0;

  bool stable(int k, double gain) const {
    const lti::Polynomial p =
        a[static_cast<std::size_t>(k)] + gain * b[static_cast<std::size_t>(k)];
    return p.degree() == degree && p.leading() > 0.0 && lti::is_hurwitz(p);
  }
  bool stable(double gain) const {
    for (int k = 0; k < 4; ++k) {
      if (!stable(k, gain)) return false;
    }
    return true;
  }
};

GainFamily gain_family(const IntervalPlant& g) {
  const bool flip = !g.den.leading_positive();
  const IntervalPolynomial d = flip ? g.den.negated() : g.den;
  const IntervalPolynomial n = flip ? g.num.negated() : g.num;
  GainFamily f;
  f.degree = d.degree();
  for (int k = 0; k < 4; ++k) {
    f.a[static_cast<std::size_t>(k)] = selection(d, k);
    f.b[static_cast<std::size_t>(k)] = selection(n, k);
  }
  return f;
}

struct Candidate {
  double gain;
  double frequency;
};

// The gains K > 0 at which A + K B has a root on the imaginary axis or drops degree.
std::vector<Candidate> crossing_gains(const lti::Polynomial& a, const lti::Polynomial& b) {
  std::vector<Candidate> out;
  const EvenOdd ea = even_odd(a);
  const EvenOdd eb = even_odd(b);
  const lti::Polynomial cross = ea.even * eb.odd - ea.odd * eb.even;
  for (double x : positive_real_roots(cross)) {
    const double w = std::sqrt(x);
    const std::complex<double> jw(0.0, w);
    const std::complex<double> bv = b(jw);
    if (std::abs(bv) == 0.0) continue;
    const double k = -(a(jw) / bv).real();
    if (k > 0.0 && std::isfinite(k)) out.push_back({k, w});
  }
  const double b0 = b.coefficient(0);
  if (b0 != 0.0) {
    const double k = -a.coefficient(0) / b0;
    if (k > 0.0 && std::isfinite(k)) out.push_back({k, 0.0});
  }
  if (b.degree() == a.degree() && b.leading() != 0.0) {
    const double k = -a.leading() / b.leading();
    if (k > 0.0 && std::isfinite(k)) out.push_back({k, kInf});
  }
  std::sort(out.begin(), out.end(),
            [](const Candidate& x, const Candidate& y) { return x.gain < y.gain; });
  return out;
}

}  // namespace

IntervalPlant::IntervalPlant(IntervalPolynomial numerator, IntervalPolynomial denominator)
    : num(std::move(numerator)), den(std::move(denominator)) {
  if (num.degree() > den.degree()) {
    throw std::invalid_argument("interval plant: numerator degree " + std::to_string(num.degree()) +
                                " exceeds denominator degree " + std::to_string(den.degree()) +
                                " (improper plant)");
  }
}

IntervalPolynomial closed_loop_interval(const IntervalPlant& g, double gain) {
  if (!std::isfinite(gain)) {
    throw std::invalid_argument("closed-loop interval polynomial: gain " + to_text(gain) +
                                " is not finite");
  }
  const int n = g.den.degree();
  std::vector<double> lo(static_cast<std::size_t>(n + 1));
  std::vector<double> hi(lo.size());
  for (int power = 0; power <= n; ++power) {
    const double x = gain * g.num.lower_coefficient(power);
    const double y = gain * g.num.upper_coefficient(power);
    const auto idx = static_cast<std::size_t>(n - power);
    lo[idx] = g.den.lower_coefficient(power) + std::min(x, y);
    hi[idx] = g.den.upper_coefficient(power) + std::max(x, y);
  }
  return IntervalPolynomial(std::move(lo), std::move(hi));
}

std::string_view to_string(MaxRobustGain::Status status) {
  return core::name_of(kMaxRobustGainStatusNames, status);
}

MaxRobustGain max_robust_gain(const IntervalPlant& g, double relative_tolerance) {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) {
    throw std::invalid_argument("max robust gain: relative tolerance " +
                                to_text(relative_tolerance) + " is not in (0, 1)");
  }
  const GainFamily f = gain_family(g);
  MaxRobustGain out;

  // Exact: the first crossing gain after which some Kharitonov polynomial is unstable.
  out.gain = kInf;
  bool unstable_at_zero = false;
  for (int k = 0; k < 4; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const std::vector<Candidate> c = crossing_gains(f.a[ks], f.b[ks]);
    const double first_probe = c.empty() ? 1.0 : 0.5 * c.front().gain;
    if (!f.stable(k, first_probe)) {
      unstable_at_zero = true;
      out.limiting_polynomial = k;
      break;
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i].gain >= out.gain) break;
      const double next = i + 1 < c.size() ? c[i + 1].gain : 2.0 * c[i].gain;
      if (next == c[i].gain) continue;
      if (!f.stable(k, 0.5 * (c[i].gain + next))) {
        out.gain = c[i].gain;
        out.limiting_polynomial = k;
        out.crossing_frequency = c[i].frequency;
        break;
      }
    }
  }

  // Bisection on the Routh verdict, started at K = 1 and independent of the above.
  double lo = 0.0;
  double hi = 0.0;
  bool bisection_unbounded = false;
  bool bisection_unstable_at_zero = false;
  if (f.stable(1.0)) {
    lo = 1.0;
    hi = 2.0;
    while (f.stable(hi)) {
      lo = hi;
      hi *= 2.0;
      ++out.bisection_steps;
      if (hi > 1e300) {
        bisection_unbounded = true;
        break;
      }
    }
  } else {
    hi = 1.0;
    lo = 0.5;
    while (!f.stable(lo)) {
      hi = lo;
      lo *= 0.5;
      ++out.bisection_steps;
      if (lo < 1e-300) {
        bisection_unstable_at_zero = true;
        break;
      }
    }
  }
  if (!bisection_unbounded && !bisection_unstable_at_zero) {
    while (hi - lo > relative_tolerance * hi) {
      const double mid = hi > 4.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (f.stable(mid) ? lo : hi) = mid;
      ++out.bisection_steps;
    }
  }

  if (unstable_at_zero) {
    out.status = MaxRobustGain::Status::kUnstableAtZero;
    out.gain = 0.0;
    out.bracket_lo = 0.0;
    out.bracket_hi = bisection_unstable_at_zero ? 0.0 : hi;
    out.methods_agree = bisection_unstable_at_zero;
  } else if (std::isinf(out.gain)) {
    out.status = MaxRobustGain::Status::kUnbounded;
    out.bracket_lo = lo;
    out.bracket_hi = kInf;
    out.methods_agree = bisection_unbounded;
  } else {
    out.status = MaxRobustGain::Status::kOk;
    out.bracket_lo = lo;
    out.bracket_hi = hi;
    out.methods_agree = !bisection_unbounded && !bisection_unstable_at_zero &&
                        out.gain >= lo * (1.0 - 1e-9) && out.gain <= hi * (1.0 + 1e-9);
  }
  return out;
}

bool segment_is_hurwitz(const lti::Polynomial& p0, const lti::Polynomial& p1) {
  if (!same_degree_and_sign(p0, p1)) return false;
  if (!lti::is_hurwitz(p0) || !lti::is_hurwitz(p1)) return false;
  const EvenOdd a = even_odd(p0);
  const EvenOdd b = even_odd(p1);
  const lti::Polynomial cross = a.even * b.odd - b.even * a.odd;
  if (cross.is_zero()) return true;  // p0(jω) ∥ p1(jω) for all ω, with equal phase at ω = 0
  constexpr double kTol = 1e-10;
  for (double x : positive_real_roots(cross)) {
    const double e = a.even(x) * b.even(x);
    const double o = a.odd(x) * b.odd(x);
    const double se = term_scale(a.even, x) * term_scale(b.even, x);
    const double so = term_scale(a.odd, x) * term_scale(b.odd, x);
    if (e <= kTol * se && o <= kTol * so) return false;
  }
  return true;
}

std::array<std::array<int, 2>, 4> kharitonov_segments() {
  return {{{0, 1}, {2, 3}, {0, 2}, {1, 3}}};
}

GeneralizedKharitonovAnalysis generalized_kharitonov(const IntervalPlant& g,
                                                     const lti::Polynomial& controller_num,
                                                     const lti::Polynomial& controller_den,
                                                     int sweep_points) {
  if (controller_den.is_zero()) {
    throw std::invalid_argument("generalized Kharitonov test: the controller denominator is zero");
  }
  if (sweep_points < 2) {
    throw std::invalid_argument("generalized Kharitonov test: sweep_points = " +
                                std::to_string(sweep_points) + " (need at least 2)");
  }
  GeneralizedKharitonovAnalysis out;
  out.sweep_points = sweep_points;
  std::array<lti::Polynomial, 4> dk;
  std::array<lti::Polynomial, 4> nk;
  for (int k = 0; k < 4; ++k) {
    dk[static_cast<std::size_t>(k)] = selection(g.den, k);
    nk[static_cast<std::size_t>(k)] = selection(g.num, k);
  }
  out.vertices_stable = true;
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      out.vertices[i][j] = controller_den * dk[i] + controller_num * nk[j];
      const lti::Polynomial& v = out.vertices[i][j];
      if (!same_degree_and_sign(v, out.vertices[0][0])) {
        throw std::invalid_argument(
            "generalized Kharitonov test: the closed-loop degree is not invariant (vertex D" +
            std::to_string(i + 1) + "/N" + std::to_string(j + 1) + " has degree " +
            std::to_string(v.degree()) + " and leading coefficient " + to_text(v.leading()) +
            ", vertex D1/N1 degree " + std::to_string(out.vertices[0][0].degree()) + ")");
      }
      out.vertex_hurwitz[i][j] = lti::is_hurwitz(v);
      out.vertices_stable = out.vertices_stable && out.vertex_hurwitz[i][j];
    }
  }
  out.segments_stable = true;
  out.sweep_agrees = true;
  const auto segs = kharitonov_segments();
  for (int side = 0; side < 2; ++side) {
    for (const auto& s : segs) {
      for (int v = 0; v < 4; ++v) {
        GeneralizedKharitonovAnalysis::Segment seg;
        seg.of_denominator = side == 0;
        seg.from = s[0];
        seg.to = s[1];
        seg.vertex = v;
        const auto f = static_cast<std::size_t>(s[0]);
        const auto t = static_cast<std::size_t>(s[1]);
        const auto vv = static_cast<std::size_t>(v);
        const lti::Polynomial& p0 = seg.of_denominator ? out.vertices[f][vv] : out.vertices[vv][f];
        const lti::Polynomial& p1 = seg.of_denominator ? out.vertices[t][vv] : out.vertices[vv][t];
        seg.hurwitz = segment_is_hurwitz(p0, p1);
        seg.sweep_hurwitz = true;
        for (int k = 0; k < sweep_points && seg.sweep_hurwitz; ++k) {
          const double lambda = static_cast<double>(k) / static_cast<double>(sweep_points - 1);
          seg.sweep_hurwitz = lti::is_hurwitz((1.0 - lambda) * p0 + lambda * p1);
        }
        out.segments_stable = out.segments_stable && seg.hurwitz;
        out.sweep_agrees = out.sweep_agrees && seg.hurwitz == seg.sweep_hurwitz;
        out.segments.push_back(seg);
      }
    }
  }
  out.robustly_stable = out.segments_stable;
  return out;
}

}  // namespace hevctl::robust
