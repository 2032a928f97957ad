// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/exponential_step.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "hevctl/sim/closed_loop.h"

namespace hevctl::sim::detail {

namespace {

using plant::HevModel;

// e^{Z}, φ1(Z), φ2(Z), φ3(Z) of a block Z (n×n) from the exponential of Van Loan's block matrix
// [[Z, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]: its first block row.
template <int n>
void phi_functions(const Eigen::Matrix<double, n, n>& z,
                   std::array<Eigen::Matrix<double, n, n>, 4>& phi) {
  constexpr Eigen::Index kN = n;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(4 * kN, 4 * kN);
  m.block(0, 0, kN, kN) = z;
  for (Eigen::Index k = 0; k < 3; ++k) m.block(k * kN, (k + 1) * kN, kN, kN).setIdentity();
  const Eigen::MatrixXd em = m.exp();
  for (Eigen::Index k = 0; k < 4; ++k) {
    phi[static_cast<std::size_t>(k)] = em.block(0, k * kN, kN, kN);
  }
}

// The same by their series φ_k(Z) = Σ_j Z^j / (j + k)!, for a Z of small norm (the vehicle's
// block, ‖hA‖ ~ h/τ_e): entrywise accurate, where the block matrix's exponential is accurate
// only relative to its norm (1) and the vehicle's F_e/m entry is ~1e-6 of it.
void phi_series(const Eigen::Matrix2d& z, std::array<Eigen::Matrix2d, 4>& phi) {
  for (int k = 0; k < 4; ++k) {
    double fact = 1.0;  // (j + k)!
    for (int i = 2; i <= k; ++i) fact *= i;
    Eigen::Matrix2d power = Eigen::Matrix2d::Identity();
    Eigen::Matrix2d sum = power / fact;
    for (int j = 1; j < 30; ++j) {
      power = power * z;
      fact *= j + k;
      sum += power / fact;
    }
    phi[static_cast<std::size_t>(k)] = sum;
  }
}

}  // namespace

ExponentialPlantStep::ExponentialPlantStep(const plant::HevModel& model, double h,
                                           double stiction_time)
    : stiction_time_(stiction_time), model_(&model) {
  const plant::Parameters& p = model.parameters();
  const plant::LumpedMechanics jb = model.throttle().lumped();
  a0_.setZero();
  a0_(HevModel::kCurrent, HevModel::kCurrent) = -p.R_a / p.L_a;
  a0_(HevModel::kCurrent, HevModel::kRate) = -p.K_b * p.N / p.L_a;
  a0_(HevModel::kAngle, HevModel::kRate) = 1.0;
  a0_(HevModel::kRate, HevModel::kCurrent) = p.N * p.K_t / jb.J;
  a0_(HevModel::kRate, HevModel::kAngle) = -p.K_sp / jb.J;
  a0_(HevModel::kRate, HevModel::kRate) = -jb.B / jb.J;
  a0_(HevModel::kSpeed, HevModel::kSpeed) = -(p.b_w / p.r_tire) / p.m;
  a0_(HevModel::kSpeed, HevModel::kForce) = 1.0 / p.m;
  a0_(HevModel::kForce, HevModel::kForce) = -1.0 / p.tau_e;
  a_omega_ = {a0_(HevModel::kRate, HevModel::kCurrent), a0_(HevModel::kRate, HevModel::kAngle),
              a0_(HevModel::kRate, HevModel::kRate)};
  a_speed_ = {a0_(HevModel::kSpeed, HevModel::kSpeed), a0_(HevModel::kSpeed, HevModel::kForce)};
  a_force_ = a0_(HevModel::kForce, HevModel::kForce);
  const double k = model.throttle().options().stop_stiffness;
  const double c = model.throttle().stop_damping();
  for (int mode = 0; mode < 3; ++mode) {
    Mat a = a0_;
    ThrottleBlock& t = throttle_[static_cast<std::size_t>(mode)];
    if (mode != 0) {
      // Closed: k (0 − θ) − c ω; open: −(k (θ − π/2) + c ω).
      a(HevModel::kRate, HevModel::kAngle) -= k / jb.J;
      a(HevModel::kRate, HevModel::kRate) -= c / jb.J;
      if (mode == 2) t.c = k * plant::ThrottleModel::kOpenAngle / jb.J;
    }
    // A is block diagonal: the throttle's 3×3 and the vehicle's 2×2 blocks separately.
    std::array<Eigen::Matrix3d, 4> pt;
    phi_functions<3>(h * a.block<3, 3>(0, 0), pt);
    const Eigen::Matrix3d g3 = h * (pt[3] + 0.5 * pt[2]);
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      for (int j = 0; j < 3; ++j) t.phi0[ui][static_cast<std::size_t>(j)] = pt[0](i, j);
      t.g1_input[ui] = h * pt[1](i, HevModel::kCurrent) / p.L_a;
      t.g1[ui] = h * pt[1](i, HevModel::kRate);
      t.g2[ui] = h * pt[2](i, HevModel::kRate);
      t.g3[ui] = g3(i, HevModel::kRate);
    }
  }
  std::array<Eigen::Matrix2d, 4> pv;
  phi_series(h * a0_.block<2, 2>(HevModel::kSpeed, HevModel::kSpeed), pv);
  const Eigen::Matrix2d g3 = h * (pv[3] + 0.5 * pv[2]);
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    for (int j = 0; j < 2; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      v_phi0_[ui][uj] = pv[0](i, j);
      v_g1_[ui][uj] = h * pv[1](i, j);
      v_g2_[ui][uj] = h * pv[2](i, j);
      v_g3_[ui][uj] = g3(i, j);
    }
  }
  h_ = h;
  sqrt_gain_ = p.gamma / p.tau_e;
  constexpr double kNode = 0.77459666924148337704;  // √(3/5)
  const std::array<double, 3> nodes = {0.5 - 0.5 * kNode, 0.5, 0.5 + 0.5 * kNode};
  const std::array<double, 3> weights = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  const Eigen::Matrix2d av = a0_.block<2, 2>(HevModel::kSpeed, HevModel::kSpeed);
  for (std::size_t q = 0; q < 3; ++q) {
    std::array<Eigen::Matrix2d, 4> e;
    phi_series(h * (1.0 - nodes[q]) * av, e);
    for (int i = 0; i < 2; ++i)
      v_node_[q][static_cast<std::size_t>(i)] = h * weights[q] * e[0](i, 1);
  }
  for (int i = 0; i < 2; ++i) v_trap_[static_cast<std::size_t>(i)] = 0.5 * h * pv[0](i, 1);
}

