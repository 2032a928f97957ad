// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "hevctl/core/name_table.h"
#include "hevctl/plant/hev_model.h"

namespace hevctl::plant {

/// Whether a speed can be held at a grade with the throttle inside its stops.
enum class TrimStatus {
  /// A steady state with θ ∈ [0, π/2] exists.
  kFeasible,
  /// The road needs less force than the engine map gives at the closed throttle (e.g. the map
  /// as written: F_i = 6400 N against ~310 N at 20 m/s on a level road): the car accelerates
  /// even with the throttle shut.
  kClosedThrottleTooStrong,
  /// The road needs more force than the engine map gives wide open: the car slows down even at
  /// full throttle.
  kWideOpenTooWeak,
};
inline constexpr core::NameTable<TrimStatus, 3> kTrimStatusNames = {{
    {TrimStatus::kFeasible, "feasible"},
    {TrimStatus::kClosedThrottleTooStrong, "closed_throttle_too_strong"},
    {TrimStatus::kWideOpenTooWeak, "wide_open_too_weak"},
}};

/// "feasible", "closed_throttle_too_strong", "wide_open_too_weak" (kTrimStatusNames; snake_case
/// as every status name).
std::string to_string(TrimStatus status);

/// The grades β_lo <= β <= β_hi (rad) at which a speed can be held, from
/// F_e1(0, V) <= F_roll(V, β) + F_drag(V) + F_damp(V) + m g sin β <= F_e1(π/2, V), solved in
/// closed form: c cos β + m g sin β = H sin(β + φ) with c = μ m g·(rolling factor at V),
/// H = √(c² + (mg)²), φ = atan(c/(mg)). −π/2 or π/2 mean "every grade down/up to vertical".
/// The bounds are exact on −π/2 < β <= π/2 − φ (≈ 89.4°), where the resistance is monotone.
/// `empty` is true when no grade works; lo and hi are then NaN.
struct GradeRange {
  double lo;
  double hi;
  bool empty;
};

/// The steady state (trim) of HevModel at a speed and grade, or the plain reason why there is
/// none. At a feasible point: ω = 0, V = V*, F_e = F_e1(θ*, V*) = resistance(V*, β),
/// θ* = ((F_e* − F_e1(0, V*))/γ)², and the throttle's static balance (ThrottleModel::hold)
/// gives i_a* = (T_sp(θ*) + T_a(θ*))/(N K_t) and e_a* = R_a i_a*. Every derivative of the model
/// vanishes there up to rounding.
struct TrimResult {
  TrimStatus status = TrimStatus::kFeasible;
  /// One line with the numbers: the steady state, or the required force against the available
  /// range and the grades at which the speed could be held.
  std::string message;
  double speed = 0.0;           ///< requested V*, m/s
  double grade = 0.0;           ///< requested β, rad
  double required_force = 0.0;  ///< resistance at (V*, β), N
  double min_force = 0.0;       ///< F_e1(0, V*), N
  double max_force = 0.0;       ///< F_e1(π/2, V*), N
  GradeRange grades{};          ///< feasible_grades(model, V*)
  /// The steady state (NaN entries unless feasible).
  HevModel::State state{};
  /// (e_a*, β) (e_a* NaN unless feasible).
  HevInput input{};

  bool feasible() const { return status == TrimStatus::kFeasible; }
};

/// The steady state at speed V* >= 0 (m/s) and grade β (rad, |β| < π/2). A missing steady
/// state is a status, not an exception. Throws std::invalid_argument, quoting the value, when
/// the speed is negative or not finite, or the grade is not finite or |β| >= π/2.
TrimResult trim(const HevModel& model, double speed, double grade);

/// The grades at which `speed` can be held (see GradeRange). Throws std::invalid_argument for
/// a negative or non-finite speed.
GradeRange feasible_grades(const HevModel& model, double speed);

}  // namespace hevctl::plant
