// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/control/controller.h"
#include "hevctl/control/reference_model.h"
#include "hevctl/core/name_table.h"

namespace hevctl::control {

/// The switching function of u_s (strings in brackets: to_string() / parse_switching_function()).
enum class SwitchingFunction {
  /// ["sign"] u_s = M sign(s), the paper's eq (48) (sign(0) = 0).
  kSign,
  /// ["sat"] u_s = M sat(s/φ), sat(x) = min(max(x, −1), 1): a boundary layer |s| <= φ in which
  /// the switching is linear, against chattering (Slotine & Li, "Applied Nonlinear Control",
  /// 1991, §7.2). Needs φ > 0.
  kSaturation,
};
inline constexpr core::NameTable<SwitchingFunction, 2> kSwitchingFunctionNames = {{
    {SwitchingFunction::kSign, "sign"},
    {SwitchingFunction::kSaturation, "sat"},
}};
std::string_view to_string(SwitchingFunction f);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
SwitchingFunction parse_switching_function(std::string_view text);

/// Which terms of f1 (eq 43) the equivalent control uses (strings in brackets as to_string() /
/// parse_f1_terms()).
enum class F1Terms {
  /// ["paper"] all of eq (43): the reference-model part −2ξωn y_m − ωn²/p y_m + ωn²/p r, which
  /// is ẏ_m exactly (eq 34 integrated once) and is read from the model's state, plus the
  /// plant part a_{n−1} δy + a_{n−2} ∫δy + … + a_0 ∫^{n−1}δy of the model (35), its 1/p^j
  /// realized as a chain of trapezoidal integrators started at zero at reset, on the
  /// deviation δy = y − y0 from the start (see SmMrasController).
  kPaper,
  /// ["reference"] the reference-model part ẏ_m only (the plant's integral chain dropped
  /// together with the ∫^{n−1} u that replacing f2 = k1/p^{n−1} by k1 drops).
  kReferenceOnly,
};
inline constexpr core::NameTable<F1Terms, 2> kF1TermsNames = {{
    {F1Terms::kPaper, "paper"},
    {F1Terms::kReferenceOnly, "reference"},
}};
std::string_view to_string(F1Terms terms);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
F1Terms parse_f1_terms(std::string_view text);

/// Everything that defines an SmMrasController (paper Section 4, eqs 34–51). The defaults
/// are paper_sm_mras_options()'s, from data/paper.toml, repeated here so that the struct stays
/// a plain aggregate; study/test/paper_defaults_test.cc checks that they agree.
struct SmMrasOptions {
  ReferenceModelSpec reference_model = {"rm1", 0.7, 2.0};
  ReferenceHold reference_hold = ReferenceHold::kFirstOrder;
  /// k of the sliding surface s = y_e + k ∫y_e (eq 37), 1/s; > 0. Paper: 2·10¹⁰.
  double k = 2e10;
  /// Hitting gain M of u_s (eq 51), output units; >= 0. Paper: 0.01.
  double hitting_gain = 0.01;
  SwitchingFunction switching = SwitchingFunction::kSign;
  /// φ of kSaturation, in the units of s (m/s for the speed loop); > 0 for kSaturation.
  double boundary_layer = 0.0;
  /// The design model (35), p^n y = −a_{n−1} p^{n−1} y − … − a_0 y + k1 u, as its monic
  /// denominator [1, a_{n−1}, …, a_0] (highest power first, n >= 1) and gain k1. Paper: eq (28),
  /// G_N = 5·10⁷/(s⁵ + 691.7 s⁴ + 1.95·10⁴ s³ + 6.17·10⁴ s² + 5.08·10⁴ s + 25.4).
  std::vector<double> model_denominator = {1.0, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4};
  double model_gain = 5e7;
  /// f2 "taken by its numerical value" (Section 4, after eq 51): the operator k1/p^{n−1} of
  /// eq (43) replaced by this number; NaN (default) means model_gain. Non-zero.
  double f2 = std::numeric_limits<double>::quiet_NaN();
  F1Terms f1_terms = F1Terms::kPaper;
  double u_min = 0.0;                           ///< output lower limit (closed throttle), rad
  double u_max = std::numbers::pi / 2.0;        ///< output upper limit (wide open), rad
  double sample_period = kDefaultSamplePeriod;  ///< h, s
};

/// Throws std::invalid_argument, naming the field and quoting the value, for ξ, ωn, k, h not
/// positive and finite, M < 0, φ <= 0 with kSaturation, a model denominator that is empty,
/// not monic or not finite, k1 or f2 zero or not finite, or u_min > u_max.
void validate(const SmMrasOptions& options);

/// The paper's SM-MRAS: reference model "rm1" or "rm2" (Table 3), k and M from
/// data/paper.toml [sm_mras] (2·10¹⁰, 0.01), the design model (35) from eq (28)
/// ([tf.G_N]), f2 = k1, f1 = eq (43) in full, sign switching, output θ_ref ∈ [0, π/2].
SmMrasOptions paper_sm_mras_options(std::string_view reference_model = "rm1",
                                    double sample_period = kDefaultSamplePeriod);

/// The sliding-mode model-reference adaptive system of the paper's Section 4 as a sampled
/// outer-loop law (Fig. 3's cascade: its output is the throttle-angle reference θ_ref that the
/// inner PI tracks). At each sample t_k with reference r_k, ṙ_k and measured speed y_k:
///
///   y_m,k  = reference-model output (eq 34), exact at t_k (ReferenceModel)
///   y_e,k  = y_m,k − y_k                                          (eq 36)
///   I_k    = I_k−1 + h (y_e,k + y_e,k−1)/2,   s_k = y_e,k + k I_k   (eq 37, trapezoid)
///   f1_k   = ẏ_m,k [+ a_{n−1} δy_k + a_{n−2} J1_k + … + a_0 J_{n−1},k]  (eq 43, F1Terms)
///   u_eq,k = (f1_k + k y_e,k)/f2                                   (eq 50)
///   u_s,k  = M sign(s_k)  or  M sat(s_k/φ)                          (eqs 48, 51)
///   u_k    = clamp(u0 + u_eq,k + u_s,k, u_min, u_max)               (eqs 47, 49)
///
/// then the reference model advances to t_k+1 with r_k, ṙ_k (first-order hold by default).
/// Deviation form: the model (35) describes deviations from an equilibrium, so y enters f1 as
/// δy = y − y0 and the output is offset by u0, where (y0, u0) is the start: the measurement
/// and output of ControllerInit for a bumpless start (the trim θ of a steady start), y0 = the
/// measurement and u0 = 0 otherwise; J1 … J_{n−1} (the 1/p^j δy of eq 43) start at 0. With
/// the paper's numbers k/f2 = 400 rad per m/s: u_eq is a high-gain proportional law, the
/// output limits are reached for |y_e| > 4 mm/s, and 1/k = 5·10⁻¹¹ s, far below h, so the
/// sliding dynamics ẏ_e = −k y_e (eq 39) cannot be resolved by the sampled law: s_k is
/// dominated by k I_k. See docs/sm_mras.md.
///
/// update() allocates nothing.
class SmMrasController final : public Controller {
 public:
  /// Validates (see validate()) and starts from rest, reset({}).
  explicit SmMrasController(const SmMrasOptions& options);

