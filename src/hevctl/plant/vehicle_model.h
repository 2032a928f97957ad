// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include "hevctl/core/name_table.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::plant {

/// The static engine map F_e1(θ, V) of eq (20): the force the engine (and, for the hybrid
/// readings, the electric machine) settles to at throttle angle θ.
///
/// Why more than one: with Table 1's F_i = 6400 N the map as written delivers at least 6400 N
/// at the closed throttle, while the resistance at 20 m/s on a level road is about 310 N; the
/// car can only be held at the paper's speeds on grades steeper than about 38° (trim.h
/// computes the exact thresholds), outside Table 1's ±30°. The paper's drive profile
/// (20 → 32 → 24 m/s, constant or random grade) is infeasible as written. Under the default,
/// idle-as-braking, every Table 1 column can hold 20–32 m/s on every grade from −38.6° to
/// 62.2° (the trim tests print the table).
///
/// s(V) below is the low-speed fade tanh(V/v_eps)³ (VehicleOptions::v_eps): exactly 1 in double
/// precision above 20 v_eps, zero at standstill, odd, with zero slope at V = 0.
enum class EngineMap {
  /// "as-written": F_e1 = F_i + γ√θ (eq 20 literally).
  kAsWritten,
  /// "idle-as-braking" (default): F_e1 = −F_i s(V) + γ√θ. F_i is read as the magnitude of the
  /// closed-throttle (overrun) force, which is a drag: engine pumping and friction losses
  /// plus the HEV generator's load when the driver lifts off. It fades at standstill (the
  /// clutch or torque converter and the electric machine stop braking when the car stops).
  /// Only the constant offset changes sign, so every linearization of eq (20) (dF_e1/dθ =
  /// γ/(2√θ)), and with it eqs (27)–(30), is the same as for the map as written. Table 1's
  /// F_i interval keeps its meaning (the braking magnitude). The closed-throttle deceleration
  /// is large, (F_i + resistance)/m ≈ 6.7 m/s² at 20 m/s nominal, which is what lets the
  /// profile's −4 m/s² phase be followed by the throttle alone.
  kIdleAsBraking,
  /// "regenerative": F_e1 = F_i + γ√θ − F_regen s(V). The hybrid's electric machine absorbs a
  /// constant force F_regen (VehicleOptions::regen_force) at every throttle, charging the
  /// battery through the series path of the paper's Fig. 1(a) while the engine keeps its
  /// map as written. F_regen = 2 F_i gives the same forces as idle-as-braking; the default,
  /// 12800 N, is 2 × Table 1's nominal F_i. Being a fixed force, it does not scale with the
  /// column: the upper column (F_i = 7300 N, m = 1250 kg) then cannot hold 20 or 24 m/s down
  /// 30° (its windows start at −28.6° and −29.1°).
  kRegenerative,
};
inline constexpr core::NameTable<EngineMap, 3> kEngineMapNames = {{
    {EngineMap::kAsWritten, "as-written"},
    {EngineMap::kIdleAsBraking, "idle-as-braking"},
    {EngineMap::kRegenerative, "regenerative"},
}};

/// "as-written", "idle-as-braking" or "regenerative" (kEngineMapNames).
std::string to_string(EngineMap map);
/// The inverse of to_string(); throws std::invalid_argument listing the valid names.
EngineMap engine_map_from_string(std::string_view name);

/// Rolling resistance F_roll(V, β) (eq 23).
enum class RollingResistance {
  /// "as-written": F_roll = μ m g cos β at every speed (eq 23; the paper's Simulink model).
  /// Right for V > 0; at standstill it still pushes backwards.
  kAsWritten,
  /// "smooth" (default): F_roll = μ m g cos β · s(V), the fade of EngineMap's s(V): equal to
  /// eq (23) above 20 v_eps, zero at standstill and opposing the motion when reversing. Its
  /// slope at V = 0 is zero, so Simulink-style one-sided differencing at the origin (eq 27)
  /// sees eq (23)'s constant force (the difference is μ m g δ²/v_eps³, ~1e-6 N s/m).
  kSmooth,
};
inline constexpr core::NameTable<RollingResistance, 2> kRollingResistanceNames = {{
    {RollingResistance::kAsWritten, "as-written"},
    {RollingResistance::kSmooth, "smooth"},
}};

