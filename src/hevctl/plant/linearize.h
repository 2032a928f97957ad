// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/hev_model.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/plant/trim.h"

namespace hevctl::plant {

/// Which part of HevModel to linearize, with its input and output.
enum class Subsystem {
  /// "throttle": states (i_a, θ, ω), input e_a [V], output θ [rad] — cf. eq (16)/(17).
  kThrottle,
  /// "vehicle": states (V, F_e), input θ [rad] (β held at the point's grade), output V [m/s]
  /// — cf. eq (27).
  kVehicle,
  /// "plant": all five states, input e_a [V] (β held), output V [m/s] — cf. eq (28).
  kPlant,
};
inline constexpr core::NameTable<Subsystem, 3> kSubsystemNames = {{
    {Subsystem::kThrottle, "throttle"},
    {Subsystem::kVehicle, "vehicle"},
    {Subsystem::kPlant, "plant"},
}};

/// "throttle", "vehicle", "plant" (kSubsystemNames).
std::string to_string(Subsystem subsystem);
/// The inverse of to_string(); throws std::invalid_argument listing the valid names.
Subsystem subsystem_from_string(std::string_view name);

/// How the Jacobian is obtained.
enum class LinearizationMethod {
  /// "linmod": Simulink linmod's default (v5) numerical linearization: one-sided forward
  /// differences with perturbation δ_i = 1e-5 (1 + |x_i|) of every state and input,
  /// A(:, i) = (f(x + δ_i e_i, u) − f(x, u)) / δ_i. At the origin it turns the infinite
  /// slope of γ√θ into γ√δ/δ = γ/√δ, which is how the paper's eq (27) arose
  /// (γ/(√δ m τ_e) = 7906 at Table 1 nominal). The point need not be an equilibrium.
  kLinmod,
  /// "central": central differences with h_i = ε^(1/3) (1 + |x_i|) (ε the double epsilon), error
  /// O(h²). Meant for trim points inside the stops; on a stop or at θ = 0 it mixes both sides.
  kCentral,
  /// "exact": HevModel::jacobian(), the derivatives of every term. Throws at θ = 0 for the
  /// vehicle and plant, where dF_e1/dθ = γ/(2√θ) is infinite.
  kExact,
};
inline constexpr core::NameTable<LinearizationMethod, 3> kLinearizationMethodNames = {{
    {LinearizationMethod::kLinmod, "linmod"},
    {LinearizationMethod::kCentral, "central"},
    {LinearizationMethod::kExact, "exact"},
}};

/// "linmod", "central", "exact" (kLinearizationMethodNames).
std::string to_string(LinearizationMethod method);
/// The inverse of to_string(); throws std::invalid_argument listing the valid names.
LinearizationMethod linearization_method_from_string(std::string_view name);

/// Where to linearize: a full HevModel state and input. A subsystem uses its own states, and
/// the vehicle takes its input θ from x[kAngle].
struct OperatingPoint {
  HevModel::State x{};
  HevInput u{};
  /// "origin" or "trim: V = 20 m/s, grade = 10 deg".
  std::string label = "origin";
};

/// Every state and input zero (V = 0, θ = 0, β = 0): where the paper's linmod ran.
OperatingPoint origin_point();
/// The steady state of a feasible trim. Throws std::invalid_argument carrying the trim's
/// message when it is not feasible.
OperatingPoint trim_point(const TrimResult& trim);

/// A linearization and what it was taken of.
struct Linearization {
  Subsystem subsystem = Subsystem::kPlant;
  LinearizationMethod method = LinearizationMethod::kLinmod;
  OperatingPoint point;
  /// dx/dt = A δx + B δu, δy = C δx (D = 0): n×n, n×1, 1×n, 1×1.
  lti::StateSpace ss;
  /// tf(ss): δy(s)/δu(s).
  lti::TransferFunction tf;
  std::vector<std::string> state_names;  ///< with units, in state order
  std::string input_name;                ///< "e_a [V]" or "theta [rad]"
  std::string output_name;               ///< "theta [rad]" or "V [m/s]"
};

/// Linearizes `subsystem` of `model` at `point` by `method` (see the enums). Throws
/// std::invalid_argument for kExact where the Jacobian is infinite (θ = 0 for the vehicle and
/// plant) and when the point has non-finite entries.
Linearization linearize(const HevModel& model, Subsystem subsystem, const OperatingPoint& point,
                        LinearizationMethod method);

/// linearize(model, subsystem, point, LinearizationMethod::kLinmod), MATLAB's name.
inline Linearization linmod(const HevModel& model, Subsystem subsystem,
                            const OperatingPoint& point) {
  return linearize(model, subsystem, point, LinearizationMethod::kLinmod);
}

/// The vehicle's eq (27): linmod of Subsystem::kVehicle at the origin. At V = 0 the drag and
/// the smooth fades contribute nothing to first order, so it is
///   V/θ = (γ/(√δ m τ_e)) / ((s + 1/τ_e)(s + b_w/(r_tire m))),   δ = 1e-5,
/// 7905.69/(s² + 2.0005 s + 0.001) at Table 1 nominal (printed 7906/(s² + 2s + 0.001)).
lti::TransferFunction paper_vehicle_transfer_function(const Parameters& p,
                                                      const VehicleOptions& options = {});

/// The paper's overall plant, eqs (28)–(30): eq (16) (etcs_transfer_function(p, jb)) times
/// the vehicle's eq (27) (paper_vehicle_transfer_function). This is how eqs (28)–(30) were
/// built; it is NOT the linearization of the nonlinear throttle+vehicle model (use
/// linearize(…, Subsystem::kPlant, …)), whose throttle part has the spring stiffness K_sp where
/// eq (16) has 2 K_sp (see ThrottleModel).
lti::TransferFunction paper_plant_transfer_function(const Parameters& p, const LumpedMechanics& jb,
                                                    const VehicleOptions& options = {});
/// The same at a Table 1 column with the J and B that Table 1 prints for it
/// (printed_lumped_mechanics): eq (28) nominal, (29) lower, (30) upper.
lti::TransferFunction paper_plant_transfer_function(TableColumn column);

}  // namespace hevctl::plant
