// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/frequency.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/core/scalar_search.h"

namespace hevctl::lti {

namespace {

// |z| without hypot's cost where re² + im² can neither overflow nor underflow (the grid scans);
// std::abs (hypot) elsewhere.
double magnitude(std::complex<double> z) {
  const double m2 = z.real() * z.real() + z.imag() * z.imag();
  return (m2 > 1e-290 && m2 < 1e290) ? std::sqrt(m2) : std::abs(z);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / M_PI;

// p(jω) = R(ω) + j I(ω) with R, I real polynomials in ω (highest power first).
struct SplitPolynomial {
  Polynomial re;
  Polynomial im;
};

SplitPolynomial split_at_jw(const Polynomial& p) {
  const int n = p.degree();
  if (n < 0) return {};
  std::vector<double> re(static_cast<std::size_t>(n + 1), 0.0);
  std::vector<double> im(static_cast<std::size_t>(n + 1), 0.0);
  for (int k = 0; k <= n; ++k) {
    const double c = p.coefficient(k);
    const std::size_t idx = static_cast<std::size_t>(n - k);
    switch (k % 4) {  // j^k = 1, j, -1, -j
      case 0:
        re[idx] = c;
        break;
      case 1:
        im[idx] = c;
        break;
      case 2:
        re[idx] = -c;
        break;
      default:
        im[idx] = -c;
        break;
    }
  }
  return {Polynomial(re), Polynomial(im)};
}

// Real non-negative roots of q, polished by Newton steps on q itself.
std::vector<double> nonnegative_real_roots(const Polynomial& q) {
  std::vector<double> out;
  if (q.degree() < 1) return out;
  const Polynomial dq = q.derivative();
  for (const auto& r : q.roots()) {
    const double mag = std::abs(r);
    if (std::abs(r.imag()) > 1e-6 * std::max(mag, 1e-6)) continue;
    double w = r.real();
    if (w < -1e-9 * std::max(1.0, mag)) continue;
    for (int it = 0; it < 5; ++it) {
      const double d = dq(w);
      if (d == 0.0) break;
      const double step = q(w) / d;
      if (!std::isfinite(step)) break;
      w -= step;
    }
    out.push_back(std::max(w, 0.0));
  }
  std::sort(out.begin(), out.end());
  std::vector<double> unique;
  for (double w : out) {
    if (unique.empty() || std::abs(w - unique.back()) > 1e-9 * std::max(1.0, w))
      unique.push_back(w);
  }
  return unique;
}

// Refinement of a sign change of f on [a, b] (fa, fb: f at the ends): TOMS 748 to 1e-14
// relative.
template <typename F>
core::SearchResult refine_root(F f, double a, double fa, double b, double fb) {
  return core::find_root(f, a, fa, b, fb, {.absolute = 0.0, .relative = 1e-14});
}

// Appends "what did not converge: how" to a margins' message, and marks them not ok.
void add_failure(StabilityMargins& m, const std::string& what, const core::SearchResult& r) {
  m.ok = false;
  if (!m.message.empty()) m.message += "; ";
  m.message += "the refinement of " + what + " did not converge: " + core::describe(r);
}

void merge_frequency(std::vector<double>& list, double w) {
  for (double x : list)
    if (std::abs(x - w) <= 1e-7 * std::max(1.0, std::abs(w))) return;
  list.push_back(w);
}

double wrap_phase_margin(double pm) {
  // into (-180, 180]
  pm = std::fmod(pm, 360.0);
  if (pm <= -180.0) pm += 360.0;
  if (pm > 180.0) pm -= 360.0;
  return pm;
}

}  // namespace

Eigen::VectorXd logspace(double lo, double hi, int n) {
  if (n < 2 || !(hi > lo)) {
    throw std::invalid_argument("logspace: need n >= 2 and hi > lo, got n = " + std::to_string(n) +
                                ", [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  Eigen::VectorXd w(n);
  const double ln10 = std::log(10.0);
  for (int k = 0; k < n; ++k) w(k) = std::exp(ln10 * (lo + (hi - lo) * k / (n - 1)));
  w(0) = std::pow(10.0, lo);  // the ends exactly as 10^lo, 10^hi
  w(n - 1) = std::pow(10.0, hi);
  return w;
}

Eigen::VectorXd default_frequencies(const TransferFunction& g, int n) {
  double lo = kInf;
  double hi = 0.0;
  auto visit = [&](const std::vector<std::complex<double>>& rs) {
    for (const auto& r : rs) {
      const double m = std::abs(r);
      if (m <= 1e-13) continue;
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
  };
  visit(g.poles());
  visit(g.zeros());
  if (!(hi > 0.0)) return logspace(-2.0, 2.0, n);
  return logspace(std::floor(std::log10(lo)) - 2.0, std::ceil(std::log10(hi)) + 2.0, n);
}

ResponseConditioning response_conditioning(const TransferFunction& g,
                                           const Eigen::VectorXd& omega) {
  ResponseConditioning worst;
  auto condition = [](const Polynomial& p, double w) {
    const std::complex<double> value = p(std::complex<double>(0.0, w));
    double sum = 0.0;  // Σ |p_k| w^k, Horner
    for (double c : p.coefficients()) sum = sum * w + std::abs(c);
    const double size = std::abs(value);
    return size > 0.0 ? sum / size : 1.0;
  };
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const double c = std::max(condition(g.num(), omega(k)), condition(g.den(), omega(k)));
    if (c > worst.condition) {
      worst.condition = c;
      worst.frequency = omega(k);
    }
  }
  return worst;
}

ResponseConditioning response_conditioning(const TransferFunction& g) {
  const Eigen::VectorXd grid = default_frequencies(g, 200);
  Eigen::VectorXd omega(grid.size() + 1);
  omega << 0.0, grid;
  return response_conditioning(g, omega);
}

Eigen::VectorXcd frequency_response(const TransferFunction& g, const Eigen::VectorXd& omega) {
  Eigen::VectorXcd h(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) h(k) = g.freqresp(omega(k));
  return h;
}

std::vector<Eigen::MatrixXcd> frequency_response(const StateSpace& g,
                                                 const Eigen::VectorXd& omega) {
  std::vector<Eigen::MatrixXcd> h;
  h.reserve(static_cast<std::size_t>(omega.size()));
  for (Eigen::Index k = 0; k < omega.size(); ++k)
    h.push_back(g(std::complex<double>(0.0, omega(k))));
  return h;
}

Bode bode(const TransferFunction& g, const Eigen::VectorXd& omega) {
  Bode b;
  const Eigen::Index n = omega.size();
  b.omega = omega;
  b.magnitude.resize(n);
  b.magnitude_db.resize(n);
  b.phase_deg.resize(n);
  double previous = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> v = g.freqresp(omega(k));
    b.magnitude(k) = std::abs(v);
    b.magnitude_db(k) = 20.0 * std::log10(b.magnitude(k));
    double ph = std::arg(v) * kRadToDeg;
    if (k > 0) {
      while (ph - previous > 180.0) ph -= 360.0;
      while (ph - previous < -180.0) ph += 360.0;
    }
    b.phase_deg(k) = ph;
    previous = ph;
  }
  return b;
}

Eigen::MatrixXd singular_values(const StateSpace& g, const Eigen::VectorXd& omega) {
  const int k = std::min(g.noutputs(), g.ninputs());
  Eigen::MatrixXd sv(k, omega.size());
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    const Eigen::MatrixXcd h = g(std::complex<double>(0.0, omega(i)));
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(h);
    sv.col(i) = svd.singularValues().head(k);
  }
  return sv;
}

StabilityMargins stability_margins(const TransferFunction& loop) {
  StabilityMargins m;
  const SplitPolynomial n = split_at_jw(loop.num());
  const SplitPolynomial d = split_at_jw(loop.den());
  // Im(N conj D) = Ni Dr - Nr Di ; |N|^2 - |D|^2.
  const Polynomial im_part = n.im * d.re - n.re * d.im;
  const Polynomial mag_diff = (n.re * n.re + n.im * n.im) - (d.re * d.re + d.im * d.im);

  auto loop_at = [&](double w) { return loop.freqresp(w); };

  // Exact candidates from the polynomials, then a dense-grid scan as a safety net
  // (the union is polished by TOMS 748 on the rational function itself).
  std::vector<double> phase_cross = nonnegative_real_roots(im_part);
  std::vector<double> gain_cross = nonnegative_real_roots(mag_diff);
  const Eigen::VectorXd grid = default_frequencies(loop, 4000);
  auto im_of = [&](double w) { return loop_at(w).imag(); };
  auto mag_of = [&](double w) { return std::abs(loop_at(w)) - 1.0; };
  // L on the grid, evaluated once (the scan below and the vector-margin search reuse it).
  std::vector<std::complex<double>> on_grid(static_cast<std::size_t>(grid.size()));
  for (Eigen::Index k = 0; k < grid.size(); ++k)
    on_grid[static_cast<std::size_t>(k)] = loop_at(grid(k));
  bool phase_failed = false;  // a crossover refinement did not converge: its margin is unknown
  bool gain_failed = false;
  // A sign change of f between grid points a and b: its refined root joins `crossings`, or the
  // crossover (`what`) is recorded as failed.
  const auto scan = [&m](const auto& f, double a, double fa, double b, double fb,
                         std::vector<double>& crossings, bool& failed, const char* what) {
    if ((fa > 0) == (fb > 0) || !std::isfinite(fa) || !std::isfinite(fb)) return;
    const core::SearchResult r = refine_root(f, a, fa, b, fb);
    if (r.converged()) {
      merge_frequency(crossings, r.x);
    } else {
      failed = true;
      add_failure(m,
                  std::string(what) + " in [" + core::format_value(a) + ", " +
                      core::format_value(b) + "] rad/s",
                  r);
    }
  };
  for (Eigen::Index k = 0; k + 1 < grid.size(); ++k) {
    const double a = grid(k);
    const double b = grid(k + 1);
    const std::complex<double> la = on_grid[static_cast<std::size_t>(k)];
    const std::complex<double> lb = on_grid[static_cast<std::size_t>(k + 1)];
    scan(im_of, a, la.imag(), b, lb.imag(), phase_cross, phase_failed, "a phase crossover");
    scan(mag_of, a, magnitude(la) - 1.0, b, magnitude(lb) - 1.0, gain_cross, gain_failed,
         "a gain crossover");
  }
  std::sort(phase_cross.begin(), phase_cross.end());
  std::sort(gain_cross.begin(), gain_cross.end());

  double best_log = kInf;
  for (double w : phase_cross) {
    const std::complex<double> v = loop_at(w);
    if (!std::isfinite(v.real()) || !(v.real() < 0.0)) continue;
    if (w == 0.0 && std::abs(v.imag()) > 1e-9 * std::abs(v)) continue;
    const double gm = 1.0 / std::abs(v);
    m.all_phase_crossovers.push_back(w);
    m.all_gain_margins.push_back(gm);
    if (std::abs(std::log10(gm)) < best_log) {
      best_log = std::abs(std::log10(gm));
      m.gain_margin = gm;
      m.phase_crossover = w;
    }
  }
  m.gain_margin_db = 20.0 * std::log10(m.gain_margin);
  if (phase_failed) m.gain_margin = m.gain_margin_db = m.phase_crossover = kNaN;

  double best_pm = kInf;
  for (double w : gain_cross) {
    if (w <= 0.0) continue;
    const std::complex<double> v = loop_at(w);
    const double pm = wrap_phase_margin(180.0 + std::arg(v) * kRadToDeg);
    m.all_gain_crossovers.push_back(w);
    m.all_phase_margins_deg.push_back(pm);
    if (std::abs(pm) < best_pm) {
      best_pm = std::abs(pm);
      m.phase_margin_deg = pm;
      m.gain_crossover = w;
    }
  }
  if (gain_failed) m.phase_margin_deg = m.gain_crossover = kNaN;

  // Vector margin min |1 + L(jω)| on the grid, refined by Brent's method.
  auto dist = [&](double w) { return std::abs(1.0 + loop_at(w)); };
  Eigen::Index kbest = 0;
  double dbest = magnitude(1.0 + on_grid[0]);
  for (Eigen::Index k = 1; k < grid.size(); ++k) {
    const double dk = magnitude(1.0 + on_grid[static_cast<std::size_t>(k)]);
    if (dk < dbest) {
      dbest = dk;
      kbest = k;
    }
  }
  const core::SearchResult sm = core::find_maximum(
      [&](double w) { return -dist(w); }, grid(std::max<Eigen::Index>(kbest - 1, 0)),
      grid(std::min<Eigen::Index>(kbest + 1, grid.size() - 1)));
  if (sm.converged()) {
    m.sm_frequency = -sm.f <= dist(grid(kbest)) ? sm.x : grid(kbest);
    m.stability_margin = dist(m.sm_frequency);
    // The infimum may be approached only as w -> inf: |1 + L(inf)|, L(inf) = 0 when strictly
    // proper.
    const double l_inf =
        loop.is_strictly_proper() ? 0.0 : loop.num().leading() / loop.den().leading();
    if (std::abs(1.0 + l_inf) < m.stability_margin) {
      m.stability_margin = std::abs(1.0 + l_inf);
      m.sm_frequency = kInf;
    }
  } else {
    add_failure(m, "the vector margin min |1 + L(jw)|", sm);  // both stay NaN
  }

  m.closed_loop_stable = is_hurwitz(loop.den() + loop.num());
  return m;
}

StableGainRanges stable_gain_ranges(const TransferFunction& g) {
  const Polynomial& num = g.num();
  const Polynomial& den = g.den();
  StableGainRanges out;
  if (num.is_zero()) {
    if (is_hurwitz(den)) {
      out.intervals.push_back({0.0, kInf});
      out.max_stable_gain = kInf;
    }
    return out;
  }
  // Boundaries: den(jω) + k num(jω) = 0 with k real > 0, i.e. Im(den conj num) = 0 and
  // k = -Re(den conj num)/|num|²; and the k where the leading coefficient vanishes.
  const SplitPolynomial n = split_at_jw(num);
  const SplitPolynomial d = split_at_jw(den);
  const Polynomial im_part = d.im * n.re - d.re * n.im;
  std::vector<double> candidates;
  for (double w : nonnegative_real_roots(im_part)) {
    const std::complex<double> nv = num(std::complex<double>(0.0, w));
    const std::complex<double> dv = den(std::complex<double>(0.0, w));
    if (std::abs(nv) == 0.0) continue;
    const std::complex<double> k = -dv / nv;
    if (std::abs(k.imag()) > 1e-6 * std::abs(k)) continue;
    if (k.real() > 0.0 && std::isfinite(k.real())) candidates.push_back(k.real());
  }
  if (num.degree() == den.degree()) {
    const double k = -den.leading() / num.leading();
    if (k > 0.0) candidates.push_back(k);
  }
  if (num.degree() > den.degree()) {
    throw std::invalid_argument("stable_gain_ranges: improper plant " + g.to_string());
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<double> bounds{0.0};
  for (double k : candidates)
    if (k > bounds.back() * (1.0 + 1e-12)) bounds.push_back(k);
  bounds.push_back(kInf);
  for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
    const double lo = bounds[i];
    const double hi = bounds[i + 1];
    const double mid = std::isfinite(hi) ? (lo == 0.0 ? 0.5 * hi : std::sqrt(lo * hi))
                                         : (lo == 0.0 ? 1.0 : 2.0 * lo);
    if (is_hurwitz(den + mid * num)) {
      if (!out.intervals.empty() && out.intervals.back().hi == lo) {
        out.intervals.back().hi = hi;
      } else {
        out.intervals.push_back({lo, hi});
      }
    }
  }
  if (!out.intervals.empty() && out.intervals.front().lo == 0.0) {
    out.max_stable_gain = out.intervals.front().hi;
  }
  return out;
}

}  // namespace hevctl::lti