  /// Reference model at rest at init.measurement (y_e = 0 at t0), I = 0, J = 0, and (y0, u0)
  /// as described above. Throws std::invalid_argument for non-finite values or an output
  /// outside [u_min, u_max] with bumpless = true.
  void reset(const ControllerInit& init) override;
  double update(const ControllerInput& input) override;
  double sample_period() const override { return options_.sample_period; }
  std::string name() const override { return "sm-mras"; }
  /// sliding_variable s, model_output y_m, adaptation_error y_e, equivalent_control u_eq,
  /// switching_control u_s, error r − y, unsaturated_output, output and saturated.
  Diagnostics diagnostics() const override { return diagnostics_; }
  std::unique_ptr<Controller> clone() const override;

  const SmMrasOptions& options() const { return options_; }
  const ReferenceModel& reference_model() const { return model_; }
  /// f2 in use (options.f2, or k1 when that is NaN).
  double f2() const { return f2_; }

 private:
  static constexpr int kMaxChain = 8;  // integrators of the f1 chain (model order n <= 9)
  SmMrasOptions options_;
  ReferenceModel model_;
  double f2_;
  double y0_ = 0.0;
  double u0_ = 0.0;
  double integral_ = 0.0;  // I = ∫ y_e
  double previous_error_ = 0.0;
  bool first_ = true;
  std::array<double, kMaxChain> chain_{};       // J1 … J_{n−1}
  std::array<double, kMaxChain> chain_prev_{};  // their inputs at the previous sample
  Diagnostics diagnostics_;
};

/// Integrals of the adaptation error y_e = y_m − y over a run (Table 6):
///   IAAE = ∫|y_e| dt,  ISAE = ∫y_e² dt  (the paper's "IAE and ISE" of the adaptation error),
/// from samples (t_i, y_e,i) added in time order: the exact integrals of the piecewise-linear
/// interpolant (the zero crossing inside an interval found exactly; ∫e² over an interval =
/// Δt (e_a² + e_a e_b + e_b²)/3). For a y_e that is C² between samples the error is
/// O(Δt²) — (Δt²/12) ∫|ÿ_e| for IAAE away from crossings — measured in the tests against a
/// 100× finer evaluation. Feed it from ClosedLoopOptions::on_sample with
/// outer->diagnostics().adaptation_error at every sample.
class AdaptationErrorIntegrals {
 public:
  /// Throws std::invalid_argument when t is not finite or not after the previous sample, or e
  /// is not finite.
  void add(double t, double e);
  double iaae() const { return iaae_; }
  double isae() const { return isae_; }
  double max_abs() const { return max_abs_; }  ///< max |y_e| over the samples
  long samples() const { return samples_; }

 private:
  double t_ = 0.0;
  double e_ = 0.0;
  double iaae_ = 0.0;
  double isae_ = 0.0;
  double max_abs_ = 0.0;
  long samples_ = 0;
};

}  // namespace hevctl::control
