// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/robust/hinf.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "hevctl/lti/norms.h"
#include "hevctl/lti/slicot.h"

namespace hevctl::robust {

namespace {

using Eigen::MatrixXd;
using lti::StateSpace;

// Relative slack of the achieved-norm check (AB13DD's tolerance is 1e-10; SB10FD's result is
// accurate to about sqrt(eps) near γ_opt).
constexpr double kNormSlack = 1e-6;
// Doublings of γ looking for a feasible upper end (from 1: up to 2^40 ≈ 1.1e12).
constexpr int kMaxDoublings = 40;

double elapsed_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string format(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

// A realization of a weight, or an empty system (0 outputs) when the weight is absent.
StateSpace realize(const lti::TransferFunction& w, const char* name) {
  if (!w.is_proper()) {
    throw std::invalid_argument(std::string("augw: weight ") + name + " = " + w.to_string() +
                                " is improper; the weights must be proper");
  }
  return lti::ss(w);
}

// Workspace of SB10FD (SLICOT 5.0 documentation: the minimum and the upper bound; the larger).
int sb10fd_ldwork(int n, int m, int np, int m2, int np2) {
  const int m1 = m - m2;
  const int np1 = np - np2;
  const int nd1 = np1 - m2;
  const int nd2 = m1 - np2;
  using std::max;
  const int lw1 = (n + np1 + 1) * (n + m2) + max(3 * (n + m2) + n + np1, 5 * (n + m2));
  const int lw2 = (n + np2) * (n + m1 + 1) + max(3 * (n + np2) + n + m1, 5 * (n + np2));
  const int lw3 = m2 + np1 * np1 + max({np1 * max(n, m1), 3 * m2 + np1, 5 * m2});
  const int lw4 = np2 + m1 * m1 + max({max(n, np1) * m1, 3 * np2 + m1, 5 * np2});
  const int lw5 = 2 * n * n + n * (m + np) +
                  max({1, m * m + max(2 * m1, 3 * n * n + max(n * m, 10 * n * n + 12 * n + 5)),
                       np * np + max(2 * np1, 3 * n * n + max(n * np, 10 * n * n + 12 * n + 5))});
  const int lw6 =
      2 * n * n + n * (m + np) +
      max(1, m2 * np2 + np2 * np2 + m2 * m2 +
                 max({nd1 * nd1 + max(2 * nd1, (nd1 + nd2) * np2),
                      nd2 * nd2 + max(2 * nd2, nd2 * m2), 3 * n,
                      n * (2 * np2 + m2) +
                          max(2 * n * m2, m2 * np2 + max(m2 * m2 + 3 * m2,
                                                         np2 * (2 * np2 + m2 + max(np2, n))))}));
  const int minwrk =
      n * m + np * (n + m) + m2 * m2 + np2 * np2 + max({1, lw1, lw2, lw3, lw4, lw5, lw6});
  const int q = max({m1, m2, np1, np2});
  const int upper =
      2 * q * (3 * q + 2 * n) +
      max({1, (n + q) * (n + q + 6), q * (q + max({n, q, 5}) + 1),
           2 * n * (n + 2 * q) +
               max({1, 4 * q * q + max(2 * q, 3 * n * n + max(2 * n * q, 10 * n * n + 12 * n + 5)),
                    q * (3 * n + 3 * q + max(2 * n, 4 * q + max(n, q)))})});
  return max(minwrk, upper);
}

// SB10FD's INFO 0 to 8 in order; 9 (and any other code) is a singular I + Tu D11hat Ty D22.
HinfInfo info_from_sb10fd(int info) {
  constexpr std::array kByInfo = {HinfInfo::kOk,
                                  HinfInfo::kP12JwAxisZero,
                                  HinfInfo::kP21JwAxisZero,
                                  HinfInfo::kD12RankDeficient,
                                  HinfInfo::kD21RankDeficient,
                                  HinfInfo::kSvdFailed,
                                  HinfInfo::kNotAdmissible,
                                  HinfInfo::kXRiccatiFailed,
                                  HinfInfo::kYRiccatiFailed};
  return info >= 0 && info < static_cast<int>(kByInfo.size())
             ? kByInfo[static_cast<std::size_t>(info)]
             : HinfInfo::kSingularD;
}

double spectral_abscissa(const MatrixXd& a) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const std::complex<double>& p : lti::slicot::eigenvalues(a))
    worst = std::max(worst, p.real());
  return a.rows() == 0 ? -std::numeric_limits<double>::infinity() : worst;
}

void check_sizes(const StateSpace& p, int ncon, int nmeas) {
  if (ncon < 1 || nmeas < 1 || ncon >= p.ninputs() || nmeas >= p.noutputs()) {
    throw std::invalid_argument(
        "hinfsyn: need 1 <= ncon < inputs and 1 <= nmeas < outputs; got ncon = " +
        std::to_string(ncon) + ", nmeas = " + std::to_string(nmeas) + " for " +
        std::to_string(p.ninputs()) + " inputs and " + std::to_string(p.noutputs()) + " outputs");
  }
  const int m1 = p.ninputs() - ncon;
  const int np1 = p.noutputs() - nmeas;
  if (ncon > np1 || nmeas > m1) {
    throw std::invalid_argument(
        "hinfsyn: SB10FD needs ncon <= outputs - nmeas and nmeas <= inputs - ncon");
  }
}

constexpr const char* kWeightRemedy =
    " (typically a weight with a pole at s = 0 or in the right half plane: its state is driven "
    "by the error but never measured); remedy: shift that pole by a small epsilon into the left "
    "half plane, e.g. W1 = 1/(s + 1e-3) instead of 1/s";

std::string mode_text(std::complex<double> lambda) {
  const double re = lambda.real() + 0.0;  // no "-0"
  const double im = lambda.imag() + 0.0;
  if (im == 0.0) return format(re);
  return format(re) + (im > 0.0 ? " + " : " - ") + format(std::abs(im)) + "j";
}

// Rank of D12 (columns: the control inputs, rows: the weighted outputs) and of D21 (rows: the
// measurements, columns: the exogenous inputs): SB10FD's assumption A2, checked before the
// call so that the message names the matrix.
HinfInfo check_d_ranks(const StateSpace& p, int ncon, int nmeas) {
  const int nz = p.noutputs() - nmeas;
  const int nw = p.ninputs() - ncon;
  const MatrixXd d12 = p.d().topRightCorner(nz, ncon);
  const MatrixXd d21 = p.d().bottomLeftCorner(nmeas, nw);
  const double eps = std::sqrt(std::numeric_limits<double>::epsilon());
  auto full_rank = [eps](const MatrixXd& m, Eigen::Index rank) {
    const Eigen::VectorXd sv = Eigen::JacobiSVD<MatrixXd>(m).singularValues();
    return sv.size() >= rank && sv(rank - 1) > eps * std::max(1.0, sv(0));
  };
  if (!full_rank(d12, ncon)) return HinfInfo::kD12RankDeficient;
  if (!full_rank(d21, nmeas)) return HinfInfo::kD21RankDeficient;
  return HinfInfo::kOk;
}

// P with its first nz outputs scaled by s.
StateSpace scale_outputs(const StateSpace& p, int nz, double s) {
  MatrixXd c = p.c();
  MatrixXd d = p.d();
  c.topRows(nz) *= s;
  d.topRows(nz) *= s;
  return {p.a(), p.b(), c, d};
}

}  // namespace

