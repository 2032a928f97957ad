// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/state_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/lti/slicot.h"

namespace hevctl::lti {
namespace {

using Complex = std::complex<double>;

std::string shape(const Eigen::MatrixXd& x) {
  return std::to_string(x.rows()) + "x" + std::to_string(x.cols());
}

std::string shape(const StateSpace& sys) {
  return "(n = " + std::to_string(sys.nstates()) + ", " + std::to_string(sys.noutputs()) +
         " outputs x " + std::to_string(sys.ninputs()) + " inputs)";
}

void require_finite(const Eigen::MatrixXd& x, const char* name) {
  if (!x.allFinite()) {
    throw std::invalid_argument(std::string("StateSpace: matrix ") + name + " (" + shape(x) +
                                ") has a NaN or infinite entry");
  }
}

Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
  r.topLeftCorner(x.rows(), x.cols()) = x;
  r.bottomRightCorner(y.rows(), y.cols()) = y;
  return r;
}

Eigen::MatrixXd stack_rows(const Eigen::MatrixXd& top, const Eigen::MatrixXd& bottom) {
  Eigen::MatrixXd r(top.rows() + bottom.rows(), top.cols());
  r.topRows(top.rows()) = top;
  r.bottomRows(bottom.rows()) = bottom;
  return r;
}

Eigen::MatrixXd stack_columns(const Eigen::MatrixXd& left, const Eigen::MatrixXd& right) {
  Eigen::MatrixXd r(left.rows(), left.cols() + right.cols());
  r.leftCols(left.cols()) = left;
  r.rightCols(right.cols()) = right;
  return r;
}

// (I - m)^-1 for a square m, or std::domain_error naming the loop when it is singular.
Eigen::MatrixXd inverse_of_identity_minus(const Eigen::MatrixXd& m, const char* what) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Identity(m.rows(), m.cols()) - m;
  if (x.rows() == 0) return x;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(x);
  if (!lu.isInvertible()) {
    throw std::domain_error(std::string(what) + " is singular (algebraic loop, rank " +
                            std::to_string(lu.rank()) + " of " + std::to_string(x.rows()) + ")");
  }
  return lu.inverse();
}

// Roots within tol of the origin are counted; the others are returned.
int split_origin_roots(const std::vector<Complex>& roots, double tol, std::vector<Complex>& rest) {
  int at_origin = 0;
  rest.clear();
  for (const Complex& r : roots) {
    if (std::abs(r) <= tol) {
      ++at_origin;
    } else {
      rest.push_back(r);
    }
  }
  return at_origin;
}

// lim s->0+ of one channel, for a channel whose realization has a singular A: poles and zeros
// numerically at the origin are cancelled against each other by counting.
double channel_dcgain(const TransferFunction& g) {
  if (g.num().is_zero()) return 0.0;
  const std::vector<Complex> poles = g.den().roots();
  const std::vector<Complex> zeros = g.num().roots();
  double scale = 1.0;
  for (const Complex& r : poles) scale = std::max(scale, std::abs(r));
  const double tol = 1e-6 * scale;
  std::vector<Complex> other_poles;
  std::vector<Complex> other_zeros;
  const int kp = split_origin_roots(poles, tol, other_poles);
  const int kz = split_origin_roots(zeros, tol, other_zeros);
  const double ratio = Polynomial::from_roots(other_zeros, g.num().leading())(0.0) /
                       Polynomial::from_roots(other_poles, g.den().leading())(0.0);
  if (kz > kp) return 0.0;
  if (kz == kp) return ratio;
  return std::copysign(std::numeric_limits<double>::infinity(), ratio);
}