/// "as-written" or "smooth" (kRollingResistanceNames).
std::string to_string(RollingResistance model);
/// The inverse of to_string(); throws std::invalid_argument listing the valid names.
RollingResistance rolling_resistance_from_string(std::string_view name);

/// The vehicle model's modelling choices that the paper leaves open.
struct VehicleOptions {
  EngineMap engine_map = EngineMap::kIdleAsBraking;
  RollingResistance rolling = RollingResistance::kSmooth;
  /// Width of the low-speed fade s(V) = tanh(V/v_eps)³, m/s. 0.25 m/s: s > 1 − 1e-7 above
  /// 2.3 m/s and s = 1 exactly above 5 m/s, far below the paper's speeds, and the contributions of
  /// s to the one-sided origin linearization (eq 27) stay below 1e-4 of its printed coefficients.
  double v_eps = 0.25;
  /// F_regen of EngineMap::kRegenerative, N (unused by the other maps).
  double regen_force = 12800.0;
};

/// Throws std::invalid_argument naming the option and its value unless v_eps > 0 and
/// regen_force >= 0, both finite.
void validate(const VehicleOptions& options);

/// A road grade β with its sine and cosine, recomputed only when β changes: hold one per
/// simulation run (not shared between threads) and set() it with the grade at each evaluation.
class GradeTrig {
 public:
  void set(double beta) {
    if (beta != beta_) {
      beta_ = beta;
      sin_ = std::sin(beta);
      cos_ = std::cos(beta);
    }
  }
  double beta() const { return beta_; }
  double sin() const { return sin_; }
  double cos() const { return cos_; }

 private:
  double beta_ = 0.0;
  double sin_ = 0.0;
  double cos_ = 1.0;
};

/// The longitudinal vehicle as the nonlinear model of eqs (18)–(26):
///
///   m dV/dt     = F_e − F_roll(V, β) − F_drag − F_damp − m g sin β            (18), (21)–(25)
///   τ_e dF_e/dt = −F_e + F_e1(θ, V)                                           (19), (20)
///   F_drag = α V |V|  (eq 24's αV², odd so that it opposes reversing),
///   F_damp = b_w V / r_tire (eq 25),
///
/// F_roll from VehicleOptions::rolling and F_e1 from VehicleOptions::engine_map, with √θ taken
/// as √max(θ, 0) (the throttle can penetrate its closed stop by a fraction of a milliradian).
/// r_tire is in metres (Table 1 prints 70 mm): eq (27)'s pole b_w/(r_tire m) = 0.0005 needs it.
///
/// States x = (V [m/s], F_e [N]); inputs θ [rad] and the road grade β [rad, positive uphill].
/// A value type; derivatives() allocates nothing.
class VehicleModel {
 public:
  static constexpr int kStateSize = 2;
  static constexpr int kSpeed = 0;
  static constexpr int kForce = 1;

  struct State {
    double v = 0.0;    ///< speed, m/s
    double f_e = 0.0;  ///< engine force, N
  };

  /// Validates p and options (std::invalid_argument naming the offending value).
  explicit VehicleModel(const Parameters& p, const VehicleOptions& options = {});

  /// dx/dt at state x, throttle angle θ [rad] and grade β [rad]. Allocation-free.
  void derivatives(const State& x, double theta, double beta, State& dxdt) const;
  /// The same on raw arrays of kStateSize doubles in the order (V, F_e).
  void derivatives(const double* x, double theta, double beta, double* dxdt) const;
  /// The same with sin β and cos β given (GradeTrig): a simulator's right-hand side that sees
  /// the same grade at every evaluation then pays no trigonometry for it.
  void derivatives(const double* x, double theta, const GradeTrig& grade, double* dxdt) const;