std::string_view to_string(HinfInfo info) { return core::name_of(kHinfInfoNames, info); }

bool is_assumption_failure(HinfInfo info) {
  return info == HinfInfo::kP12JwAxisZero || info == HinfInfo::kP21JwAxisZero ||
         info == HinfInfo::kD12RankDeficient || info == HinfInfo::kD21RankDeficient ||
         info == HinfInfo::kSvdFailed;
}

std::string explain(HinfInfo info) {
  switch (info) {
    case HinfInfo::kP12JwAxisZero:
      return "assumption A3 fails: [A - jwI, B2; C1, D12] loses column rank at some frequency, "
             "typically a pole of the plant or of a weight on the imaginary axis (an integrator "
             "in G or W1 = 1/s); remedy: shift that pole by a small epsilon into the left half "
             "plane, e.g. W1 = 1/(s + 1e-3) instead of 1/s";
    case HinfInfo::kP21JwAxisZero:
      return "assumption A4 fails: [A - jwI, B1; C2, D21] loses row rank at some frequency, "
             "typically an imaginary-axis pole of the plant or of W1; remedy: shift that pole "
             "by a small epsilon into the left half plane";
    case HinfInfo::kD12RankDeficient:
      return "assumption A2 fails: D12 is not of full column rank (the control input does not "
             "reach the weighted outputs directly); remedy: give W2 (the weight on K S) a "
             "nonzero constant part, or make W3 bi-proper";
    case HinfInfo::kD21RankDeficient:
      return "assumption A2 fails: D21 is not of full row rank (the measurement has no direct "
             "feedthrough from the exogenous input)";
    case HinfInfo::kSvdFailed:
      return "the SVD in SB10FD's normalization did not converge (numerically ill-posed plant)";
    case HinfInfo::kNotAdmissible:
    case HinfInfo::kXRiccatiFailed:
    case HinfInfo::kYRiccatiFailed:
      return "no controller achieves this gamma; increase gamma";
    case HinfInfo::kSingularD:
      return "the controller formulas are singular at this gamma; try a slightly different gamma";
    case HinfInfo::kClosedLoopUnstable:
      return "the controller SB10FD returned does not stabilize the loop at this gamma; increase "
             "gamma";
    case HinfInfo::kNormAboveGamma:
      return "the controller SB10FD returned misses the bound ||F_l(P,K)||inf <= gamma (the "
             "formulas are ill-conditioned this close to the optimum); increase gamma";
    case HinfInfo::kOk:
      return "ok";
  }
  return "unknown";
}

