// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "hevctl/core/name_table.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::control {

/// A second-order reference model of the SM-MRAS (paper eq 34, Table 3),
///   ÿ_m = −2ξωn ẏ_m − ωn² y_m + ωn² r,   G_m(s) = ωn² / (s² + 2ξωn s + ωn²),
/// unity DC gain: y_m follows r with the damping ξ and natural frequency ωn (rad/s).
/// The defaults are RM-1's, data/paper.toml table3.RM1 (study/test/paper_defaults_test.cc).
struct ReferenceModelSpec {
  std::string name;      ///< "rm1", "rm2" or the caller's label
  double zeta = 0.7;     ///< ξ > 0
  double omega_n = 2.0;  ///< ωn > 0, rad/s
};

/// The paper's reference models by name: "rm1" (RM-1 = 4/(s² + 2.8 s + 4), ξ = 0.7, ωn = 2)
/// or "rm2" (RM-2 = 4/(s² + 4 s + 4), ξ = 1, ωn = 2), case-insensitive, "RM-1" accepted.
/// ξ and ωn are computed from the transfer functions stored in data/paper.toml [tf.RM1],
/// [tf.RM2] (ωn = √a0, ξ = a1/(2ωn)). Throws std::invalid_argument listing the valid names.
ReferenceModelSpec paper_reference_model(std::string_view name);

/// The names of Table 3's reference model `name` ("rm1" or "rm2", as paper_reference_model
/// reads it): the paper's model key ("RM1", data/paper.toml's [tf.RM1] and the reproduce keys)
/// and the figures' label ("RM-1"). Throws std::invalid_argument as paper_reference_model.
struct ReferenceModelNames {
  std::string_view name;   ///< "rm1"
  std::string_view key;    ///< "RM1"
  std::string_view label;  ///< "RM-1"
};
const ReferenceModelNames& paper_reference_model_names(std::string_view name);

/// G_m(s) = ωn²/(s² + 2ξωn s + ωn²). Throws std::invalid_argument for ξ <= 0 or ωn <= 0.
lti::TransferFunction reference_model_transfer_function(const ReferenceModelSpec& spec);

/// How the reference r(t) is assumed to vary over one sample period when the model is
/// discretized (strings in brackets: to_string() / parse_reference_hold()).
enum class ReferenceHold {
  /// ["zoh"] r held at r(t_k) over [t_k, t_k+1) (step invariant): exact for a staircase r,
  /// half a sample late for a ramp.
  kZeroOrder,
  /// ["foh"] r(t_k + τ) = r(t_k) + ṙ(t_k) τ, with ṙ the reference's right derivative
  /// (ramp invariant): exact for a piecewise-linear r whose breakpoints fall on sampling
  /// instants — the paper's drive profile at h = 1 ms. Falls back to kZeroOrder at a sample
  /// where ṙ is not known (NaN).
  kFirstOrder,
};
inline constexpr core::NameTable<ReferenceHold, 2> kReferenceHoldNames = {{
    {ReferenceHold::kZeroOrder, "zoh"},
    {ReferenceHold::kFirstOrder, "foh"},
}};
std::string_view to_string(ReferenceHold hold);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
ReferenceHold parse_reference_hold(std::string_view text);

/// The reference model (eq 34) as an exactly discretized sampled system on the state
/// x = (y_m, ẏ_m): with A = [0 1; −ωn² −2ξωn], B = [0; ωn²] and the input r + ṙ τ over the
/// sample,
///   x_{k+1} = Φ x_k + Γ0 r_k + Γ1 ṙ_k,   [Φ Γ0 Γ1] = top rows of exp(M h),
///   M = [A B 0; 0 0 1; 0 0 0]   (4×4; Eigen's Padé matrix exponential, Higham 2005),
/// which is the response of the continuous model at t_{k+1} to the held input, not an
/// approximation of it (Franklin, Powell & Workman, "Digital Control of Dynamic Systems",
/// 3rd ed., §6.3, ramp-invariant / triangle-hold equivalent; Γ1 = 0 is used for kZeroOrder).
/// A value type; step() allocates nothing.
class ReferenceModel {
 public:
  /// Throws std::invalid_argument for ξ <= 0, ωn <= 0 or h <= 0 (non-finite included).
  ReferenceModel(const ReferenceModelSpec& spec, double sample_period,
                 ReferenceHold hold = ReferenceHold::kFirstOrder);

  /// At rest at y0: y_m = y0, ẏ_m = 0 (the equilibrium for r = y0).
  void reset(double y0);
  /// Advances the state from t_k to t_k+1 with r(t_k) = r and ṙ(t_k) = r_rate.
  void step(double r, double r_rate);

  double output() const { return x_(0); }  ///< y_m(t_k)
  double rate() const { return x_(1); }    ///< ẏ_m(t_k)
  /// ÿ_m(t_k) from eq (34) for r(t_k) = r.
  double acceleration(double r) const;

  const ReferenceModelSpec& spec() const { return spec_; }
  double sample_period() const { return h_; }
  ReferenceHold hold() const { return hold_; }
  const Eigen::Matrix2d& phi() const { return phi_; }
  const Eigen::Vector2d& gamma_step() const { return gamma0_; }  ///< Γ0
  const Eigen::Vector2d& gamma_ramp() const { return gamma1_; }  ///< Γ1

 private:
  ReferenceModelSpec spec_;
  double h_;
  ReferenceHold hold_;
  Eigen::Matrix2d phi_;
  Eigen::Vector2d gamma0_;
  Eigen::Vector2d gamma1_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
};

}  // namespace hevctl::control
