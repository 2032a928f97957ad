// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/parameters.h"
#include "hevctl/robust/box_search.h"
#include "hevctl/robust/parameter_box.h"

namespace hevctl::study {

/// How the throttle's lumped inertia and damping enter the physical box.
enum class LumpedMode {
  /// ["derived"] the component parameters J_m, J_g, B_m, B_t are box coordinates and J, B
  /// follow from eq (6) at each point: 15 coordinates (R_a, L_a, K_b, N, K_t, K_sp, B_m, B_t,
  /// J_m, J_g, m, gamma, tau_e, b_w, r_tire). The physical reading of Table 1. The default.
  kDerived,
  /// ["printed"] J and B are independent coordinates in the intervals Table 1 prints
  /// ([0.009, 0.0502], [0.082, 1.443]), as eqs (29)/(30) were computed: 13 coordinates
  /// (R_a, L_a, K_b, N, K_t, K_sp, J, B, m, gamma, tau_e, b_w, r_tire).
  kPrinted,
};
inline constexpr core::NameTable<LumpedMode, 2> kLumpedModeNames = {{
    {LumpedMode::kDerived, "derived"},
    {LumpedMode::kPrinted, "printed"},
}};
std::string_view to_string(LumpedMode mode);
/// "derived", "printed"; throws std::invalid_argument quoting the text and the names.
LumpedMode lumped_mode_from_string(std::string_view text);

/// The physical box: the Table 1 intervals of exactly the parameters that enter eq (16) × eq (27)
/// (R_af, R_p, alpha, F_i and mu do not: T_a = 0 in eq 14, and drag, idle force and rolling
/// resistance vanish from the linmod-at-origin eq 27), in the order listed under LumpedMode.
robust::ParameterBox physical_box(LumpedMode mode);

/// The plant at a point of physical_box(mode): plant::paper_plant_transfer_function(p, jb) with
/// p = nominal parameters overwritten by the point, and jb = eq (6) at p (kDerived) or the
/// point's J, B (kPrinted). Throws std::invalid_argument for a point of the wrong dimension.
lti::TransferFunction physical_plant(LumpedMode mode, const robust::ParameterVector& x);

/// max Re of the roots of den(C P) + num(C P): the closed-loop spectral abscissa, 1/s.
double closed_loop_spectral_abscissa(const lti::TransferFunction& plant,
                                     const lti::TransferFunction& controller);

struct PhysicalBoxOptions {
  LumpedMode mode = LumpedMode::kDerived;
  /// Maximize the spectral abscissa: all vertices (2^15 or 2^13), 4096 Sobol' points, then
  /// compass searches from the 4 best.
  robust::BoxSearchOptions search = [] {
    robust::BoxSearchOptions o;
    o.sense = robust::SearchSense::kMaximize;
    o.samples = 4096;
    o.scheme = robust::SamplingScheme::kSobol;
    o.local_starts = 4;
    return o;
  }();
};

/// The least stable point of the physical box for one controller.
struct PhysicalBoxResult {
  std::string controller_label;  ///< e.g. "gain:1e-4", "paper:C_hinf"
  lti::TransferFunction controller;
  LumpedMode mode = LumpedMode::kDerived;
  robust::ParameterBox box = physical_box(LumpedMode::kDerived);
  robust::BoxSearchResult search;  ///< worst point (box order), value = its spectral abscissa
  double worst_spectral_abscissa = 0.0;
  /// True when every point evaluated had a negative spectral abscissa. A search, not a proof.
  bool no_unstable_point_found = false;
  lti::TransferFunction worst_plant;
  std::vector<std::complex<double>> worst_closed_loop_poles;
  plant::LumpedMechanics worst_lumped{0.0, 0.0};  ///< J, B at the worst point
  double nominal_spectral_abscissa = 0.0;         ///< at Table 1 nominal (eq 28's loop)
};

/// Searches physical_box(options.mode) for the largest closed-loop spectral abscissa of
/// `controller` on physical_plant(). Deterministic for any thread count.
PhysicalBoxResult physical_box_search(const lti::TransferFunction& controller,
                                      std::string controller_label,
                                      const PhysicalBoxOptions& options = {});

/// The three loops of Section 5.3: P 1e-4 (Case 2), P 6.82e-5 (Case 3, the Routh reduction of
/// eq 56) and the H∞ controller of eq (56) (plant::paper_transfer_function("C_hinf")).
std::vector<PhysicalBoxResult> paper_physical_box_cases(const PhysicalBoxOptions& options = {});

}  // namespace hevctl::study
