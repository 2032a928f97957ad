// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl::sim: the switches of the continuous loop as events. The laws' output
// limits and clamping, and the throttle stops, are switching surfaces g(t, x) = 0; between two
// events the mode (which side of each surface the loop is on) is frozen, so the right-hand
// side is smooth and CVODE integrates each piece at its full order (docs/simulator.md).
#pragma once

#include <array>
#include <cmath>

#include "hevctl/control/continuous_law.h"
#include "hevctl/plant/hev_model.h"

namespace hevctl::sim::detail {

inline constexpr int kMaxLaws = 2;
inline constexpr int kLawSurfaces = 3;  // v − u_max, v − u_min, e (clamping)
inline constexpr int kFirstStopSurface = kMaxLaws * kLawSurfaces;
inline constexpr int kSurfaces = kFirstStopSurface + 4;  // + the stops' contact surfaces

/// The laws of the loop in signal order: law 0's reference is the profile r(t), law i > 0's
/// reference is law i − 1's output; each measures one plant state; the last one's output is
/// the armature voltage. States of law i start at offset[i] in the loop's state vector.
struct LawChain {
  std::array<const control::ContinuousLaw*, kMaxLaws> law{};
  std::array<int, kMaxLaws> offset{};
  std::array<int, kMaxLaws> measurement{};
  int count = 0;
  int states = 0;  ///< the laws' states in all
};

/// The loop's mode between two events: the side (+1/−1) of each surface, which surfaces are
/// tracked in it, and the modes of the laws and of the plant that follow from the sides.
struct LoopMode {
  std::array<int, kSurfaces> side{};
  std::array<bool, kSurfaces> active{};
  std::array<control::OutputMode, kMaxLaws> law{};
  plant::StopContact contact = plant::StopContact::kNone;
  bool angle_positive = true;  ///< √θ of eq (20) on (θ > 0) or frozen at 0 (θ <= 0)

  /// Same modes and tracked surfaces (the sides of untracked surfaces do not matter).
  bool operator==(const LoopMode& o) const {
    return law == o.law && contact == o.contact && angle_positive == o.angle_positive &&
           active == o.active;
  }
};

/// The signals of the laws at one instant.
struct LawValues {
  std::array<double, kMaxLaws> r{}, y{}, v{}, u{};
  double e_a = 0.0;
};

/// The laws at (r(t), x), in the frozen `mode` or (null) in the mode read off the signals;
/// writes each law's state derivatives into dx at its offset.
inline LawValues evaluate_laws(const LawChain& chain, double reference, const double* x,
                               const LoopMode* mode, double* dx) {
  LawValues l;
  double r = reference;
  for (int i = 0; i < chain.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const control::ContinuousLaw& law = *chain.law[k];
    const double* xc = x + chain.offset[k];
    l.r[k] = r;
    l.y[k] = x[chain.measurement[k]];
    l.v[k] = law.continuous_unsaturated(r, l.y[k], xc);
    const control::OutputMode m = mode ? mode->law[k] : law.mode_of(l.v[k], r - l.y[k]);
    l.u[k] = law.continuous_evaluate(r, l.y[k], xc, l.v[k], m, dx + chain.offset[k]);
    r = l.u[k];
  }
  l.e_a = r;
  return l;
}

/// The surface values g (kSurfaces of them; untracked ones are 1).
inline void surface_values(const LawChain& chain, const plant::ThrottleModel& throttle,
                           const LawValues& l, const double* x, const LoopMode& mode, double* g) {
  for (int i = 0; i < kSurfaces; ++i) g[i] = 1.0;
  for (int i = 0; i < chain.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    g[kLawSurfaces * i + 0] = l.v[k] - chain.law[k]->upper_limit();
    g[kLawSurfaces * i + 1] = l.v[k] - chain.law[k]->lower_limit();
    g[kLawSurfaces * i + 2] = l.r[k] - l.y[k];
  }
  const std::array<double, 4> stops =
      throttle.stop_surfaces(x[plant::HevModel::kAngle], x[plant::HevModel::kRate]);
  for (int i = 0; i < 4; ++i) g[kFirstStopSurface + i] = stops[static_cast<std::size_t>(i)];
  for (int i = 0; i < kSurfaces; ++i) {
    if (!mode.active[static_cast<std::size_t>(i)]) g[i] = 1.0;
  }
}

/// The modes from the sides, and which surfaces are tracked in them: a finite limit's
/// surface always; the error surface of a clamping law while it is saturated; the stops'
/// push surfaces while the angle is beyond a stop.
inline void derive_mode(const LawChain& chain, LoopMode& m) {
  const auto& side = m.side;
  m.active.fill(false);
  m.law.fill({});
  for (int i = 0; i < chain.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const control::ContinuousLaw& law = *chain.law[k];
    const auto hi = static_cast<std::size_t>(kLawSurfaces * i);
    const auto lo = hi + 1;
    const auto err = hi + 2;
    m.active[hi] = std::isfinite(law.upper_limit());
    m.active[lo] = std::isfinite(law.lower_limit());
    control::OutputMode& lm = m.law[k];
    lm.saturation = m.active[hi] && side[hi] > 0 ? 1 : (m.active[lo] && side[lo] < 0 ? -1 : 0);
    m.active[err] = law.clamping() && lm.saturation != 0;
    lm.holding =
        m.active[err] && static_cast<double>(lm.saturation * side[err]) * law.clamping_sign() > 0.0;
  }
  constexpr auto kClosedAngle = static_cast<std::size_t>(kFirstStopSurface);
  constexpr auto kClosedPush = kClosedAngle + 1;
  constexpr auto kOpenAngle = kClosedAngle + 2;
  constexpr auto kOpenPush = kClosedAngle + 3;
  m.active[kClosedAngle] = m.active[kOpenAngle] = true;
  m.active[kClosedPush] = side[kClosedAngle] < 0;
  m.active[kOpenPush] = side[kOpenAngle] > 0;
  m.angle_positive = side[kClosedAngle] > 0;
  m.contact = side[kClosedAngle] < 0 && side[kClosedPush] > 0 ? plant::StopContact::kClosed
              : side[kOpenAngle] > 0 && side[kOpenPush] > 0   ? plant::StopContact::kOpen
                                                              : plant::StopContact::kNone;
}

}  // namespace hevctl::sim::detail