ExponentialPlantStep::Sample ExponentialPlantStep::evaluate(const double* x,
                                                            const plant::GradeTrig& grade) const {
  double d3[plant::ThrottleModel::kStateSize];
  double d2[plant::VehicleModel::kStateSize];
  model_->throttle().derivatives(x, 0.0, plant::StopContact::kNone, d3);
  model_->vehicle().derivatives(x + HevModel::kSpeed, x[HevModel::kAngle], grade, d2);
  Sample s;
  std::copy(x, x + kN, s.x.begin());
  // N = f − A_0 x on the rows where A_0 has entries besides the exact ones.
  s.n_omega =
      d3[HevModel::kRate] - (a_omega_[0] * x[HevModel::kCurrent] +
                             a_omega_[1] * x[HevModel::kAngle] + a_omega_[2] * x[HevModel::kRate]);
  s.speed_rate = d2[plant::VehicleModel::kSpeed];
  s.clamp_argument = s.speed_rate + x[HevModel::kSpeed] / stiction_time_;
  s.n_speed =
      s.speed_rate - (a_speed_[0] * x[HevModel::kSpeed] + a_speed_[1] * x[HevModel::kForce]);
  s.n_force = d2[plant::VehicleModel::kForce] - a_force_ * x[HevModel::kForce] -
              sqrt_gain_ * std::sqrt(std::max(x[HevModel::kAngle], 0.0));
  return s;
}

