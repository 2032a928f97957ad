// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/discretize.h"

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/core/format.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/lti/slicot.h"

namespace hevctl::lti {
namespace {

using Complex = std::complex<double>;

void check_sample_period(double t, const char* who) {
  if (!std::isfinite(t) || !(t > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": the sample period " + core::format_value(t) +
                                " s must be finite and positive");
  }
}

// The discrete system (A_d, B_d, C_d, D_d) of the resolvent-type maps (Tustin, backward Euler):
// with M = I - hA, A_d = M^-1 (I + gA), B_d = sb M^-1 B, C_d = sc C M^-1, D_d = D + dh C M^-1 B.
DiscreteStateSpace resolvent_map(const StateSpace& sys, double t, double h, double g, double sb,
                                 double sc, double dh, const std::string& method) {
  const Eigen::Index n = sys.nstates();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd m = eye - h * sys.a();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
  // rcond estimate of M: a pole of sys at s = 1/h makes M singular.
  const double rcond = n > 0 ? lu.rcond() : 1.0;
  if (!(rcond > 1e3 * std::numeric_limits<double>::epsilon())) {
    throw std::invalid_argument(method + ": I - " + core::format_value(h) +
                                " A is singular to working precision (reciprocal condition " +
                                core::format_value(rcond) +
                                "): the system has a pole at s = " + core::format_value(1.0 / h) +
                                " rad/s, which the map sends to z = inf");
  }
  const Eigen::MatrixXd minv_b = lu.solve(sys.b());
  // C M^-1 = (M^-T C^T)^T, by the LU factors of M^T.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu_t(m.transpose());
  const Eigen::MatrixXd c_minv = lu_t.solve(sys.c().transpose()).transpose();
  Eigen::MatrixXd ad = lu.solve(eye + g * sys.a());
  return {std::move(ad), sb * minv_b, sc * c_minv, sys.d() + dh * sys.c() * minv_b, t};
}

DiscreteStateSpace zoh(const StateSpace& sys, double t) {
  const Eigen::Index n = sys.nstates();
  const Eigen::Index m = sys.ninputs();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + m, n + m);
  big.topLeftCorner(n, n) = sys.a() * t;
  big.topRightCorner(n, m) = sys.b() * t;
  const Eigen::MatrixXd e = big.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m), sys.c(), sys.d(), t};
}

DiscreteStateSpace foh(const StateSpace& sys, double t) {
  const Eigen::Index n = sys.nstates();
  const Eigen::Index m = sys.ninputs();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + 2 * m, n + 2 * m);
  big.topLeftCorner(n, n) = sys.a() * t;
  big.block(0, n, n, m) = sys.b() * t;
  big.block(n, n + m, m, m) = Eigen::MatrixXd::Identity(m, m);  // (I/T) T
  const Eigen::MatrixXd e = big.exp();
  const Eigen::MatrixXd phi = e.topLeftCorner(n, n);
  const Eigen::MatrixXd gamma1 = e.block(0, n, n, m);
  const Eigen::MatrixXd gamma2 = e.block(0, n + m, n, m);
  Eigen::MatrixXd bd = gamma1 + phi * gamma2 - gamma2;
  return {phi, std::move(bd), sys.c(), sys.d() + sys.c() * gamma2, t};
}

