// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "hevctl/control/continuous_law.h"
#include "hevctl/control/controller.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/discretize.h"
#include "hevctl/lti/state_space.h"

namespace hevctl::control {

/// How an LTI controller's states are kept from winding up while its output is saturated
/// (strings in brackets: to_string() / parse_lti_anti_windup()).
enum class LtiAntiWindup {
  /// ["none"] the states follow the error whatever the output does.
  kNone,
  /// ["hanus"] the conditioned form of Hanus, Kinnaert & Henrotte ("Conditioning technique, a
  /// general anti-windup and bumpless transfer method", Automatica 23(6), 1987): the states
  /// are driven by the realizable output, dx/dt = A x + B e + B D⁻¹ (u − v), i.e.
  /// (A − B D⁻¹ C) x + B D⁻¹ (u − bias) — the controller inverted on its own saturated output.
  /// Needs D ≠ 0 (also for the discretized law) and a minimum-phase controller (A − B D⁻¹ C
  /// stable), else the saturated loop would run an unstable inverse.
  kHanus,
  /// ["clamping"] conditional integration generalized: every state is held while the output
  /// is saturated and σ·e drives it further out (σ the sign of the controller's DC gain).
  kClamping,
};
inline constexpr core::NameTable<LtiAntiWindup, 3> kLtiAntiWindupNames = {{
    {LtiAntiWindup::kNone, "none"},
    {LtiAntiWindup::kHanus, "hanus"},
    {LtiAntiWindup::kClamping, "clamping"},
}};
std::string_view to_string(LtiAntiWindup method);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
LtiAntiWindup parse_lti_anti_windup(std::string_view text);

/// Everything that defines an LtiController.
struct LtiControllerParameters {
  /// The continuous law from the error e = r − y to u (SISO, at most
  /// ContinuousLaw::kMaxStates − 1 states); a balanced realization is best for high orders
  /// (lti::balanced_realization), since the discretization is done on it in state space.
  lti::StateSpace law{Eigen::MatrixXd::Zero(1, 1)};
  double sample_period = kDefaultSamplePeriod;  ///< h, s; > 0
  lti::C2dOptions discretization{};             ///< how the sampled law is formed (Tustin)
  double u_min = -std::numeric_limits<double>::infinity();
  double u_max = std::numeric_limits<double>::infinity();
  LtiAntiWindup anti_windup = LtiAntiWindup::kNone;
  std::string name = "lti";  ///< for tables and the CLI
};

/// Throws std::invalid_argument (quoting the values) for a law that is not SISO, has more
/// than kMaxStates − 1 states or non-finite entries, h <= 0, u_min > u_max or a NaN limit,
/// Hanus anti-windup with D = 0 (continuous or discretized) or with a non-minimum-phase
/// controller; and whatever lti::c2d throws for the discretization.
void validate(const LtiControllerParameters& parameters);

/// A proper LTI controller in the loop, both ways (one law, two realizations):
/// - sampled (update()): the law discretized at h by `discretization` (lti::c2d),
///     v_k = C_d x_k + D_d e_k + b,  u_k = sat(v_k),  x_{k+1} = A_d x_k + B_d e_k (+ anti-windup);
/// - continuous (continuous_law()): states [x, b] with
///     v = C x + D e + b,  u = sat(v),  dx/dt = A x + B e (+ anti-windup),  db/dt = 0.
/// b is the bias of a bumpless start: reset() sets x = 0 and b = u0 − D e0 so that the first
/// output is u0 (with bumpless = false, b = 0): the law acts on deviations from the operating
/// point it starts at. update() allocates nothing.
class LtiController final : public Controller, public ContinuousLaw {
 public:
  /// Validates (validate()), discretizes, and starts from rest.
  explicit LtiController(LtiControllerParameters parameters);

  void reset(const ControllerInit& init) override;
  double update(const ControllerInput& input) override;
  double sample_period() const override { return parameters_.sample_period; }
  std::string name() const override { return parameters_.name; }
  Diagnostics diagnostics() const override { return diagnostics_; }
  std::optional<lti::StateSpace> continuous_state_space() const override { return parameters_.law; }
  std::unique_ptr<Controller> clone() const override;
  const ContinuousLaw* continuous_law() const override { return this; }

  int continuous_state_size() const override { return parameters_.law.nstates() + 1; }
  void continuous_initial_state(const ControllerInit& init, std::span<double> xc) const override;
  double continuous_unsaturated(double r, double y, const double* xc) const override;
  double continuous_evaluate(double r, double y, const double* xc, double v, OutputMode mode,
                             double* dxc) const override;
  double lower_limit() const override { return parameters_.u_min; }
  double upper_limit() const override { return parameters_.u_max; }
  bool clamping() const override { return parameters_.anti_windup == LtiAntiWindup::kClamping; }
  double clamping_sign() const override { return gain_sign_; }

  const LtiControllerParameters& parameters() const { return parameters_; }
  /// The sampled law (A_d, B_d, C_d, D_d) at h.
  const lti::DiscreteStateSpace& discrete() const { return discrete_; }
  /// The bias b of the current start.
  double bias() const { return bias_; }
  /// The sampled law's state x_k.
  const Eigen::VectorXd& state() const { return x_; }

 private:
  LtiControllerParameters parameters_;
  lti::DiscreteStateSpace discrete_;
  // Column/row views of the SISO matrices, and D⁻¹ B (Hanus), kept to avoid work per sample.
  Eigen::VectorXd bd_, cd_, b_, c_, hanus_d_, hanus_c_;
  double dd_ = 0.0, d_ = 0.0;
  double gain_sign_ = 1.0;
  // State.
  Eigen::VectorXd x_, next_;
  double bias_ = 0.0;
  Diagnostics diagnostics_;
};

}  // namespace hevctl::control