// The eigenvalues of a, with those at the origin exact. A defective eigenvalue 0 of
// multiplicity m comes out of the QR algorithm as a cluster of radius about ‖A‖ eps^(1/m)
// (1.7e-8 for a double integrator), and the characteristic polynomial built from it has
// coefficients of 1e-16 where the exact ones are 0: their sign then decides a margin at
// ω = 0 (issue 28). The m eigenvalues nearest to the origin are taken to be at it when both
//  (a) each lies within r_m = ‖Ab‖ (n eps)^(1/m) of it, the radius to which a perturbation
//      of A of size eps ‖Ab‖ can scatter an m-fold eigenvalue (Golub & Van Loan, Matrix
//      Computations, 4th ed., §7.2.2; Ab is A balanced by TB01ID, ssbal, whose norm is the
//      scale of LAPACK's backward error), and
//  (b) (Ab/‖Ab‖)^m has at least m singular values at most max(n, 10) eps (the nullity of A^k
//      reaches the algebraic multiplicity of the eigenvalue 0 once k is its index, §7.1.4),
// for the largest such m. (a) alone would take a pair of genuine poles at ±1e-9 for a double
// integrator; (b) alone is fooled by a badly scaled A (the raw companion form of eq 28, whose
// smallest singular value is 1e-23 of its largest with no eigenvalue below 5e-4). Those
// eigenvalues are set to exactly 0; the others keep LAPACK's order and values.
std::vector<Complex> eigenvalues_with_exact_origin(const Eigen::MatrixXd& a,
                                                   const Eigen::VectorXd& b,
                                                   const Eigen::RowVectorXd& c) {
  std::vector<Complex> lambda = slicot::eigenvalues(a);
  const Eigen::Index n = a.rows();
  if (n == 0) return lambda;
  const Eigen::MatrixXd balanced = ssbal(StateSpace(a, b, c, Eigen::MatrixXd::Zero(1, 1))).a();
  const double norm = Eigen::JacobiSVD<Eigen::MatrixXd>(balanced).singularValues()(0);
  if (norm == 0.0) {
    std::fill(lambda.begin(), lambda.end(), Complex(0.0, 0.0));
    return lambda;
  }
  // The eigenvalues by distance from the origin.
  std::vector<std::size_t> nearest(lambda.size());
  for (std::size_t k = 0; k < nearest.size(); ++k) nearest[k] = k;
  std::stable_sort(nearest.begin(), nearest.end(), [&](std::size_t x, std::size_t y) {
    return std::abs(lambda[x]) < std::abs(lambda[y]);
  });
  const double n_eps = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  const double tol =
      static_cast<double>(std::max<Eigen::Index>(n, 10)) * std::numeric_limits<double>::epsilon();
  const Eigen::MatrixXd scaled = balanced / norm;
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  int exact = 0;
  // Clusters of up to kMaxOrigin eigenvalues (beyond, r_m exceeds a tenth of ‖Ab‖ and says
  // nothing); only eigenvalues within the widest radius can be part of one.
  constexpr Eigen::Index kMaxOrigin = 8;
  const Eigen::Index widest_m = std::min(n, kMaxOrigin);
  const double widest = norm * std::pow(n_eps, 1.0 / static_cast<double>(widest_m));
  const auto candidates = static_cast<Eigen::Index>(std::count_if(
      lambda.begin(), lambda.end(), [&](const Complex& z) { return std::abs(z) <= widest; }));
  for (Eigen::Index m = 1; m <= std::min(candidates, widest_m); ++m) {
    power = power * scaled;
    const double radius = norm * std::pow(n_eps, 1.0 / static_cast<double>(m));
    if (std::abs(lambda[nearest[static_cast<std::size_t>(m - 1)]]) > radius) continue;
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(power).singularValues();
    if ((sv.array() <= tol).count() >= m) exact = static_cast<int>(m);
  }
  for (int k = 0; k < exact; ++k) lambda[nearest[static_cast<std::size_t>(k)]] = Complex(0.0, 0.0);
  return lambda;
}

}  // namespace

StateSpace::StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)), d_(std::move(d)) {
  if (a_.rows() != a_.cols()) {
    throw std::invalid_argument("StateSpace: A must be square, got A " + shape(a_));
  }
  const Eigen::Index n = a_.rows();
  // Without states, default-constructed (0x0) B and C stand for 0xm and px0.
  if (n == 0 && b_.rows() == 0 && b_.cols() == 0) b_.resize(0, d_.cols());
  if (n == 0 && c_.rows() == 0 && c_.cols() == 0) c_.resize(d_.rows(), 0);
  if (b_.rows() != n) {
    throw std::invalid_argument("StateSpace: B must have as many rows as A (A " + shape(a_) +
                                "), got B " + shape(b_));
  }
  if (c_.cols() != n) {
    throw std::invalid_argument("StateSpace: C must have as many columns as A (A " + shape(a_) +
                                "), got C " + shape(c_));
  }
  if (d_.rows() != c_.rows() || d_.cols() != b_.cols()) {
    throw std::invalid_argument(
        "StateSpace: D must be (rows of C) x (columns of B) = " + std::to_string(c_.rows()) + "x" +
        std::to_string(b_.cols()) + ", got D " + shape(d_));
  }
  require_finite(a_, "A");
  require_finite(b_, "B");
  require_finite(c_, "C");
  require_finite(d_, "D");
}