// A proper real section of degree 1 or 2: `poles` one real or a conjugate pair (the one with
// Im > 0 first), `zeros` at most as many, real or a conjugate pair. Its response is
// prod(z - zeros) / prod(z - poles), realized without polynomial coefficients:
// 1 + N_r(z)/den(z) with the residual N_r from the roots, in modal form.
StateSpace section(const std::vector<Complex>& poles, const std::vector<Complex>& zeros) {
  if (poles.size() == 1) {
    const double p = poles[0].real();
    if (zeros.empty()) {  // 1/(z - p)
      return {Eigen::MatrixXd::Constant(1, 1, p), Eigen::MatrixXd::Ones(1, 1),
              Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1)};
    }
    const double q = zeros[0].real();  // (z - q)/(z - p) = 1 + (p - q)/(z - p)
    return {Eigen::MatrixXd::Constant(1, 1, p), Eigen::MatrixXd::Ones(1, 1),
            Eigen::MatrixXd::Constant(1, 1, p - q), Eigen::MatrixXd::Ones(1, 1)};
  }
  const Complex p = poles[0];
  const double sigma = p.real();
  const double omega = p.imag();
  // N(z) over (z - p)(z - p̄), N of degree <= 2 from the zeros; d = N's z^2 coefficient.
  auto numerator = [&zeros](Complex z) {
    Complex v = 1.0;
    for (const Complex& q : zeros) v *= z - q;
    return v;
  };
  const double d = zeros.size() == 2 ? 1.0 : 0.0;
  // Residue of N/((z - p)(z - p̄)) - d at p: (N(p) - d (p - p)(p - p̄)) / (p - p̄) = N(p)/(2jω).
  const Complex r = numerator(p) / Complex(0.0, 2.0 * omega);
  Eigen::MatrixXd a(2, 2);
  a << sigma, -omega, omega, sigma;
  Eigen::MatrixXd b(2, 1);
  b << 1.0, 0.0;
  Eigen::MatrixXd c(1, 2);
  c << 2.0 * r.real(), -2.0 * r.imag();
  return {a, b, c, Eigen::MatrixXd::Constant(1, 1, d)};
}

// Real roots and conjugate pairs (Im > 0 representative) of a self-conjugate list.
struct RootGroups {
  std::vector<double> real;
  std::vector<Complex> pairs;
};

RootGroups group_roots(const std::vector<Complex>& roots, double scale) {
  RootGroups g;
  for (const Complex& z : roots) {
    const double tol = 1e-12 * std::max(scale, std::abs(z));
    if (std::abs(z.imag()) <= tol) {
      g.real.push_back(z.real());
    } else if (z.imag() > 0.0) {
      g.pairs.push_back(z);
    }
  }
  return g;
}

std::string complex_text(Complex z) {
  return "(" + core::format_value(z.real()) + (z.imag() < 0 ? " - " : " + ") +
         core::format_value(std::abs(z.imag())) + "j)";
}

