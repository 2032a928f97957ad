// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string>

#include <Eigen/Dense>

#include "hevctl/plant/parameters.h"
#include "hevctl/plant/throttle_model.h"
#include "hevctl/plant/vehicle_model.h"

namespace hevctl::plant {

/// Every modelling choice of the combined plant.
struct HevOptions {
  ThrottleOptions throttle;
  VehicleOptions vehicle;
};

/// The inputs of the combined plant, held constant over an integration interval.
struct HevInput {
  double e_a = 0.0;   ///< armature voltage, V
  double beta = 0.0;  ///< road grade, rad (positive uphill)
};

/// The hybrid electric vehicle driven through its electronic throttle: ThrottleModel (eqs
/// 5–10) in series with VehicleModel (eqs 18–26), the throttle angle θ coupling the two.
///
/// States x = (i_a [A], θ [rad], ω [rad/s], V [m/s], F_e [N]) at the indices kCurrent …
/// kForce; inputs e_a [V] and β [rad]; the measured output is V. A value type: copy it freely.
///
/// For an integrator that takes `void(double t, const double* x, double* dxdt)`:
///
///   HevInput u{...};  // updated by the sampled-data loop between integration intervals
///   auto rhs = [&model, &u](double, const double* x, double* dxdt) {
///     model.derivatives(x, u, dxdt);
///   };
///
/// derivatives() allocates nothing, throws nothing and is safe to call concurrently.
class HevModel {
 public:
  static constexpr int kStateSize = ThrottleModel::kStateSize + VehicleModel::kStateSize;
  static constexpr int kInputSize = 2;
  /// The throttle's states first, at ThrottleModel's indices, then the vehicle's.
  static constexpr int kCurrent = ThrottleModel::kCurrent;
  static constexpr int kAngle = ThrottleModel::kAngle;
  static constexpr int kRate = ThrottleModel::kRate;
  static constexpr int kSpeed = ThrottleModel::kStateSize + VehicleModel::kSpeed;
  static constexpr int kForce = ThrottleModel::kStateSize + VehicleModel::kForce;
  /// Input indices in jacobian()'s B.
  static constexpr int kVoltageInput = 0;
  static constexpr int kGradeInput = 1;

  using State = std::array<double, kStateSize>;

  /// Validates p and options; throws std::invalid_argument naming the offending value.
  explicit HevModel(const Parameters& p, const HevOptions& options = {});

  /// dx/dt at x under input u. Allocation-free.
  void derivatives(const State& x, const HevInput& u, State& dxdt) const {
    derivatives(x.data(), u, dxdt.data());
  }
  /// The same on raw arrays of kStateSize doubles in the order of the indices above.
  void derivatives(const double* x, const HevInput& u, double* dxdt) const;
  /// The same with the grade's sine and cosine held by the caller (GradeTrig).
  void derivatives(const double* x, double e_a, const GradeTrig& grade, double* dxdt) const;

  /// The exact Jacobian at (x, u): A = ∂f/∂x (5×5), B = ∂f/∂(e_a, β) (5×2), from the
  /// derivatives of each term (eqs 5–10, 18–26). At θ = 0 the engine map's slope γ/(2√θ) is
  /// infinite and A(kForce, kAngle) is +inf; on a stop's contact boundary the one-sided slopes
  /// of ThrottleModel::stop_torque_slopes() are used.
  struct Jacobian {
    Eigen::Matrix<double, kStateSize, kStateSize> a;
    Eigen::Matrix<double, kStateSize, kInputSize> b;
  };
  Jacobian jacobian(const State& x, const HevInput& u) const;

  /// The state names with units, in index order: "i_a [A]", "theta [rad]", ...
  static const std::array<std::string, kStateSize>& state_names();

  const ThrottleModel& throttle() const { return throttle_; }
  const VehicleModel& vehicle() const { return vehicle_; }
  const Parameters& parameters() const { return throttle_.parameters(); }
  const HevOptions& options() const { return options_; }

 private:
  ThrottleModel throttle_;
  VehicleModel vehicle_;
  HevOptions options_;
};

inline void HevModel::derivatives(const double* x, double e_a, const GradeTrig& grade,
                                  double* dxdt) const {
  throttle_.derivatives(x, e_a, dxdt);
  vehicle_.derivatives(x + kSpeed, x[kAngle], grade, dxdt + kSpeed);
}

}  // namespace hevctl::plant
