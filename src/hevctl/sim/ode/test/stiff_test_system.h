// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// A 5-state stiff linear test system shared by the sim tests and bench/sim_bench.cc: the
// throttle (eqs 5–6 with T_a = 0 and the spring linearized as 2 K_sp θ, eq 14) driving the
// vehicle (eqs 18–19) linearized at θ* = 0.25 rad, V* = 20 m/s, with Table 1's nominal
// values. States x = (i_a [A], θ [rad], dθ/dt [rad/s], F_e [N], V [m/s]), input e_a [V]:
//   di_a/dt  = (−R_a i_a − K_b N ω + e_a) / L_a
//   dθ/dt    = ω
//   dω/dt    = (N K_t i_a − B ω − 2 K_sp θ) / J,          J = N² J_m + J_g, B = N² B_m + B_t
//   dF_e/dt  = (k_θ θ − F_e) / τ_e,                       k_θ = γ / (2 √θ*)
//   dV/dt    = (F_e − c_V V) / m,                         c_V = 2 α V* + b_w / r_tire
// Eigenvalues ≈ −661, −27.2, −1.41 (the cubic of eq 17), −2 (1/τ_e) and −0.0197: stiffness
// ratio ≈ 3·10⁴, the electrical pole near −660 rad/s as in the plant.

#include <array>
#include <cmath>
#include <numbers>

namespace hevctl::sim::testing {

struct StiffTestSystem {
  static constexpr int kStates = 5;
  std::array<std::array<double, kStates>, kStates> a{};
  std::array<double, kStates> b{};

  StiffTestSystem() {
    const double r_a = 2.0, l_a = 0.003, k_b = 0.11, n = 4.0, k_t = 0.1, k_sp = 0.4;
    const double j = n * n * 0.001 + 0.005, bb = n * n * 0.03 + 0.002;
    const double gamma = 12500.0, theta_star = 0.25, tau_e = 0.5, m = 1000.0;
    const double c_v = 2.0 * 0.48 * 20.0 + 0.035 / 0.07;
    const double k_theta = gamma / (2.0 * 0.5);  // γ / (2 √θ*), √0.25 = 0.5
    (void)theta_star;
    a[0] = {-r_a / l_a, 0.0, -k_b * n / l_a, 0.0, 0.0};
    a[1] = {0.0, 0.0, 1.0, 0.0, 0.0};
    a[2] = {n * k_t / j, -2.0 * k_sp / j, -bb / j, 0.0, 0.0};
    a[3] = {0.0, k_theta / tau_e, 0.0, -1.0 / tau_e, 0.0};
    a[4] = {0.0, 0.0, 0.0, 1.0 / m, -c_v / m};
    b = {1.0 / l_a, 0.0, 0.0, 0.0, 0.0};
  }

  /// dx/dt = A x + B u.
  void rhs(double u, const double* x, double* dxdt) const {
    for (int i = 0; i < kStates; ++i) {
      double s = b[i] * u;
      for (int k = 0; k < kStates; ++k) s += a[i][k] * x[k];
      dxdt[i] = s;
    }
  }
  /// Column-major Jacobian A.
  void jacobian(double* jac) const {
    for (int i = 0; i < kStates; ++i) {
      for (int k = 0; k < kStates; ++k) jac[i + k * kStates] = a[i][k];
    }
  }
};

/// The held input of the sampled tests and benchmarks at sample time t_k: a 1-V offset
/// with a 0.7-Hz sine and a 0.5-V square wave of period 1.3 s, so that it moves at every
/// sample and jumps now and then.
inline double sampled_test_input(double t_k) {
  const double square = (static_cast<long>(t_k / 0.65) % 2 == 0) ? 0.5 : -0.5;
  return 1.0 + 0.5 * std::sin(2.0 * std::numbers::pi * 0.7 * t_k) + square;
}

}  // namespace hevctl::sim::testing
