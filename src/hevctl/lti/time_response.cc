// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/lti/time_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace hevctl::lti {

namespace {

constexpr int kMinPoints = 1000;
constexpr int kMaxPoints = 100000;

// exp([A B; 0 0] h) = [Φ(h) Γ(h); 0 I]: the exact zero-order-hold discretization.
void zoh(const StateSpace& sys, double h, Eigen::MatrixXd& phi, Eigen::MatrixXd& gamma) {
  const int n = sys.nstates();
  const int m = sys.ninputs();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + m, n + m);
  big.topLeftCorner(n, n) = sys.a() * h;
  big.topRightCorner(n, m) = sys.b() * h;
  const Eigen::MatrixXd e = big.exp();
  phi = e.topLeftCorner(n, n);
  gamma = e.topRightCorner(n, m);
}

void check_input(const StateSpace& sys, int input) {
  if (input < 0 || input >= sys.ninputs()) {
    std::ostringstream msg;
    msg << "input index " << input << " out of range: the system has " << sys.ninputs()
        << " input(s)";
    throw std::invalid_argument(msg.str());
  }
}

Eigen::VectorXd uniform_grid(double tfinal, int npoints) {
  return Eigen::VectorXd::LinSpaced(npoints, 0.0, tfinal);
}

}  // namespace

Horizon default_horizon(const StateSpace& sys) {
  const auto poles = sys.poles();
  double slowest_rate = std::numeric_limits<double>::infinity();  // smallest |Re p| of stable poles
  double fastest = 0.0;
  double undamped_period = 0.0;
  double unstable_rate = 0.0;
  for (const auto& p : poles) {
    const double mag = std::abs(p);
    if (mag < 1e-12) continue;  // integrator: sets no time scale
    fastest = std::max(fastest, mag);
    const double re = p.real();
    if (re < -1e-12 * mag) {
      slowest_rate = std::min(slowest_rate, -re);
    } else if (re > 1e-12 * mag) {
      unstable_rate = std::max(unstable_rate, re);
    } else {
      undamped_period = std::max(undamped_period, 2.0 * M_PI / std::abs(p.imag()));
    }
  }
  Horizon h;
  if (unstable_rate > 0.0) {
    h.tfinal = 10.0 / unstable_rate;
  } else {
    h.tfinal = std::isfinite(slowest_rate) ? 7.0 / slowest_rate : 0.0;
    h.tfinal = std::max(h.tfinal, 5.0 * undamped_period);
  }
  if (!(h.tfinal > 0.0)) h.tfinal = 1.0;
  double dt = fastest > 0.0 ? 1.0 / (20.0 * fastest) : h.tfinal / kMinPoints;
  const double n = h.tfinal / dt;
  if (n > kMaxPoints) dt = h.tfinal / kMaxPoints;
  if (n < kMinPoints) dt = h.tfinal / kMinPoints;
  h.dt = dt;
  return h;
}

TimeResponse forced_response(const StateSpace& sys, const Eigen::VectorXd& t,
                             const Eigen::MatrixXd& u, const Eigen::VectorXd& x0,
                             bool return_states) {
  const int n = sys.nstates();
  const int m = sys.ninputs();
  const Eigen::Index nt = t.size();
  if (nt < 1) throw std::invalid_argument("forced_response: empty time vector");
  if (u.rows() != nt || u.cols() != m) {
    std::ostringstream msg;
    msg << "forced_response: u is " << u.rows() << "x" << u.cols() << ", expected " << nt << "x"
        << m << " (samples x inputs)";
    throw std::invalid_argument(msg.str());
  }
  if (x0.size() != 0 && x0.size() != n) {
    std::ostringstream msg;
    msg << "forced_response: x0 has " << x0.size() << " entries, the system has " << n << " states";
    throw std::invalid_argument(msg.str());
  }
  double dt = 0.0;
  if (nt > 1) {
    dt = t(1) - t(0);
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      throw std::invalid_argument("forced_response: time vector must be increasing, t[1]-t[0] = " +
                                  std::to_string(dt));
    }
    const double tol = 1e-9 * std::max(std::abs(t(0)), std::abs(t(nt - 1))) + 1e-12;
    for (Eigen::Index k = 1; k < nt; ++k) {
      if (std::abs((t(k) - t(k - 1)) - dt) > std::max(tol, 1e-6 * dt)) {
        std::ostringstream msg;
        msg << "forced_response: time vector is not uniform: step " << k << " is "
            << t(k) - t(k - 1) << ", the first step is " << dt;
        throw std::invalid_argument(msg.str());
      }
    }
  }
  TimeResponse r;
  r.t = t;
  r.y.resize(nt, sys.noutputs());
  if (return_states) r.x.resize(nt, n);
  Eigen::VectorXd x = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd phi, gamma;
  if (nt > 1) zoh(sys, dt, phi, gamma);
  Eigen::VectorXd next(n);
  for (Eigen::Index k = 0; k < nt; ++k) {
    r.y.row(k).noalias() = (sys.c() * x).transpose();
    r.y.row(k).noalias() += (sys.d() * u.row(k).transpose()).transpose();
    if (return_states) r.x.row(k) = x.transpose();
    if (k + 1 < nt) {
      next.noalias() = phi * x;
      next.noalias() += gamma * u.row(k).transpose();
      x.swap(next);
    }
  }
  return r;
}