StateSpace::StateSpace(const Eigen::MatrixXd& d)
    : StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, d.cols()), Eigen::MatrixXd(d.rows(), 0),
                 d) {}

Eigen::MatrixXcd StateSpace::operator()(std::complex<double> s) const {
  Eigen::MatrixXcd g = d_.cast<Complex>();
  if (nstates() == 0) return g;
  Eigen::MatrixXcd resolvent = -a_.cast<Complex>();
  resolvent.diagonal().array() += s;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(resolvent);
  g += c_.cast<Complex>() * lu.solve(b_.cast<Complex>());
  return g;
}

std::vector<std::complex<double>> StateSpace::poles() const { return slicot::eigenvalues(a_); }

Eigen::MatrixXd StateSpace::dcgain() const {
  if (nstates() == 0) return d_;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a_);
  if (lu.isInvertible()) return d_ - c_ * lu.solve(b_);
  Eigen::MatrixXd g(noutputs(), ninputs());
  for (int i = 0; i < noutputs(); ++i) {
    for (int j = 0; j < ninputs(); ++j) g(i, j) = channel_dcgain(tf(*this, i, j));
  }
  return g;
}

bool StateSpace::is_stable() const {
  const std::vector<Complex> p = poles();
  return std::all_of(p.begin(), p.end(), [](const Complex& z) { return z.real() < 0.0; });
}

StateSpace ss(const TransferFunction& g) {
  g.check_proper("ss: the transfer function");
  const int n = g.den().degree();
  const double lead = g.den().leading();
  // Monic denominator s^n + a1 s^(n-1) + ... + an; numerator b0 s^n + ... + bn.
  const auto a = [&](int k) { return g.den().coefficient(n - k) / lead; };
  const auto b = [&](int k) { return g.num().coefficient(n - k) / lead; };
  const double d = b(0);
  if (n == 0) return StateSpace(Eigen::MatrixXd::Constant(1, 1, d));
  Eigen::MatrixXd am = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd bm = Eigen::MatrixXd::Zero(n, 1);
  Eigen::MatrixXd cm(1, n);
  for (int k = 1; k <= n; ++k) {
    am(0, k - 1) = -a(k);
    cm(0, k - 1) = b(k) - d * a(k);
  }
  am.diagonal(-1).setOnes();
  bm(0, 0) = 1.0;
  return ssbal(
      StateSpace(std::move(am), std::move(bm), std::move(cm), Eigen::MatrixXd::Constant(1, 1, d)));
}

TransferFunction tf(const StateSpace& sys, int output, int input) {
  if (output < 0 || output >= sys.noutputs() || input < 0 || input >= sys.ninputs()) {
    throw std::invalid_argument("tf: channel (output " + std::to_string(output) + ", input " +
                                std::to_string(input) + ") does not exist in a system with " +
                                std::to_string(sys.noutputs()) + " outputs and " +
                                std::to_string(sys.ninputs()) + " inputs");
  }
  const double d = sys.d()(output, input);
  if (sys.nstates() == 0) return TransferFunction(d);
  const Eigen::MatrixXd& a = sys.a();
  const Eigen::VectorXd b = sys.b().col(input);
  const Eigen::RowVectorXd c = sys.c().row(output);
  const Polynomial den = Polynomial::from_roots(eigenvalues_with_exact_origin(a, b, c));
  Polynomial num = d * den;
  const double nb = b.norm();
  const double nc = c.norm();
  if (nb > 0.0 && nc > 0.0) {
    // c (sI - A)^-1 b = (det(sI - A + alpha b c) - det(sI - A)) / (alpha det(sI - A)). The
    // scale alpha makes the rank-one term as large as A, so the difference of the two
    // characteristic polynomials does not drown in their rounding.
    const double norm_a = a.norm();
    const double alpha = (norm_a > 0.0 ? norm_a : 1.0) / (nb * nc);
    const Polynomial shifted =
        Polynomial::from_roots(eigenvalues_with_exact_origin(a - alpha * b * c, b, c));
    const std::vector<double>& ps = shifted.coefficients();
    const std::vector<double>& pd = den.coefficients();
    // Both are monic of degree n: the difference has degree n - 1 at most.
    std::vector<double> q(pd.size() - 1);
    double largest = 0.0;
    for (std::size_t k = 1; k < pd.size(); ++k) {
      q[k - 1] = ps[k] - pd[k];
      largest = std::max(largest, std::abs(q[k - 1]));
    }
    // Leading coefficients at rounding level (relative to the largest coefficient, or to the
    // two coefficients they are the difference of) are zeros of the exact numerator.
    constexpr double kRelativeZero = 1e-10;
    std::size_t first = 0;
    while (first < q.size() &&
           std::abs(q[first]) <= kRelativeZero * std::max({largest, std::abs(ps[first + 1]),
                                                           std::abs(pd[first + 1])})) {
      ++first;
    }
    // Likewise trailing coefficients at rounding level of the two they are the difference of
    // (a zero at the origin: ps(0) = pd(0)); exact zeros where both characteristic polynomials
    // have a root at the origin (see eigenvalues_with_exact_origin) are already 0.
    std::size_t last = q.size();
    while (last > first && std::abs(q[last - 1]) <=
                               kRelativeZero * std::max(std::abs(ps[last]), std::abs(pd[last]))) {
      q[last - 1] = 0.0;
      --last;
    }
    std::vector<double> kept(q.begin() + static_cast<std::ptrdiff_t>(first), q.end());
    if (!kept.empty()) num += Polynomial(std::move(kept)) * (1.0 / alpha);
  }
  return TransferFunction(std::move(num), den);
}