bool ExponentialPlantStep::step(const Sample& s0, const Sample& s1, const Sample& s2, int mode,
                                double e_a, double held_brake, double rtol, double atol,
                                double* x_new) const {
  const ThrottleBlock& t = throttle_[static_cast<std::size_t>(mode)];
  const double* x = s0.x.data();
  // The throttle: N enters through ω.
  const double w0 = s0.n_omega + t.c;
  const double w1 = s0.n_omega - s1.n_omega;
  const double w2 = (s0.n_omega - s1.n_omega) - (s1.n_omega - s2.n_omega);
  // |est_i| <= atol + rtol |x_i| for every i, without divisions; a NaN fails it.
  bool within = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const double est = t.g3[i] * w2;
    x_new[i] = t.phi0[i][0] * x[0] + t.phi0[i][1] * x[1] + t.phi0[i][2] * x[2] +
               t.g1_input[i] * e_a + t.g1[i] * w0 + t.g2[i] * w1 + est;
    within = within && std::abs(est) <= atol + rtol * std::abs(x[i]);
  }
  // The vehicle: N in both rows, the brake in the speed's (held over the sample).
  const std::array<double, 3> nv = {s0.n_speed - brake(s0, held_brake),
                                    s1.n_speed - brake(s1, held_brake),
                                    s2.n_speed - brake(s2, held_brake)};
  const std::array<double, 2> v0 = {nv[0], s0.n_force};
  const std::array<double, 2> v1 = {nv[0] - nv[1], s0.n_force - s1.n_force};
  const std::array<double, 2> v2 = {(nv[0] - nv[1]) - (nv[1] - nv[2]),
                                    (s0.n_force - s1.n_force) - (s1.n_force - s2.n_force)};
  // γ√θ⁺/τ_e on θ's cubic Hermite interpolant over the sample.
  const double th0 = x[HevModel::kAngle];
  const double th1 = x_new[HevModel::kAngle];
  const double d0 = h_ * x[HevModel::kRate];
  const double d1 = h_ * x_new[HevModel::kRate];
  const double c2 = 3.0 * (th1 - th0) - 2.0 * d0 - d1;
  const double c3 = 2.0 * (th0 - th1) + d0 + d1;
  const auto g = [&](double u) {
    const double th = ((c3 * u + c2) * u + d0) * u + th0;
    return sqrt_gain_ * std::sqrt(std::max(th, 0.0));
  };
  constexpr double kNode = 0.77459666924148337704;
  const double gq0 = g(0.5 - 0.5 * kNode);
  const double gq1 = g(0.5);
  const double gq2 = g(0.5 + 0.5 * kNode);
  const double g_start = sqrt_gain_ * std::sqrt(std::max(th0, 0.0));
  const double g_end = sqrt_gain_ * std::sqrt(std::max(th1, 0.0));
  for (std::size_t i = 0; i < 2; ++i) {
    const double quad = v_node_[0][i] * gq0 + v_node_[1][i] * gq1 + v_node_[2][i] * gq2;
    const double trap = v_trap_[i] * g_start + (i == 1 ? 0.5 * h_ * g_end : 0.0);
    const double est = v_g3_[i][0] * v2[0] + v_g3_[i][1] * v2[1] + (quad - trap);
    const std::size_t k = HevModel::kSpeed + i;
    x_new[k] = v_phi0_[i][0] * x[HevModel::kSpeed] + v_phi0_[i][1] * x[HevModel::kForce] +
               v_g1_[i][0] * v0[0] + v_g1_[i][1] * v0[1] + v_g2_[i][0] * v1[0] +
               v_g2_[i][1] * v1[1] + (est - (quad - trap)) + quad;
    within = within && std::abs(est) <= atol + rtol * std::abs(x[k]);
  }
  // A non-finite step (its estimate may still pass) is the integrator's to reject.
  // (v − v is 0 for a finite v, NaN otherwise.)
  double zero = 0.0;
  for (int i = 0; i < kN; ++i) zero += x_new[i] - x_new[i];
  return within && zero == 0.0;
}

}  // namespace hevctl::sim::detail
