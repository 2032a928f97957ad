// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::plant {

/// How the pressure drop ΔP = P_atm − P_m across the throttle plate (eq 9) depends on the
/// throttle angle. The paper writes P_m = f(θ, P_atm, N) and gives no f.
enum class ManifoldPressureModel {
  /// "sine-ratio" (default): the manifold-to-ambient pressure ratio rises from its idle value
  /// r0 at the closed throttle to 1 at wide open as r(θ) = r0 + (1 − r0) sin θ, so
  ///   ΔP(θ) = P_atm (1 − r0)(1 − sin θ).
  /// The shape is the qualitative one of mean-value engine models (Hendricks & Sorenson, SAE
  /// 900616, 1990; Guzzella & Onder, "Introduction to Modeling and Control of Internal
  /// Combustion Engine Systems", 2nd ed., 2010, §2.3): the manifold pressure climbs steeply
  /// from its idle value at small openings and saturates at P_atm, with zero slope, as the
  /// throttle approaches wide open, as eq (9)'s text says. It is a smooth stand-in for such a
  /// model, not a fit to an engine; the paper's ref. [10] (Conatser et al., Control Eng.
  /// Pract. 12, 2004) uses the same ΔP term without a closed form.
  kSineRatio,
  /// "none": ΔP = 0, so T_a = 0 at every angle (eq 14's assumption extended to all θ).
  kNone,
};
inline constexpr core::NameTable<ManifoldPressureModel, 2> kManifoldPressureModelNames = {{
    {ManifoldPressureModel::kSineRatio, "sine-ratio"},
    {ManifoldPressureModel::kNone, "none"},
}};

/// "sine-ratio" or "none" (kManifoldPressureModelNames).
std::string to_string(ManifoldPressureModel model);
/// The inverse of to_string(); throws std::invalid_argument listing the valid names.
ManifoldPressureModel manifold_pressure_model_from_string(std::string_view name);

/// The throttle model's modelling choices that the paper leaves open. Every field is named and
/// has a documented default; validate() checks them.
struct ThrottleOptions {
  /// ΔP(θ) in eq (9)/(10).
  ManifoldPressureModel manifold = ManifoldPressureModel::kSineRatio;
  /// Ambient pressure P_atm, Pa (ISA sea level).
  double atmospheric_pressure = 101325.0;
  /// Manifold-to-ambient pressure ratio r0 = P_m/P_atm at the closed throttle, in [0, 1]
  /// (0.3: about 30 kPa, a typical spark-ignition idle manifold pressure).
  double idle_pressure_ratio = 0.3;

  /// Mechanical stops at θ = 0 (closed) and θ = π/2 (wide open), modelled as a stiff, damped,
  /// one-sided contact (Kelvin–Voigt with a no-pull clamp): with penetration p > 0 beyond a
  /// stop and penetration rate dp/dt, the stop pushes back with
  ///   T_stop = max(0, k p + c dp/dt),   c = 2 ζ √(k J),
  /// and is zero inside [0, π/2]. The state is never clipped. The clamp keeps the stop from
  /// pulling the plate back when it leaves, so the torque jumps (from 0 to c |dp/dt|) at the
  /// instant of an impact with non-zero speed: an adaptive integrator sees a step in the
  /// right-hand side there, a fixed-step one a first-order error in that one step.
  /// Contact stiffness k, N m/rad. 1e4 keeps the resting penetration below 5e-4 rad under
  /// every Table 1 column's stall torque at ±12 V (a slam into the closed stop at ±12 V
  /// penetrates up to 5e-3 rad for a few ms, lower column) and puts the contact mode near
  /// √(k/J) ≈ 690 rad/s (nominal; 1270 rad/s for the lower column's J), about the electrical
  /// pole, so it adds little stiffness: fixed-step RK4 at 1 ms stays stable (|λ h| < 2.8).
  double stop_stiffness = 1.0e4;
  /// Contact damping ratio ζ (1: critically damped, no bounce).
  double stop_damping_ratio = 1.0;

  /// Replaces eq (6)'s J = N² J_m + J_g and B = N² B_m + B_t, e.g. with
  /// printed_lumped_mechanics(TableColumn::kLower), the pair that eq (29) was computed with.
  std::optional<LumpedMechanics> lumped;
};

/// Which mechanical stop the throttle plate is in contact with (ThrottleOptions): the plate
/// penetrates it (θ < 0 or θ > π/2) and the contact pushes (k p + c dp/dt > 0).
enum class StopContact { kNone, kClosed, kOpen };