namespace {

// The time grid of step_response() and impulse_response(): [0, tfinal] (default_horizon()'s
// when tfinal <= 0) in npoints points (when npoints <= 1, the horizon's step, the count clamped
// to [kMinPoints, kMaxPoints]).
Eigen::VectorXd response_grid(const StateSpace& sys, double tfinal, int npoints) {
  Horizon h = default_horizon(sys);
  if (tfinal > 0.0) h.tfinal = tfinal;
  if (npoints <= 1) {
    const double n = std::ceil(h.tfinal / h.dt) + 1.0;
    npoints = static_cast<int>(
        std::clamp(n, static_cast<double>(kMinPoints), static_cast<double>(kMaxPoints)));
  }
  return uniform_grid(h.tfinal, npoints);
}

}  // namespace

TimeResponse step_response(const StateSpace& sys, double tfinal, int input, int npoints) {
  check_input(sys, input);
  const Eigen::VectorXd t = response_grid(sys, tfinal, npoints);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(t.size(), sys.ninputs());
  u.col(input).setOnes();
  return forced_response(sys, t, u);
}

TimeResponse impulse_response(const StateSpace& sys, double tfinal, int input, int npoints) {
  check_input(sys, input);
  const Eigen::VectorXd t = response_grid(sys, tfinal, npoints);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(t.size(), sys.ninputs());
  const Eigen::VectorXd x0 = sys.b().col(input);
  return forced_response(
      StateSpace(sys.a(), sys.b(), sys.c(), Eigen::MatrixXd::Zero(sys.noutputs(), sys.ninputs())),
      t, u, x0);
}

double step_value(const StateSpace& sys, double t) {
  if (sys.ninputs() != 1 || sys.noutputs() != 1) {
    throw std::invalid_argument("step_value: needs a SISO system, got " +
                                std::to_string(sys.noutputs()) + "x" +
                                std::to_string(sys.ninputs()));
  }
  if (t < 0.0) return 0.0;
  if (sys.nstates() == 0) return sys.d()(0, 0);
  Eigen::MatrixXd phi, gamma;
  zoh(sys, t, phi, gamma);
  return (sys.c() * gamma)(0, 0) + sys.d()(0, 0);
}

TimeResponse step_response_graded(const StateSpace& sys, double tfinal) {
  if (sys.ninputs() != 1 || sys.noutputs() != 1) {
    throw std::invalid_argument("step_response_graded: needs a SISO system, got " +
                                std::to_string(sys.noutputs()) + "x" +
                                std::to_string(sys.ninputs()));
  }
  if (!(tfinal > 0.0) || !std::isfinite(tfinal)) {
    throw std::invalid_argument("step_response_graded: tfinal must be finite and > 0, got " +
                                std::to_string(tfinal));
  }
  const int n = sys.nstates();
  const double coarse = tfinal / kMinPoints;
  // Segments [edge_j, edge_{j+1}] on which the set of live modes is constant: the edges are
  // the times 12/|Re p| inside the horizon. Each segment's step resolves its fastest live pole.
  struct Mode {
    double until;
    double magnitude;
  };
  std::vector<Mode> modes;
  for (const std::complex<double>& p : sys.poles()) {
    const double mag = std::abs(p);
    if (mag < 1e-12) continue;
    const double rate = -p.real();
    modes.push_back({rate > 0.0 ? std::min(tfinal, 12.0 / rate) : tfinal, mag});
  }
  std::vector<double> edges = {0.0, tfinal};
  for (const Mode& m : modes) edges.push_back(m.until);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  struct Segment {
    double begin, end, dt;
    long steps;
  };
  std::vector<Segment> segments;
  long total = 1;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
    const double begin = edges[j];
    const double end = edges[j + 1];
    if (!(end > begin)) continue;
    double fastest = 0.0;
    for (const Mode& m : modes) {
      if (m.until > begin) fastest = std::max(fastest, m.magnitude);
    }
    const double dt = fastest > 0.0 ? std::min(coarse, 1.0 / (20.0 * fastest)) : coarse;
    const long steps = std::max(1L, static_cast<long>(std::ceil((end - begin) / dt)));
    segments.push_back({begin, end, (end - begin) / static_cast<double>(steps), steps});
    total += steps;
  }
  if (total > kMaxPoints) {  // very stiff and very slow at once: coarsen uniformly
    const double f = static_cast<double>(total) / kMaxPoints;
    total = 1;
    for (Segment& g : segments) {
      g.steps = std::max(1L, static_cast<long>(std::floor(static_cast<double>(g.steps) / f)));
      g.dt = (g.end - g.begin) / static_cast<double>(g.steps);
      total += g.steps;
    }
  }
  TimeResponse r;
  r.t.resize(total);
  r.y.resize(total, 1);
  const double d = sys.d()(0, 0);
  r.t(0) = 0.0;
  r.y(0, 0) = d;  // from rest: y(0) = D
  if (n == 0) {
    for (long k = 1; k < total; ++k) r.y(k, 0) = d;
    long k = 1;
    for (const Segment& g : segments) {
      for (long i = 1; i <= g.steps; ++i) r.t(k++) = g.begin + static_cast<double>(i) * g.dt;
    }
    return r;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd next(n);
  const Eigen::RowVectorXd c = sys.c();
  Eigen::MatrixXd phi, gamma;
  long k = 1;
  for (const Segment& g : segments) {
    zoh(sys, g.dt, phi, gamma);
    for (long i = 1; i <= g.steps; ++i, ++k) {
      next.noalias() = phi * x;
      next += gamma.col(0);
      x.swap(next);
      r.t(k) = i == g.steps ? g.end : g.begin + static_cast<double>(i) * g.dt;
      r.y(k, 0) = c.dot(x) + d;
    }
  }
  return r;
}

}  // namespace hevctl::lti