StateSpace series(const StateSpace& sys1, const StateSpace& sys2) {
  if (sys2.ninputs() != sys1.noutputs()) {
    throw std::invalid_argument("series: sys2 " + shape(sys2) +
                                " must have as many inputs as sys1 " + shape(sys1) +
                                " has outputs");
  }
  const int n1 = sys1.nstates();
  const int n2 = sys2.nstates();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = sys1.a();
  a.bottomLeftCorner(n2, n1) = sys2.b() * sys1.c();
  a.bottomRightCorner(n2, n2) = sys2.a();
  return StateSpace(std::move(a), stack_rows(sys1.b(), sys2.b() * sys1.d()),
                    stack_columns(sys2.d() * sys1.c(), sys2.c()), sys2.d() * sys1.d());
}

StateSpace parallel(const StateSpace& sys1, const StateSpace& sys2) {
  if (sys1.ninputs() != sys2.ninputs() || sys1.noutputs() != sys2.noutputs()) {
    throw std::invalid_argument("parallel: sys1 " + shape(sys1) + " and sys2 " + shape(sys2) +
                                " must have the same numbers of inputs and outputs");
  }
  return StateSpace(block_diagonal(sys1.a(), sys2.a()), stack_rows(sys1.b(), sys2.b()),
                    stack_columns(sys1.c(), sys2.c()), sys1.d() + sys2.d());
}