/// Throws std::invalid_argument naming the offending option and its value unless
/// atmospheric_pressure > 0, idle_pressure_ratio in [0, 1], stop_stiffness > 0,
/// stop_damping_ratio >= 0, and (when set) lumped J > 0 and B >= 0, all finite.
void validate(const ThrottleOptions& options);

/// The electronic throttle (ETCS) as the nonlinear model of eqs (5)–(10): a DC motor driving
/// the throttle plate through a gear of ratio N against a pre-tensioned return spring, the
/// airflow torque and the mechanical stops.
///
///   di_a/dt = (−R_a i_a − K_b N ω + e_a) / L_a                                 (5)
///   dθ/dt   = ω
///   dω/dt   = (−B ω + N K_t i_a − T_sp − T_a + T_stop) / J                     (6)
///   T_sp    = K_sp (θ + θ0)                                                    (7)
///   T_a     = R_af ΔP(θ) π R_p² cos²θ                                          (10)
///
/// with J = N² J_m + J_g and B = N² B_m + B_t (eq 6) unless ThrottleOptions::lumped overrides
/// them, ΔP(θ) from ThrottleOptions::manifold, and T_stop the contact torque of the stops
/// (ThrottleOptions). With Table 1's θ0 = π/2 the spring closes the plate with K_sp θ0 ≈
/// 0.63 N m even at θ = 0, where the closed stop holds it.
///
/// Relation to eq (16): the Jacobian of this model has the spring stiffness dT_sp/dθ = K_sp
/// (θ0 only shifts the torque), plus the airflow slope dT_a/dθ; eq (14) instead substitutes
/// θ0 = θ = π/2 and T_a = 0 into eq (13), which amounts to a stiffness of 2 K_sp. So eq (16)
/// is this model's linearization with K_sp doubled and T_a dropped; see linearize.h.
///
/// States x = (i_a [A], θ [rad], ω = dθ/dt [rad/s]); input e_a [V]. A value type; derivatives()
/// allocates nothing.
class ThrottleModel {
 public:
  static constexpr int kStateSize = 3;
  /// Indices into the state array.
  static constexpr int kCurrent = 0;
  static constexpr int kAngle = 1;
  static constexpr int kRate = 2;
  /// The closed and wide-open stops, rad. A compile-time constant (loop_modes, switch
  /// tables); equal to data/paper.toml [etcs] theta_range, which study/test/paper_defaults_test.cc
  /// checks.
  static constexpr double kClosedAngle = 0.0;
  static constexpr double kOpenAngle = 1.57079632679489661923;

  struct State {
    double i_a = 0.0;    ///< armature current, A
    double theta = 0.0;  ///< throttle plate angle, rad (0 closed, π/2 wide open)
    double omega = 0.0;  ///< plate angular velocity, rad/s
  };

  /// Validates p (validate(const Parameters&)) and options; both throw std::invalid_argument
  /// naming the offending parameter and its value.
  explicit ThrottleModel(const Parameters& p, const ThrottleOptions& options = {});

  /// dx/dt at state x and armature voltage e_a [V]. Allocation-free.
  void derivatives(const State& x, double e_a, State& dxdt) const;
  /// The same on raw arrays of kStateSize doubles in the order (i_a, θ, ω).
  void derivatives(const double* x, double e_a, double* dxdt) const;
  /// The same with the contact state of the stops given instead of read off (θ, ω): the
  /// torque of stop_torque(θ, ω, contact). It equals derivatives(x, e_a, dxdt) wherever
  /// contact == stop_contact(θ, ω), and is smooth in x for a fixed contact: the mode-frozen
  /// right-hand side of an integration that locates the contact's start and end as events.
  void derivatives(const double* x, double e_a, StopContact contact, double* dxdt) const;