std::string_view to_string(HinfStatus status) { return core::name_of(kHinfStatusNames, status); }

AugmentedPlant augw(const lti::TransferFunction& g, const MixsynWeights& weights) {
  if (!weights.w1 && !weights.w2 && !weights.w3) {
    throw std::invalid_argument("augw: at least one of W1, W2, W3 must be given");
  }
  if (!g.is_proper()) {
    throw std::invalid_argument("augw: plant G = " + g.to_string() + " is improper");
  }
  if (weights.w3 && weights.w3->relative_degree() + g.relative_degree() < 0) {
    throw std::invalid_argument("augw: W3*G is improper for W3 = " + weights.w3->to_string());
  }
  const StateSpace sg = lti::ss(g);
  const StateSpace s1 = weights.w1 ? realize(*weights.w1, "W1") : StateSpace();
  const StateSpace s2 = weights.w2 ? realize(*weights.w2, "W2") : StateSpace();
  const StateSpace s3 = weights.w3 ? realize(*weights.w3, "W3") : StateSpace();
  const int ng = sg.nstates();
  const int n1 = weights.w1 ? s1.nstates() : 0;
  const int n2 = weights.w2 ? s2.nstates() : 0;
  const int n3 = weights.w3 ? s3.nstates() : 0;
  const int n = ng + n1 + n2 + n3;
  const int o1 = ng;
  const int o2 = o1 + n1;
  const int o3 = o2 + n2;
  AugmentedPlant out;
  out.nz = (weights.w1 ? 1 : 0) + (weights.w2 ? 1 : 0) + (weights.w3 ? 1 : 0);
  const int rows = out.nz + 1;
  MatrixXd a = MatrixXd::Zero(n, n);
  MatrixXd b = MatrixXd::Zero(n, 2);
  MatrixXd c = MatrixXd::Zero(rows, n);
  MatrixXd d = MatrixXd::Zero(rows, 2);
  const MatrixXd& cg = sg.c();
  const double dg = sg.d()(0, 0);
  a.block(0, 0, ng, ng) = sg.a();
  b.block(0, 1, ng, 1) = sg.b();
  int row = 0;
  if (weights.w1) {  // z1 = W1 (w − G u)
    a.block(o1, o1, n1, n1) = s1.a();
    a.block(o1, 0, n1, ng) = -s1.b() * cg;
    b.block(o1, 0, n1, 1) = s1.b();
    b.block(o1, 1, n1, 1) = -s1.b() * dg;
    const double d1 = s1.d()(0, 0);
    c.block(row, 0, 1, ng) = -d1 * cg;
    c.block(row, o1, 1, n1) = s1.c();
    d(row, 0) = d1;
    d(row, 1) = -d1 * dg;
    out.z_names.emplace_back("W1S");
    ++row;
  }
  if (weights.w2) {  // z2 = W2 u
    a.block(o2, o2, n2, n2) = s2.a();
    b.block(o2, 1, n2, 1) = s2.b();
    c.block(row, o2, 1, n2) = s2.c();
    d(row, 1) = s2.d()(0, 0);
    out.z_names.emplace_back("W2KS");
    ++row;
  }
  if (weights.w3) {  // z3 = W3 G u
    a.block(o3, o3, n3, n3) = s3.a();
    a.block(o3, 0, n3, ng) = s3.b() * cg;
    b.block(o3, 1, n3, 1) = s3.b() * dg;
    const double d3 = s3.d()(0, 0);
    c.block(row, 0, 1, ng) = d3 * cg;
    c.block(row, o3, 1, n3) = s3.c();
    d(row, 1) = d3 * dg;
    out.z_names.emplace_back("W3T");
    ++row;
  }
  // y = w − G u
  c.block(row, 0, 1, ng) = -cg;
  d(row, 0) = 1.0;
  d(row, 1) = -dg;
  out.p = StateSpace(a, b, c, d);
  return out;
}