DiscreteStateSpace matched(const StateSpace& sys, double t) {
  if (sys.ninputs() != 1 || sys.noutputs() != 1) {
    throw std::invalid_argument("c2d: the matched pole-zero method needs a SISO system, got " +
                                std::to_string(sys.noutputs()) + " outputs and " +
                                std::to_string(sys.ninputs()) + " inputs");
  }
  const int n = sys.nstates();
  if (n == 0)
    return {Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1), Eigen::MatrixXd(1, 0), sys.d(), t};
  const std::vector<Complex> poles_c = slicot::eigenvalues(sys.a());
  const double dval = sys.d()(0, 0);
  std::vector<Complex> zeros_c;
  if (dval != 0.0) {
    zeros_c = slicot::eigenvalues(sys.a() - sys.b() * sys.c() / dval);
  } else {
    zeros_c = tf(sys).zeros();
  }
  auto map = [t](const std::vector<Complex>& s, const char* what) {
    std::vector<Complex> z;
    for (const Complex& x : s) {
      const Complex e = std::exp(x * t);
      if (!std::isfinite(e.real()) || !std::isfinite(e.imag())) {
        throw std::invalid_argument(
            std::string("c2d: matched: the ") + what + " " + complex_text(x) +
            " maps to a non-finite e^{sT} at T = " + core::format_value(t) + " s");
      }
      z.push_back(e);
    }
    return z;
  };
  const std::vector<Complex> poles_d = map(poles_c, "pole");
  std::vector<Complex> zeros_d = map(zeros_c, "zero");
  const int infinite_zeros = n - static_cast<int>(zeros_c.size());
  for (int i = 0; i + 1 < infinite_zeros; ++i) zeros_d.emplace_back(-1.0, 0.0);

  // Gain matched at s0 (real), z0 = e^{s0 T}: s0 = 0 unless a pole or zero is within √ε of it.
  double s0 = 0.0;
  const double tol = std::sqrt(std::numeric_limits<double>::epsilon());
  auto near_s0 = [&](double s) {
    for (const Complex& x : poles_c) {
      if (std::abs(x - s) < tol) return true;
    }
    for (const Complex& x : zeros_c) {
      if (std::abs(x - s) < tol) return true;
    }
    return false;
  };
  while (near_s0(s0)) s0 += 0.1 / t;

  double scale = 1.0;
  for (const Complex& z : poles_d) scale = std::max(scale, std::abs(z));
  const RootGroups p = group_roots(poles_d, scale);
  const RootGroups q = group_roots(zeros_d, scale);
  // Each section: its poles (one real, a conjugate pair, or two real) and its zeros (at most as
  // many). The complex zero pairs go to the complex pole pairs, then to two real poles each
  // (enough exist, as deg N <= deg D).
  std::vector<std::vector<Complex>> sections_p;
  std::vector<std::vector<Complex>> sections_z;
  for (const Complex& z : p.pairs) {
    sections_p.push_back({z, std::conj(z)});
    sections_z.emplace_back();
  }
  std::size_t next_real = 0;
  for (std::size_t k = 0; k < q.pairs.size(); ++k) {
    const std::vector<Complex> zeros = {q.pairs[k], std::conj(q.pairs[k])};
    if (k < p.pairs.size()) {
      sections_z[k] = zeros;
    } else {
      sections_p.push_back({p.real[next_real], p.real[next_real + 1]});
      sections_z.push_back(zeros);
      next_real += 2;
    }
  }
  for (; next_real < p.real.size(); ++next_real) {
    sections_p.push_back({Complex(p.real[next_real], 0.0)});
    sections_z.emplace_back();
  }
  // Real zeros: to first-order sections with no zero, then to second-order ones with room.
  for (double x : q.real) {
    bool placed = false;
    for (std::size_t pass = 0; pass < 2 && !placed; ++pass) {
      for (std::size_t i = 0; i < sections_p.size() && !placed; ++i) {
        const bool first_pass_fit = sections_p[i].size() == 1 && sections_z[i].empty();
        const bool second_pass_fit = sections_z[i].size() < sections_p[i].size();
        if (pass == 0 ? first_pass_fit : second_pass_fit) {
          sections_z[i].emplace_back(x, 0.0);
          placed = true;
        }
      }
    }
    if (!placed) {
      throw std::invalid_argument("c2d: matched: the system has more zeros (" +
                                  std::to_string(zeros_d.size()) + ") than poles (" +
                                  std::to_string(n) + ")");
    }
  }

  // Cascade, each section realized from its roots; two real poles in one section use the
  // product of two first-order sections.
  StateSpace cascade(Eigen::MatrixXd::Ones(1, 1));
  for (std::size_t i = 0; i < sections_p.size(); ++i) {
    const auto& sp = sections_p[i];
    const auto& sz = sections_z[i];
    StateSpace s;
    if (sp.size() == 2 && std::abs(sp[0].imag()) == 0.0) {
      // Two real poles with a complex zero pair: 1 + N_r/((z - p1)(z - p2)) by partial
      // fractions, N(p_k)/(p_k - p_other) residues.
      const double p1 = sp[0].real();
      const double p2 = sp[1].real();
      auto numerator = [&sz](double z) {
        Complex v = 1.0;
        for (const Complex& x : sz) v *= z - x;
        return v.real();
      };
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
      a(0, 0) = p1;
      a(1, 1) = p2;
      Eigen::MatrixXd b = Eigen::MatrixXd::Ones(2, 1);
      Eigen::MatrixXd c(1, 2);
      c << numerator(p1) / (p1 - p2), numerator(p2) / (p2 - p1);
      s = StateSpace(a, b, c, Eigen::MatrixXd::Ones(1, 1));
    } else {
      s = section(sp, sz);
    }
    cascade = series(cascade, s);
  }
  const Complex z0 = std::exp(s0 * t);
  const Complex unit = cascade(z0)(0, 0);  // response of the monic cascade, a discrete one
  const Complex target = sys(Complex(s0, 0.0))(0, 0);
  const double k = (target / unit).real();
  return {cascade.a(), cascade.b(), k * cascade.c(), k * cascade.d(), t};
}

}  // namespace