  /// T_sp(θ) = K_sp (θ + θ0), N m (eq 7).
  double spring_torque(double theta) const { return k_sp_ * (theta + theta_0_); }
  /// ΔP(θ) = P_atm − P_m(θ), Pa, from ThrottleOptions::manifold.
  double pressure_drop(double theta) const;
  /// dΔP/dθ, Pa/rad.
  double pressure_drop_slope(double theta) const;
  /// T_a(θ) = R_af ΔP(θ) π R_p² cos²θ, N m (eq 10).
  double airflow_torque(double theta) const;
  /// dT_a/dθ, N m/rad.
  double airflow_torque_slope(double theta) const;
  /// T_stop(θ, ω), N m: zero inside [0, π/2] (see ThrottleOptions).
  double stop_torque(double theta, double omega) const;
  /// di_a/dt of eq (5) at the state x (kStateSize entries) under e_a, A/s: the one entry of
  /// derivatives() that e_a enters, computed as derivatives() computes it.
  double current_rate(const double* x, double e_a) const;
  /// The contact state at (θ, ω); a point on the boundary (p = 0 or k p + c dp/dt = 0) is
  /// out of contact, as stop_torque() is zero there.
  StopContact stop_contact(double theta, double omega) const;
  /// The torque of the stop in `contact` without the no-pull clamp and the region test: the
  /// closed stop's k (0 − θ) − c ω, the open stop's −(k (θ − π/2) + c ω), 0 for kNone. Equals
  /// stop_torque(θ, ω) where contact == stop_contact(θ, ω).
  double stop_torque(double theta, double omega, StopContact contact) const;
  /// The functions whose zeros bound the contacts: {θ − 0, k (0 − θ) − c ω, θ − π/2,
  /// k (θ − π/2) + c ω}; the closed stop is in contact where the first is negative and the
  /// second positive, the open one where the third and fourth are positive.
  std::array<double, 4> stop_surfaces(double theta, double omega) const;
  /// ∂T_stop/∂θ and ∂T_stop/∂ω at (θ, ω), N m/rad and N m s/rad (one-sided values on the
  /// contact boundary: those of the side the point lies on, zero exactly at a limit).
  void stop_torque_slopes(double theta, double omega, double& d_theta, double& d_omega) const;

  /// The static balance at a held angle θ ∈ [0, π/2] (ω = 0, dω/dt = 0, di_a/dt = 0):
  /// i_a = (T_sp(θ) + T_a(θ)) / (N K_t) and e_a = R_a i_a.
  struct Hold {
    double i_a;  ///< A
    double e_a;  ///< V
  };
  /// Throws std::invalid_argument when θ is not finite or outside [0, π/2].
  Hold hold(double theta) const;

  const Parameters& parameters() const { return p_; }
  const ThrottleOptions& options() const { return options_; }
  /// The lumped inertia and damping in use (eq 6, or ThrottleOptions::lumped).
  LumpedMechanics lumped() const { return {j_, b_}; }
  /// The stops' damping coefficient c = 2 ζ √(k J), N m s/rad.
  double stop_damping() const { return stop_c_; }

 private:
  void derivatives_with_stop(const double* x, double e_a, double stop, double* dxdt) const;

  Parameters p_;
  ThrottleOptions options_;
  double j_, b_;
  double inv_l_a_, inv_j_;
  double k_sp_, theta_0_;
  double airflow_gain_;  // R_af π R_p² (1 − r0) P_atm, N m (0 for ManifoldPressureModel::kNone)
  double stop_k_, stop_c_;
};

// The right-hand side's pieces, inline: a simulator evaluates them millions of times.

inline double ThrottleModel::airflow_torque(double theta) const {
  // (1 − sin θ) cos²θ = (1 − sin θ)(1 − sin²θ): one sine, no cosine.
  const double s = std::sin(theta);
  return airflow_gain_ * (1.0 - s) * (1.0 - s * s);
}

inline double ThrottleModel::stop_torque(double theta, double omega) const {
  if (theta < kClosedAngle) {
    // Penetration p = −θ, rate dp/dt = −ω; the torque pushes the plate open (positive).
    return std::max(0.0, stop_k_ * (kClosedAngle - theta) - stop_c_ * omega);
  }
  if (theta > kOpenAngle) {
    return -std::max(0.0, stop_k_ * (theta - kOpenAngle) + stop_c_ * omega);
  }
  return 0.0;
}

inline double ThrottleModel::current_rate(const double* x, double e_a) const {
  return (-p_.R_a * x[kCurrent] - p_.K_b * p_.N * x[kRate] + e_a) * inv_l_a_;
}

inline void ThrottleModel::derivatives_with_stop(const double* x, double e_a, double stop,
                                                 double* dxdt) const {
  const double i_a = x[kCurrent];
  const double theta = x[kAngle];
  const double omega = x[kRate];
  const double n = p_.N;
  dxdt[kCurrent] = current_rate(x, e_a);
  dxdt[kAngle] = omega;
  const double torque =
      -b_ * omega + n * p_.K_t * i_a - spring_torque(theta) - airflow_torque(theta) + stop;
  dxdt[kRate] = torque * inv_j_;
}

inline void ThrottleModel::derivatives(const double* x, double e_a, double* dxdt) const {
  derivatives_with_stop(x, e_a, stop_torque(x[kAngle], x[kRate]), dxdt);
}

}  // namespace hevctl::plant