std::string check_stabilizable_detectable(const StateSpace& p, int ncon, int nmeas) {
  const int n = p.nstates();
  const MatrixXd b2 = p.b().rightCols(ncon);
  const MatrixXd c2 = p.c().bottomRows(nmeas);
  for (const std::complex<double>& lambda : lti::slicot::eigenvalues(p.a())) {
    if (lambda.real() < 0.0) continue;
    const Eigen::MatrixXcd shifted =
        p.a().cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n);
    Eigen::MatrixXcd ctrb(n, n + ncon);
    ctrb << shifted, b2.cast<std::complex<double>>();
    Eigen::MatrixXcd obsv(n + nmeas, n);
    obsv << shifted, c2.cast<std::complex<double>>();
    const double scale = std::max(1.0, p.a().norm());
    if (Eigen::JacobiSVD<Eigen::MatrixXcd>(ctrb).singularValues().minCoeff() < 1e-10 * scale) {
      return "(A, B2) is not stabilizable: the mode at s = " + mode_text(lambda) +
             " is not reachable from the control input" + kWeightRemedy;
    }
    if (Eigen::JacobiSVD<Eigen::MatrixXcd>(obsv).singularValues().minCoeff() < 1e-10 * scale) {
      return "(C2, A) is not detectable: the mode at s = " + mode_text(lambda) +
             " is not seen by the measurement" + kWeightRemedy;
    }
  }
  return {};
}

GammaTrial hinf_at_gamma(const StateSpace& p, int ncon, int nmeas, double gamma, bool check_norm) {
  check_sizes(p, ncon, nmeas);
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    throw std::invalid_argument("hinf_at_gamma: gamma must be finite and > 0, got " +
                                format(gamma));
  }
  const int n = p.nstates();
  const int m = p.ninputs();
  const int np = p.noutputs();
  GammaTrial trial;
  trial.gamma = gamma;
  trial.info = check_d_ranks(p, ncon, nmeas);
  if (trial.info != HinfInfo::kOk) return trial;
  MatrixXd a = p.a();
  MatrixXd b = p.b();
  MatrixXd c = p.c();
  MatrixXd d = p.d();
  const int ld_n = std::max(1, n);
  const int ld_np = std::max(1, np);
  const int ld_con = std::max(1, ncon);
  MatrixXd ak = MatrixXd::Zero(ld_n, std::max(1, n));
  MatrixXd bk = MatrixXd::Zero(ld_n, nmeas);
  MatrixXd ck = MatrixXd::Zero(ld_con, std::max(1, n));
  MatrixXd dk = MatrixXd::Zero(ld_con, nmeas);
  std::vector<double> rcond(4, 0.0);
  const double tol = 0.0;  // SB10FD's default sqrt(eps)
  const int liwork = std::max(2 * std::max({n, m - ncon, np - nmeas, ncon}), n * n);
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, liwork)));
  const int ldwork = sb10fd_ldwork(n, m, np, ncon, nmeas);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<lti::slicot::FortranLogical> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  int info = 0;
  if (a.size() == 0) a.resize(1, 1);
  lti::slicot::sb10fd_(&n, &m, &np, &ncon, &nmeas, &gamma, a.data(), &ld_n, b.data(), &ld_n,
                       c.data(), &ld_np, d.data(), &ld_np, ak.data(), &ld_n, bk.data(), &ld_n,
                       ck.data(), &ld_con, dk.data(), &ld_con, rcond.data(), &tol, iwork.data(),
                       dwork.data(), &ldwork, bwork.data(), &info);
  trial.info = info_from_sb10fd(info);
  if (info != 0) return trial;
  trial.rcond = rcond;
  trial.controller = StateSpace(ak.topLeftCorner(n, n), bk.topRows(n), ck.leftCols(n), dk);
  const StateSpace closed = lti::lft(p, trial.controller, ncon, nmeas);
  if (spectral_abscissa(closed.a()) >= 0.0) {
    trial.info = HinfInfo::kClosedLoopUnstable;
    trial.controller = StateSpace();
    return trial;
  }
  // SB10FD can return a stabilizing controller that misses the bound (near γ_opt the formulas
  // are ill-conditioned): a γ counts as feasible only when the achieved norm is within it.
  // (The closed loop is known stable here: the test's own stability check is skipped.)
  if (check_norm && !lti::hinf_norm_below_stable(closed, gamma * (1.0 + kNormSlack))) {
    trial.info = HinfInfo::kNormAboveGamma;
    trial.controller = StateSpace();
    return trial;
  }
  trial.feasible = true;
  return trial;
}