  /// s(V) = tanh(V/v_eps)³.
  double fade(double v) const;
  /// ds/dV.
  double fade_slope(double v) const;
  /// F_e1(θ, V), N.
  double engine_map(double theta, double v) const;
  /// F_e1 at the closed throttle, F_e1(0, V), N: the part of the map that does not depend on θ.
  double engine_offset(double v) const;
  /// ∂F_e1/∂V, N s/m (the fade's slope; zero for the map as written).
  double engine_offset_slope(double v) const;
  /// ∂F_e1/∂θ = γ/(2√θ), N/rad: +inf at θ = 0, and 0 below (where √max(θ, 0) is constant).
  double engine_map_slope(double theta) const;
  /// The closed-throttle and wide-open forces F_e1(0, V), F_e1(π/2, V), N.
  double min_engine_force(double v) const { return engine_offset(v); }
  double max_engine_force(double v) const;
  /// The throttle angle θ ∈ [0, π/2] with F_e1(θ, V) = force; NaN when force is outside
  /// [min_engine_force(V), max_engine_force(V)].
  double throttle_for_force(double force, double v) const;

  /// F_roll(V, β), N (eq 23 or its smooth form).
  double rolling_force(double v, double beta) const;
  /// F_roll + F_drag + F_damp + F_g: everything the engine force must balance, N.
  double resistance(double v, double beta) const;
  /// ∂resistance/∂V, N s/m, and ∂resistance/∂β, N/rad.
  double resistance_speed_slope(double v, double beta) const;
  double resistance_grade_slope(double v, double beta) const;

  const Parameters& parameters() const { return p_; }
  const VehicleOptions& options() const { return options_; }

 private:
  Parameters p_;
  VehicleOptions options_;
  double inv_m_, inv_tau_e_, mg_, damp_;  // damp_ = b_w / r_tire
};

// The right-hand side, inline: a simulator evaluates it millions of times.

inline double VehicleModel::fade(double v) const {
  // tanh(u) is ±1 exactly for |u| >= 22 (1 − tanh 22 ≈ 1.6e-19 is below half an ulp of 1,
  // and glibc returns ±1 there without computing): most of a drive cycle pays no tanh.
  const double u = v / options_.v_eps;
  if (std::abs(u) >= 22.0) return u > 0.0 ? 1.0 : -1.0;
  const double t = std::tanh(u);
  return t * t * t;
}

inline void VehicleModel::derivatives(const double* x, double theta, const GradeTrig& grade,
                                      double* dxdt) const {
  const double v = x[kSpeed];
  const double f_e = x[kForce];
  // resistance() and engine_map() inlined so that the fade's tanh is evaluated once.
  const bool needs_fade = options_.rolling == RollingResistance::kSmooth ||
                          options_.engine_map != EngineMap::kAsWritten;
  const double s = needs_fade ? fade(v) : 1.0;
  const double rolling_factor = options_.rolling == RollingResistance::kSmooth ? s : 1.0;
  const double resist = p_.mu * mg_ * grade.cos() * rolling_factor + p_.alpha * v * std::abs(v) +
                        damp_ * v + mg_ * grade.sin();
  double offset = p_.F_i;
  if (options_.engine_map == EngineMap::kIdleAsBraking) {
    offset = -p_.F_i * s;
  } else if (options_.engine_map == EngineMap::kRegenerative) {
    offset = p_.F_i - options_.regen_force * s;
  }
  const double f_e1 = offset + p_.gamma * std::sqrt(theta > 0.0 ? theta : 0.0);
  dxdt[kSpeed] = (f_e - resist) * inv_m_;
  dxdt[kForce] = (f_e1 - f_e) * inv_tau_e_;
}

}  // namespace hevctl::plant