StateSpace feedback(const StateSpace& sys1, const StateSpace& sys2, int sign) {
  if (sign != 1 && sign != -1) {
    throw std::invalid_argument("feedback: sign must be -1 or +1, got " + std::to_string(sign));
  }
  if (sys2.ninputs() != sys1.noutputs() || sys2.noutputs() != sys1.ninputs()) {
    throw std::invalid_argument("feedback: sys2 " + shape(sys2) + " must map the outputs of sys1 " +
                                shape(sys1) + " back to its inputs");
  }
  const double sg = sign;
  const Eigen::MatrixXd& a1 = sys1.a();
  const Eigen::MatrixXd& b1 = sys1.b();
  const Eigen::MatrixXd& c1 = sys1.c();
  const Eigen::MatrixXd& d1 = sys1.d();
  const Eigen::MatrixXd& a2 = sys2.a();
  const Eigen::MatrixXd& b2 = sys2.b();
  const Eigen::MatrixXd& c2 = sys2.c();
  const Eigen::MatrixXd& d2 = sys2.d();
  // u1 = r + sign y2, y1 = C1 x1 + D1 u1, y2 = C2 x2 + D2 y1, hence
  // y1 = E (C1 x1 + sign D1 C2 x2 + D1 r) with E = (I - sign D1 D2)^-1.
  const Eigen::MatrixXd e = inverse_of_identity_minus(sg * d1 * d2, "feedback: I - sign*D1*D2");
  const Eigen::MatrixXd y_x1 = e * c1;
  const Eigen::MatrixXd y_x2 = sg * e * d1 * c2;
  const Eigen::MatrixXd y_r = e * d1;
  // u1 = r + sign (C2 x2 + D2 y1).
  const Eigen::MatrixXd u_x1 = sg * d2 * y_x1;
  const Eigen::MatrixXd u_x2 = sg * (c2 + d2 * y_x2);
  const Eigen::MatrixXd u_r =
      Eigen::MatrixXd::Identity(sys1.ninputs(), sys1.ninputs()) + sg * d2 * y_r;
  const int n1 = sys1.nstates();
  const int n2 = sys2.nstates();
  Eigen::MatrixXd a(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = a1 + b1 * u_x1;
  a.topRightCorner(n1, n2) = b1 * u_x2;
  a.bottomLeftCorner(n2, n1) = b2 * y_x1;
  a.bottomRightCorner(n2, n2) = a2 + b2 * y_x2;
  return StateSpace(std::move(a), stack_rows(b1 * u_r, b2 * y_r), stack_columns(y_x1, y_x2), y_r);
}

StateSpace lft(const StateSpace& p, const StateSpace& k, int nu, int ny) {
  if (nu < 0 || nu > p.ninputs() || ny < 0 || ny > p.noutputs()) {
    throw std::invalid_argument("lft: nu = " + std::to_string(nu) +
                                " and ny = " + std::to_string(ny) +
                                " must not exceed the inputs and outputs of P " + shape(p));
  }
  if (k.ninputs() != ny || k.noutputs() != nu) {
    throw std::invalid_argument("lft: K " + shape(k) + " must have ny = " + std::to_string(ny) +
                                " inputs and nu = " + std::to_string(nu) + " outputs");
  }
  const int n = p.nstates();
  const int nk = k.nstates();
  const int nw = p.ninputs() - nu;
  const int nz = p.noutputs() - ny;
  const Eigen::MatrixXd b1 = p.b().leftCols(nw);
  const Eigen::MatrixXd b2 = p.b().rightCols(nu);
  const Eigen::MatrixXd c1 = p.c().topRows(nz);
  const Eigen::MatrixXd c2 = p.c().bottomRows(ny);
  const Eigen::MatrixXd d11 = p.d().topLeftCorner(nz, nw);
  const Eigen::MatrixXd d12 = p.d().topRightCorner(nz, nu);
  const Eigen::MatrixXd d21 = p.d().bottomLeftCorner(ny, nw);
  const Eigen::MatrixXd d22 = p.d().bottomRightCorner(ny, nu);
  // u = Ck xk + Dk y, y = C2 x + D21 w + D22 u, hence
  // y = S (C2 x + D22 Ck xk + D21 w) with S = (I - D22 Dk)^-1.
  const Eigen::MatrixXd s = inverse_of_identity_minus(d22 * k.d(), "lft: I - D22*Dk");
  const Eigen::MatrixXd y_x = s * c2;
  const Eigen::MatrixXd y_xk = s * d22 * k.c();
  const Eigen::MatrixXd y_w = s * d21;
  const Eigen::MatrixXd u_x = k.d() * y_x;
  const Eigen::MatrixXd u_xk = k.c() + k.d() * y_xk;
  const Eigen::MatrixXd u_w = k.d() * y_w;
  Eigen::MatrixXd a(n + nk, n + nk);
  a.topLeftCorner(n, n) = p.a() + b2 * u_x;
  a.topRightCorner(n, nk) = b2 * u_xk;
  a.bottomLeftCorner(nk, n) = k.b() * y_x;
  a.bottomRightCorner(nk, nk) = k.a() + k.b() * y_xk;
  return StateSpace(std::move(a), stack_rows(b1 + b2 * u_w, k.b() * y_w),
                    stack_columns(c1 + d12 * u_x, d12 * u_xk), d11 + d12 * u_w);
}

StateSpace vstack(const StateSpace& sys1, const StateSpace& sys2) {
  if (sys1.ninputs() != sys2.ninputs()) {
    throw std::invalid_argument("vstack: sys1 " + shape(sys1) + " and sys2 " + shape(sys2) +
                                " must have the same number of inputs");
  }
  return StateSpace(block_diagonal(sys1.a(), sys2.a()), stack_rows(sys1.b(), sys2.b()),
                    block_diagonal(sys1.c(), sys2.c()), stack_rows(sys1.d(), sys2.d()));
}

}  // namespace hevctl::lti