HinfCertificate certify(const StateSpace& p, const StateSpace& k, int ncon, int nmeas, int nz) {
  HinfCertificate cert;
  const StateSpace closed = lti::lft(p, k, ncon, nmeas);
  cert.spectral_abscissa = spectral_abscissa(closed.a());
  cert.closed_loop_stable = cert.spectral_abscissa < 0.0;
  const lti::HinfNorm total = lti::hinf_norm(closed);
  cert.closed_loop_norm = total.value;
  for (int i = 0; i < nz && i < closed.noutputs(); ++i) {
    const StateSpace row(closed.a(), closed.b(), closed.c().row(i), closed.d().row(i));
    cert.channel_norms.push_back(lti::hinf_norm(row).value);
  }
  return cert;
}

HinfResult hinfsyn(const StateSpace& p, int ncon, int nmeas, const HinfOptions& options) {
  check_sizes(p, ncon, nmeas);
  if (!(options.tol > 0.0) || !(options.gamma_min >= 0.0) ||
      !(options.gamma_max > options.gamma_min) || options.max_iterations < 1) {
    throw std::invalid_argument(
        "hinfsyn: need tol > 0, 0 <= gamma_min < gamma_max, max_iterations >= 1; got tol = " +
        format(options.tol) + ", gamma range [" + format(options.gamma_min) + ", " +
        format(options.gamma_max) + "]");
  }
  const auto start = std::chrono::steady_clock::now();
  HinfResult result;
  const std::string structural = check_stabilizable_detectable(p, ncon, nmeas);
  if (!structural.empty()) {
    result.status = HinfStatus::kAssumptionFailed;
    result.message = "assumption A1 fails: " + structural;
    result.elapsed_s = elapsed_since(start);
    return result;
  }
  StateSpace best;
  bool check_every_norm = false;  // the fallback: the bounded-real test on every trial
  auto attempt = [&](double gamma) {
    GammaTrial trial = hinf_at_gamma(p, ncon, nmeas, gamma, check_every_norm);
    if (trial.feasible) best = trial.controller;
    trial.controller = StateSpace();
    result.iterations.push_back(trial);
    return result.iterations.back();
  };
  double hi = options.gamma_max;
  double lo = options.gamma_min;
  // The doubling for a feasible upper end, then the bisection; false when no γ is feasible.
  auto search = [&] {
    hi = options.gamma_max;
    lo = options.gamma_min;
    best = StateSpace();
    bool found = false;
    if (std::isfinite(hi)) {
      found = attempt(hi).feasible;
    } else {
      hi = std::max(1.0, 2.0 * options.gamma_min);
      for (int k = 0; k < kMaxDoublings && !found; ++k, hi *= 2.0) {
        const GammaTrial& t = attempt(hi);
        found = t.feasible;
        if (is_assumption_failure(t.info)) break;
        if (found) break;
        lo = hi;  // infeasible: γ_opt lies above
      }
    }
    if (!found) return false;
    while (hi - lo > options.tol * hi &&
           static_cast<int>(result.iterations.size()) < options.max_iterations) {
      const double mid = 0.5 * (lo + hi);
      if (attempt(mid).feasible) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return true;
  };
  bool found = search();
  if (found && !lti::hinf_norm_below(lti::lft(p, best, ncon, nmeas), hi * (1.0 + kNormSlack))) {
    // SB10FD's controller misses its bound near γ_opt: search again with the bounded-real
    // test on every trial (the trace keeps both passes).
    check_every_norm = true;
    found = search();
  }
  if (!found) {
    const GammaTrial& last = result.iterations.back();
    result.status =
        is_assumption_failure(last.info) ? HinfStatus::kAssumptionFailed : HinfStatus::kNoSolution;
    result.message = is_assumption_failure(last.info)
                         ? explain(last.info)
                         : "no stabilizing controller with ||F_l(P,K)||inf < gamma up to gamma = " +
                               format(last.gamma) +
                               " (last SB10FD verdict: " + std::string(to_string(last.info)) + ")";
    result.elapsed_s = elapsed_since(start);
    return result;
  }
  result.gamma = hi;
  result.controller = best;
  result.elapsed_s = elapsed_since(start);
  const auto certify_start = std::chrono::steady_clock::now();
  result.certificate = certify(p, best, ncon, nmeas, p.noutputs() - nmeas);
  result.certify_elapsed_s = elapsed_since(certify_start);
  return result;
}

HinfResult mixsyn(const lti::TransferFunction& g, const MixsynWeights& weights,
                  const HinfOptions& options) {
  const AugmentedPlant aug = augw(g, weights);
  return hinfsyn(aug.p, 1, 1, options);
}

HinfoptResult hinfopt(const lti::TransferFunction& g, const MixsynWeights& weights,
                      const HinfoptOptions& options) {
  if (!(options.tol > 0.0) || !(options.vartheta_min >= 0.0) ||
      !(options.vartheta_max > options.vartheta_min) || options.max_iterations < 1) {
    throw std::invalid_argument(
        "hinfopt: need tol > 0 and 0 <= min < max; got tol = " + format(options.tol) + ", range [" +
        format(options.vartheta_min) + ", " + format(options.vartheta_max) + "]");
  }
  const auto start = std::chrono::steady_clock::now();
  const AugmentedPlant aug = augw(g, weights);
  HinfoptResult result;
  const std::string structural = check_stabilizable_detectable(aug.p, 1, 1);
  if (!structural.empty()) {
    result.status = HinfStatus::kAssumptionFailed;
    result.message = "assumption A1 fails: " + structural;
    result.elapsed_s = elapsed_since(start);
    return result;
  }
  double lo = options.vartheta_min;
  double hi = options.vartheta_max;
  double v = hi;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const GammaTrial trial = hinf_at_gamma(scale_outputs(aug.p, aug.nz, v), 1, 1, 1.0);
    result.iterations.push_back({it, v, trial.feasible, trial.info});
    if (is_assumption_failure(trial.info)) {
      result.status = HinfStatus::kAssumptionFailed;
      result.message = explain(trial.info);
      result.elapsed_s = elapsed_since(start);
      return result;
    }
    if (trial.feasible) {
      result.best_iteration = it;
      result.vartheta = v;
      result.controller = trial.controller;
      lo = v;
      if (it == 1) break;  // the largest ϑ allowed is feasible
    } else {
      hi = v;
    }
    if (lo > 0.0 && hi - lo < options.tol * lo) break;
    if (lo == 0.0 && hi < 1e-12 * options.vartheta_max) break;
    v = 0.5 * (lo + hi);
  }
  if (result.best_iteration == 0) {
    result.status = HinfStatus::kNoSolution;
    result.message = "no scaling vartheta in (" + format(options.vartheta_min) + ", " +
                     format(options.vartheta_max) +
                     "] gives ||vartheta M||inf <= 1 with a stabilizing controller";
    result.elapsed_s = elapsed_since(start);
    return result;
  }
  result.elapsed_s = elapsed_since(start);
  const auto certify_start = std::chrono::steady_clock::now();
  result.certificate = certify(aug.p, result.controller, 1, 1, aug.nz);
  result.certify_elapsed_s = elapsed_since(certify_start);
  return result;
}

}  // namespace hevctl::robust
