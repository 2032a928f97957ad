// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/reduction.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hevctl/lti/slicot.h"

namespace hevctl::lti {
namespace {

std::size_t to_size(int i) { return static_cast<std::size_t>(i); }

double entry(const std::vector<double>& row, std::size_t j) {
  return j < row.size() ? row[j] : 0.0;
}

// The polynomial with the Routh rows of s^power (powers power, power-2, ...) and of
// s^(power-1) (powers power-1, power-3, ...) interleaved, highest power first.
Polynomial interleave_rows(const std::vector<double>& even, const std::vector<double>& odd,
                           int power) {
  std::vector<double> c(to_size(power + 1), 0.0);
  for (int i = 0; i <= power; ++i) {
    const auto j = to_size(i / 2);
    c[to_size(i)] = i % 2 == 0 ? entry(even, j) : entry(odd, j);
  }
  return Polynomial(std::move(c));
}

void check_order(const TransferFunction& g, int order, const char* method) {
  g.check_proper(std::string(method) + ": the system");
  const int n = g.den().degree();
  if (order < 0 || order >= n) {
    throw std::invalid_argument(std::string(method) + ": order " + std::to_string(order) +
                                " must satisfy 0 <= order < " + std::to_string(n) +
                                " (the order of " + g.to_string() + ")");
  }
}

// s * p
Polynomial times_s(const Polynomial& p) { return p * Polynomial{1.0, 0.0}; }

// The coefficients of p, highest first, padded with leading zeros to `length` and reversed:
// s^(length-1) p(1/s).
Polynomial reciprocal(const Polynomial& p, int length) {
  std::vector<double> c(to_size(length), 0.0);
  const auto& pc = p.coefficients();
  for (std::size_t i = 0; i < pc.size(); ++i) c[pc.size() - 1 - i] = pc[i];
  return Polynomial(std::move(c));
}

}  // namespace

RouthTable routh_table(const Polynomial& p) {
  if (p.is_zero()) throw std::invalid_argument("routh_table: the zero polynomial has no array");
  const int n = p.degree();
  const auto& c = p.coefficients();
  RouthTable t;
  std::vector<double> first;
  std::vector<double> second;
  for (int i = 0; i <= n; ++i) (i % 2 == 0 ? first : second).push_back(c[to_size(i)]);
  t.rows.push_back(std::move(first));
  if (n == 0) return t;
  t.rows.push_back(std::move(second));
  for (int power = n - 2; power >= 0; --power) {
    const auto& lower = t.rows.back();
    if (lower[0] == 0.0) {
      t.complete = false;
      t.zero_pivot_power = power + 1;
      return t;
    }
    const auto& upper = t.rows[t.rows.size() - 2];
    std::vector<double> row(to_size(power / 2 + 1));
    const double ratio = upper[0] / lower[0];
    for (std::size_t j = 0; j < row.size(); ++j) {
      row[j] = entry(upper, j + 1) - ratio * entry(lower, j + 1);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<double> routh_next_row(const std::vector<double>& upper,
                                   const std::vector<double>& lower) {
  if (lower.empty() || upper.empty() || lower[0] == 0.0) {
    throw std::invalid_argument(
        "routh_next_row: the row above must have a non-zero first entry (got " +
        (lower.empty() ? std::string("an empty row") : std::to_string(lower[0])) +
        ") and the row two above must not be empty");
  }
  const std::size_t length = std::max<std::size_t>(std::max(upper.size(), lower.size()) - 1, 1);
  std::vector<double> row(length);
  const double ratio = upper[0] / lower[0];
  for (std::size_t j = 0; j < length; ++j) {
    row[j] = entry(upper, j + 1) - ratio * entry(lower, j + 1);
  }
  return row;
}

RouthReduction routh_table_reduction(const TransferFunction& g, int order) {
  check_order(g, order, "routh_table_reduction");
  const int n = g.den().degree();
  const int m = g.num().degree();
  RouthReduction r;
  r.denominator_table = routh_table(g.den());
  if (m < 0) {  // G = 0
    r.reduced = TransferFunction(Polynomial(), Polynomial::constant(1.0));
    return r;
  }
  r.numerator_table = routh_table(g.num());
  const int q = std::max(order - (n - m), 0);
  // Rows needed: s^k and s^(k-1) of D (indices n-k, n-k+1), s^q and s^(q-1) of N.
  auto rows_of = [](const RouthTable& t, int degree, int power, const char* which) {
    const auto index = to_size(degree - power);
    if (index >= t.rows.size()) {
      throw std::invalid_argument(std::string("routh_table_reduction: the Routh array of the ") +
                                  which + " has a zero first-column entry in the row of s^" +
                                  std::to_string(t.zero_pivot_power) + ", so its row of s^" +
                                  std::to_string(power) + " does not exist");
    }
    return t.rows[index];
  };
  const auto d_even = rows_of(r.denominator_table, n, order, "denominator");
  const auto d_odd = order >= 1 ? rows_of(r.denominator_table, n, order - 1, "denominator")
                                : std::vector<double>{};
  const auto n_even = rows_of(r.numerator_table, m, q, "numerator");
  const auto n_odd =
      q >= 1 ? rows_of(r.numerator_table, m, q - 1, "numerator") : std::vector<double>{};
  r.reduced =
      TransferFunction(interleave_rows(n_even, n_odd, q), interleave_rows(d_even, d_odd, order));
  return r;
}

HuttonFriedlandReduction hutton_friedland_reduction(const TransferFunction& g, int order) {
  check_order(g, order, "hutton_friedland_reduction");
  const int n = g.den().degree();
  const double d0 = g.den().coefficient(0);
  if (d0 == 0.0) {
    throw std::invalid_argument("hutton_friedland_reduction: the denominator of " + g.to_string() +
                                " vanishes at s = 0 (a pole at the origin); the reciprocal "
                                "system of the Routh approximation does not exist");
  }
  HuttonFriedlandReduction r;
  r.feedthrough = g.num().degree() == n ? g.num().leading() / g.den().leading() : 0.0;
  const Polynomial sp_num = g.num() - r.feedthrough * g.den();  // degree <= n-1 (to rounding)
  // Reciprocal system: D̂ = s^n D(1/s), N̂ = s^(n-1) N_sp(1/s).
  const Polynomial dhat = reciprocal(g.den(), n + 1);
  // N̂'s coefficient of s^(n-1-i) is N_sp's of s^i; a rounding residue in N_sp's s^n
  // coefficient is dropped.
  std::vector<double> sp(to_size(n), 0.0);
  for (int i = 0; i < n; ++i) sp[to_size(i)] = sp_num.coefficient(i);
  const RouthTable t = routh_table(dhat);
  if (!t.complete) {
    throw std::invalid_argument("hutton_friedland_reduction: the alpha table of " + g.to_string() +
                                " has a zero pivot in the row of s^" +
                                std::to_string(t.zero_pivot_power) +
                                " of the reciprocal denominator " + dhat.to_string());
  }
  // Routh rows of D̂ as polynomials: R_i has the entries of rows[i] at powers n-i, n-i-2, ...
  std::vector<Polynomial> rows_poly;
  for (int i = 0; i <= n; ++i) rows_poly.push_back(interleave_rows(t.rows[to_size(i)], {}, n - i));
  for (int i = 1; i <= n; ++i) {
    r.alpha.push_back(t.rows[to_size(i - 1)][0] / t.rows[to_size(i)][0]);
  }
  // beta: N̂ = sum_i beta_i R_i, by elimination from the highest power down.
  std::vector<double> residual = sp;  // residual[j]: coefficient of s^(n-1-j)
  for (int i = 1; i <= n; ++i) {
    const int power = n - i;
    const double lead = t.rows[to_size(i)][0];
    const double beta = residual[to_size(n - 1 - power)] / lead;
    r.beta.push_back(beta);
    const auto& row = t.rows[to_size(i)];
    for (std::size_t j = 0; j < row.size(); ++j) {
      const int pw = power - 2 * static_cast<int>(j);
      residual[to_size(n - 1 - pw)] -= beta * row[j];
    }
  }
  if (order == 0) {
    r.reduced = TransferFunction(g.dcgain());
    return r;
  }
  // Truncated expansion: R^(k)_(k+1) = 0, R^(k)_k = 1, R^(k)_(i-1) = alpha_i s R^(k)_i +
  // R^(k)_(i+1).
  const int k = order;
  std::vector<Polynomial> rk(to_size(k + 2));
  rk[to_size(k + 1)] = Polynomial();
  rk[to_size(k)] = Polynomial::constant(1.0);
  for (int i = k; i >= 1; --i) {
    rk[to_size(i - 1)] = r.alpha[to_size(i - 1)] * times_s(rk[to_size(i)]) + rk[to_size(i + 1)];
  }
  const Polynomial dhat_k = rk[0] + rk[1];
  Polynomial nhat_k;
  for (int i = 1; i <= k; ++i) nhat_k += r.beta[to_size(i - 1)] * rk[to_size(i)];
  // Back from the reciprocal: D_k = s^k D̂_k(1/s), N_k = s^(k-1) N̂_k(1/s).
  const Polynomial den_k = reciprocal(dhat_k, k + 1);
  const Polynomial num_k = reciprocal(nhat_k, k);
  r.reduced = TransferFunction(num_k + r.feedthrough * den_k, den_k);
  return r;
}

namespace {

struct Ab09adResult {
  Eigen::MatrixXd a, b, c;
  std::vector<double> hsv;
  int iwarn = 0;
};

// AB09AD (continuous, square-root B&T, scaling, fixed order nr) on a stable (A, B, C). JOB =
// 'B' (square-root, not balancing-free): the result is balanced, with nr = n too.
Ab09adResult ab09ad(const Eigen::MatrixXd& a_in, const Eigen::MatrixXd& b_in,
                    const Eigen::MatrixXd& c_in, int nr_in) {
  Ab09adResult r;
  Eigen::MatrixXd a = a_in;
  Eigen::MatrixXd b = b_in;
  Eigen::MatrixXd c = c_in;
  const int n = slicot::fortran_int(a.rows());
  const int m = slicot::fortran_int(b.cols());
  const int p = slicot::fortran_int(c.rows());
  const int lda = slicot::leading_dimension(a);
  const int ldb = slicot::leading_dimension(b);
  const int ldc = slicot::leading_dimension(c);
  int nr = nr_in;
  std::vector<double> hsv(to_size(std::max(n, 1)), 0.0);
  const double tol = 0.0;
  // The documentation says LIWORK = 0 for JOB = 'B', but AB09AX pivots an LU factorization
  // of an nr-by-nr matrix in IWORK when nr = n (valgrind: DGETRF2 writes past one entry while
  // balanced_realization keeps the full order): give it n.
  std::vector<int> iwork(to_size(std::max(n, 1)), 0);
  const int ldwork = std::max(1, n * (2 * n + std::max({n, m, p}) + 5) + n * (n + 1) / 2) + 8 * n;
  std::vector<double> dwork(to_size(ldwork));
  int iwarn = 0;
  int info = 0;
  slicot::ab09ad_("C", "B", "S", "F", &n, &m, &p, &nr, slicot::fortran_data(a), &lda,
                  slicot::fortran_data(b), &ldb, slicot::fortran_data(c), &ldc, hsv.data(), &tol,
                  iwork.data(), dwork.data(), &ldwork, &iwarn, &info, 1, 1, 1, 1);
  if (info != 0) {
    const char* meaning = info == 1   ? "the reduction of A to real Schur form failed"
                          : info == 2 ? "the state matrix A is not stable"
                          : info == 3 ? "the computation of the Hankel singular values failed"
                                      : "illegal argument";
    throw slicot::SlicotError("AB09AD", info, meaning);
  }
  r.a = a.topLeftCorner(nr, nr);
  r.b = b.topRows(nr);
  r.c = c.leftCols(nr);
  r.hsv.assign(hsv.begin(), hsv.begin() + n);
  r.iwarn = iwarn;
  return r;
}

bool all_stable(const Eigen::MatrixXd& a) {
  for (const auto& z : slicot::eigenvalues(a)) {
    if (!(z.real() < 0.0)) return false;
  }
  return true;
}

Eigen::MatrixXd diag(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
  r.topLeftCorner(x.rows(), x.cols()) = x;
  r.bottomRightCorner(y.rows(), y.cols()) = y;
  return r;
}

// A = diag(A_s, A_u) after TB01KD's additive spectral decomposition (unchanged when A is
// stable): the leading stable_states × stable_states block has Re λ < -1e-10 max(1, |λ|max).
struct StableUnstableSplit {
  Eigen::MatrixXd a, b, c;
  int stable_states = 0;
};

StableUnstableSplit stable_unstable_split(const StateSpace& sys) {
  const int n = sys.nstates();
  Eigen::MatrixXd a = sys.a();
  Eigen::MatrixXd b = sys.b();
  Eigen::MatrixXd c = sys.c();
  const int m = sys.ninputs();
  const int p = sys.noutputs();
  int ns = n;
  if (!all_stable(a)) {
    double radius = 1.0;
    for (const auto& z : slicot::eigenvalues(a)) radius = std::max(radius, std::abs(z));
    const double alpha = -1e-10 * radius;
    const int lda = slicot::leading_dimension(a);
    const int ldb = slicot::leading_dimension(b);
    const int ldc = slicot::leading_dimension(c);
    Eigen::MatrixXd u(n, n);
    std::vector<double> wr(to_size(n));
    std::vector<double> wi(to_size(n));
    const int ldwork = std::max(1, 3 * n) + n * n;
    std::vector<double> dwork(to_size(ldwork));
    int ndim = 0;
    int info = 0;
    slicot::tb01kd_("C", "S", "G", &n, &m, &p, &alpha, a.data(), &lda, slicot::fortran_data(b),
                    &ldb, slicot::fortran_data(c), &ldc, &ndim, u.data(), &n, wr.data(), wi.data(),
                    dwork.data(), &ldwork, &info, 1, 1, 1);
    if (info != 0) {
      const char* meaning =
          info == 1   ? "the QR algorithm failed"
          : info == 2 ? "the ordering of the real Schur form failed"
          : info == 3 ? "the stable and unstable blocks could not be separated (close eigenvalues)"
                      : "illegal argument";
      throw slicot::SlicotError("TB01KD", info, meaning);
    }
    ns = ndim;
  }
  return {std::move(a), std::move(b), std::move(c), ns};
}

}  // namespace

std::vector<double> hankel_singular_values(const StateSpace& sys) {
  if (sys.nstates() == 0) return {};
  if (!all_stable(sys.a())) {
    throw std::invalid_argument(
        "hankel_singular_values: the system is not stable (an eigenvalue of A has Re >= 0)");
  }
  return ab09ad(sys.a(), sys.b(), sys.c(), sys.nstates()).hsv;
}

BalancedTruncation balanced_truncation(const StateSpace& sys, int order) {
  const int n = sys.nstates();
  if (order < 0 || order >= n) {
    throw std::invalid_argument("balanced_truncation: order " + std::to_string(order) +
                                " must satisfy 0 <= order < " + std::to_string(n) +
                                " (the number of states)");
  }
  // Additive decomposition G = G_s + G_u by TB01KD: the leading block has Re λ < alpha.
  const int m = sys.ninputs();
  const int p = sys.noutputs();
  StableUnstableSplit split = stable_unstable_split(sys);
  const Eigen::MatrixXd& a = split.a;
  const Eigen::MatrixXd& b = split.b;
  const Eigen::MatrixXd& c = split.c;
  const int ns = split.stable_states;
  BalancedTruncation r;
  r.unstable_states = n - ns;
  if (order < r.unstable_states) {
    throw std::invalid_argument("balanced_truncation: order " + std::to_string(order) +
                                " is below the " + std::to_string(r.unstable_states) +
                                " unstable states, which are kept");
  }
  const Eigen::MatrixXd as = a.topLeftCorner(ns, ns);
  const Eigen::MatrixXd bs = b.topRows(ns);
  const Eigen::MatrixXd cs = c.leftCols(ns);
  const int nu = n - ns;
  const Eigen::MatrixXd au = a.bottomRightCorner(nu, nu);
  const Eigen::MatrixXd bu = b.bottomRows(nu);
  const Eigen::MatrixXd cu = c.rightCols(nu);
  Eigen::MatrixXd ar(0, 0);
  Eigen::MatrixXd br(0, m);
  Eigen::MatrixXd cr(p, 0);
  const int kr = order - nu;
  if (ns > 0) {
    r.hankel_singular_values = ab09ad(as, bs, cs, ns).hsv;
    if (kr > 0) {
      Ab09adResult red = ab09ad(as, bs, cs, kr);
      ar = std::move(red.a);
      br = std::move(red.b);
      cr = std::move(red.c);
      if (red.iwarn == 1) {
        r.message = "the stable part's minimal order is " + std::to_string(ar.rows()) +
                    " < the requested " + std::to_string(kr) + "; AB09AD returned order " +
                    std::to_string(ar.rows());
      }
    }
  }
  r.stable_order = static_cast<int>(ar.rows());
  for (std::size_t i = to_size(r.stable_order); i < r.hankel_singular_values.size(); ++i) {
    r.error_bound += 2.0 * r.hankel_singular_values[i];
  }
  Eigen::MatrixXd b_all(br.rows() + bu.rows(), m);
  b_all << br, bu;
  Eigen::MatrixXd c_all(p, cr.cols() + cu.cols());
  c_all << cr, cu;
  r.reduced = StateSpace(diag(ar, au), std::move(b_all), std::move(c_all), sys.d());
  if (r.reduced.ninputs() == 1 && r.reduced.noutputs() == 1) r.reduced_tf = tf(r.reduced);
  return r;
}

StateSpace balanced_realization(const StateSpace& sys) {
  const int n = sys.nstates();
  if (n == 0) return sys;
  const int m = sys.ninputs();
  const int p = sys.noutputs();
  const StableUnstableSplit split = stable_unstable_split(sys);
  const int ns = split.stable_states;
  const int nu = n - ns;
  Eigen::MatrixXd ar(0, 0);
  Eigen::MatrixXd br(0, m);
  Eigen::MatrixXd cr(p, 0);
  if (ns > 0) {
    Ab09adResult bal =
        ab09ad(split.a.topLeftCorner(ns, ns), split.b.topRows(ns), split.c.leftCols(ns), ns);
    ar = std::move(bal.a);
    br = std::move(bal.b);
    cr = std::move(bal.c);
  }
  Eigen::MatrixXd b_all(br.rows() + nu, m);
  b_all << br, split.b.bottomRows(nu);
  Eigen::MatrixXd c_all(p, cr.cols() + nu);
  c_all << cr, split.c.rightCols(nu);
  return StateSpace(diag(ar, split.a.bottomRightCorner(nu, nu)), std::move(b_all), std::move(c_all),
                    sys.d());
}

BalancedTruncation balanced_truncation(const TransferFunction& g, int order) {
  if (!g.is_proper()) {
    throw std::invalid_argument("balanced_truncation: the system " + g.to_string() +
                                " is improper");
  }
  return balanced_truncation(ss(g), order);
}

std::vector<double> power_series_at_zero(const TransferFunction& g, int count) {
  if (count < 0) {
    throw std::invalid_argument("power_series_at_zero: count " + std::to_string(count) + " < 0");
  }
  const double d0 = g.den().coefficient(0);
  if (d0 == 0.0) {
    throw std::invalid_argument("power_series_at_zero: " + g.to_string() + " has a pole at s = 0");
  }
  std::vector<double> c(to_size(count), 0.0);
  for (int i = 0; i < count; ++i) {
    double v = g.num().coefficient(i);
    for (int j = 1; j <= i; ++j) v -= g.den().coefficient(j) * c[to_size(i - j)];
    c[to_size(i)] = v / d0;
  }
  return c;
}

}  // namespace hevctl::lti
