// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// An exponential Adams step of the plant over one sample of the sampled loop (internal to
// hevctl::sim; ClosedLoopOptions::exponential_plant selects it).
//
// The plant is split as dx/dt = A_m x + b e_a + c_m + N(x): A_m the linear part (the throttle's
// armature, gear, spring and damping, eqs 5–7; the engine lag and the vehicle's F_e/m and
// wheel damping, eqs 18–19, 25; and in a stop's contact mode m its Kelvin–Voigt torque), b the
// held voltage's entry, c_m the open stop's constant, and N(x) = f(x) − A_0 x everything else
// (the spring's pre-tension, the airflow torque, rolling resistance and drag with the low-speed
// fade, the engine map's offset, the friction brake), a function of the state alone, so its
// values at the sample instants form one history across input jumps and contact modes. With N
// interpolated through its values at t_{n−2}, t_{n−1}, t_n (backward differences ∇N, ∇²N) the
// variation-of-constants formula gives (Nørsett 1969; Hochbruck & Ostermann, "Exponential
// integrators", Acta Numerica 19, 2010, §2.5)
//   x_{n+1} = e^{hA} x_n + h φ1(hA) (b e_a + c + N_n) + h φ2(hA) ∇N_n + h (φ3 + φ2/2)(hA) ∇²N_n,
// third order, one evaluation of N a sample; the last term is the error of the second-order
// step, used as the error estimate (local extrapolation, as Bogacki–Shampine's). The engine
// map's γ√θ⁺/τ_e is not extrapolated (its derivatives blow up as θ → 0+): it is integrated over
// the sample by 3-point Gauss–Legendre on θ's cubic Hermite interpolant (the throttle's step
// does not depend on the vehicle), with the trapezoid rule's difference added to the estimate.
// e^{hA} and the φ_k for h = the sample period are computed once: the throttle's block per
// contact mode from Van Loan's block matrix, the vehicle's (of small norm) by its series.
// The caller (sampled_loop.cc) leaves to its error-controlled integrator a sample whose
// estimate fails the tolerance, whose contact mode changes, where θ's interpolant reaches a
// stop's face, or where the brake's clamp changes side.

#include <array>

#include <Eigen/Dense>

#include "hevctl/plant/hev_model.h"
#include "hevctl/sim/closed_loop.h"

namespace hevctl::sim::detail {

class ExponentialPlantStep {
 public:
  static constexpr int kN = plant::HevModel::kStateSize;
  using Mat = Eigen::Matrix<double, kN, kN>;

  /// e^{hA}, h φ1, h φ2 and h (φ3 + φ2/2) for each contact mode (none, closed, open);
  /// `stiction_time` is BrakeOptions::stiction_time τ_s.
  ExponentialPlantStep(const plant::HevModel& model, double h, double stiction_time);

  /// The plant at a sample instant: its state and N there without the brake (ω, V, F_e
  /// entries; the others are 0), and dV/dt without the brake (the brake's input).
  struct Sample {
    std::array<double, kN> x{};
    double n_omega = 0.0;
    double n_speed = 0.0;
    double n_force = 0.0;  ///< without the engine map's γ√θ⁺/τ_e (integrated on θ's interpolant)
    double speed_rate = 0.0;
    /// dV/dt + V/τ_s, the argument of the brake's clamp (brake_deceleration(), to the bit):
    /// computed once with the sample, where each step uses it up to three times.
    double clamp_argument = 0.0;
  };
  /// One evaluation of the plant's right-hand side (the throttle without a stop) at x.
  Sample evaluate(const double* x, const plant::GradeTrig& grade) const;
  /// The brake's deceleration a_f at s with its a_b u_b held (0: released), as
  /// brake_deceleration() computes it.
  static double brake(const Sample& s, double held_brake) {
    if (!(held_brake > 0.0)) return 0.0;
    const double a = s.clamp_argument;
    return a > held_brake ? held_brake : (a < -held_brake ? -held_brake : a);
  }
  /// dV/dt at s with the brake's a_b u_b held (0: released).
  static double speed_rate(const Sample& s, double held_brake) {
    return held_brake > 0.0 ? s.speed_rate - brake(s, held_brake) : s.speed_rate;
  }

  /// The side of the brake's clamp at s (BrakeOptions; brake_deceleration()): +1 or −1 where
  /// the held a_b u_b saturates it, 0 between (and with the brake released), a kink of N
  /// between them.
  static int brake_side(const Sample& s, double held_brake) {
    if (!(held_brake > 0.0)) return 0;
    const double a = s.clamp_argument;
    return a > held_brake ? 1 : (a < -held_brake ? -1 : 0);
  }

  /// One step from s0's state in contact mode `mode` (0 none, 1 closed, 2 open) under e_a and
  /// the held brake, N from s0, s1, s2 (t_n, t_{n−1}, t_{n−2}): the new state into x_new, and
  /// whether every |est_i| <= atol + rtol |x_i| (the error test of ErkIntegrator).
  bool step(const Sample& s0, const Sample& s1, const Sample& s2, int mode, double e_a,
            double held_brake, double rtol, double atol, double* x_new) const;

 private:
  // The throttle block (3×3, per mode) and the vehicle block (2×2) of e^{hA} and the φ's:
  // A is block diagonal (θ enters the vehicle only through N), N enters the throttle through
  // ω alone and the input through i_a alone, so only those columns are kept.
  struct ThrottleBlock {
    std::array<std::array<double, 3>, 3> phi0{};
    std::array<double, 3> g1_input{};        // h φ1 column of i_a, times 1/L_a
    std::array<double, 3> g1{}, g2{}, g3{};  // h φ1, h φ2, h (φ3 + φ2/2) columns of ω
    double c = 0.0;                          // the open stop's constant in dω/dt
  };
  std::array<ThrottleBlock, 3> throttle_;
  std::array<std::array<double, 2>, 2> v_phi0_{}, v_g1_{}, v_g2_{}, v_g3_{};
  // The engine map's γ√θ⁺/τ_e enters dF_e/dt as a function of θ(t), known over the sample from
  // the throttle's step: ∫_0^h e^{(h−s)A_v} e_F g(s) ds by 3-point Gauss–Legendre (the columns
  // e^{(h−s_q)A_v} e_F times the weights), checked against the trapezoid rule.
  std::array<std::array<double, 2>, 3> v_node_{};
  std::array<double, 2> v_trap_{};  // (h/2) e^{hA_v} e_F; the end's weight is (0, h/2)
  double sqrt_gain_ = 0.0;          // γ/τ_e
  double h_ = 0.0;
  double stiction_time_ = 0.0;  // τ_s
  Mat a0_;
  std::array<double, 3> a_omega_{};  // A_0's dω/dt row (i_a, θ, ω)
  std::array<double, 2> a_speed_{};  // its dV/dt row (V, F_e)
  double a_force_ = 0.0;             // its dF_e/dt entry
  const plant::HevModel* model_;
};

}  // namespace hevctl::sim::detail