std::string_view to_string(C2dMethod method) { return core::name_of(kC2dMethodNames, method); }

C2dMethod parse_c2d_method(std::string_view name) {
  return core::parse_name(kC2dMethodNames, name, "discretization method");
}

DiscreteStateSpace::DiscreteStateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c,
                                       Eigen::MatrixXd d, double sample_period)
    : sys_(std::move(a), std::move(b), std::move(c), std::move(d)), sample_period_(sample_period) {
  check_sample_period(sample_period, "DiscreteStateSpace");
}

Eigen::MatrixXd DiscreteStateSpace::dcgain() const {
  if (nstates() == 0) return d();
  Eigen::MatrixXd m = -a();
  m.diagonal().array() += 1.0;
  return d() + c() * Eigen::PartialPivLU<Eigen::MatrixXd>(m).solve(b());
}

Eigen::MatrixXcd DiscreteStateSpace::operator()(std::complex<double> z) const { return sys_(z); }

std::vector<std::complex<double>> DiscreteStateSpace::poles() const {
  if (nstates() == 0) return {};
  return slicot::eigenvalues(a());
}

bool DiscreteStateSpace::is_stable() const {
  for (const auto& z : poles()) {
    if (!(std::abs(z) < 1.0)) return false;
  }
  return true;
}

DiscreteStateSpace c2d(const StateSpace& sys, double sample_period, const C2dOptions& options) {
  check_sample_period(sample_period, "c2d");
  const double t = sample_period;
  const double w = options.prewarp_rad_s;
  if (w != 0.0) {
    if (options.method != C2dMethod::kTustin) {
      throw std::invalid_argument("c2d: a prewarp frequency (" + core::format_value(w) +
                                  " rad/s) needs the tustin method, not " +
                                  std::string(to_string(options.method)));
    }
    const double nyquist = std::numbers::pi / t;
    if (!std::isfinite(w) || !(w > 0.0) || !(w < nyquist)) {
      throw std::invalid_argument("c2d: the prewarp frequency " + core::format_value(w) +
                                  " rad/s must be in (0, pi/T) = (0, " +
                                  core::format_value(nyquist) +
                                  ") rad/s for T = " + core::format_value(t) + " s");
    }
  }
  if (sys.nstates() == 0) return {sys.a(), sys.b(), sys.c(), sys.d(), t};
  switch (options.method) {
    case C2dMethod::kZoh:
      return zoh(sys, t);
    case C2dMethod::kFoh:
      return foh(sys, t);
    case C2dMethod::kTustin: {
      // s = β (z - 1)/(z + 1), h = 1/β.
      const double h = w != 0.0 ? std::tan(w * t / 2.0) / w : t / 2.0;
      const double root = std::sqrt(2.0 * h);
      return resolvent_map(sys, t, h, h, root, root, h, "c2d (tustin)");
    }
    case C2dMethod::kMatched:
      return matched(sys, t);
    case C2dMethod::kBackwardEuler:
      // A_d = M^-1 with M = I - AT: the (I + gA) factor with g = 0.
      return resolvent_map(sys, t, t, 0.0, t, 1.0, t, "c2d (backward-euler)");
  }
  throw std::invalid_argument("c2d: unknown method");
}

Eigen::VectorXcd frequency_response(const DiscreteStateSpace& g, const Eigen::VectorXd& omega) {
  if (g.ninputs() != 1 || g.noutputs() != 1) {
    throw std::invalid_argument("frequency_response: a SISO system is needed, got " +
                                std::to_string(g.noutputs()) + " outputs and " +
                                std::to_string(g.ninputs()) + " inputs");
  }
  Eigen::VectorXcd h(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const double wt = omega(k) * g.sample_period();
    h(k) = g(Complex(std::cos(wt), std::sin(wt)))(0, 0);
  }
  return h;
}

StateSpace balanced_realization(const TransferFunction& g) {
  g.check_proper("balanced_realization: the system");
  return balanced_realization(ss(g));
}

}  // namespace hevctl::lti
