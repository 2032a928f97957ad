// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/control/controller.h"
#include "hevctl/control/pid.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/plant/parameters.h"

namespace hevctl::control {

/// The outer-loop PID of the paper, Kp = 9, Ki = 0.1, Kd = 0.3 (Section 6, "tuned by using the
/// hand-tuning rule"; controller form eq 31), read from data/paper.toml [pid].
PidGains paper_pid_gains();

/// The outer speed loop of Fig. 3 as hevctl runs it: paper_pid_gains() on the speed error (m/s),
/// output θ_ref limited to the throttle's travel [0, π/2] rad, derivative on error as eq (31)
/// writes it, with hevctl's documented additions (the paper names neither): a first-order
/// derivative filter with N = 10 (Tf = Kd/(Kp N) = 1/300 s) and clamping (conditional
/// integration) anti-windup. Not back-calculation: with Kp = 9 and Ki = 0.1 its tracking
/// equilibrium during a long saturation parks the integrator near −Kp e (Tt = √(Kd/Ki) ≈ 1.73 s),
/// and unwinding it at Ki e per second takes ~Kp/Ki = 90 s — a standing start then crawls with
/// the throttle chattering (measured: IAE 214 instead of 63 on the paper's profile, 10° grade).
PidParameters paper_pid_parameters(double sample_period = kDefaultSamplePeriod);

/// Supply voltage of the throttle motor's H-bridge, V: the 12 V nominal battery voltage of a
/// passenger car's electrical system (ISO 16750-2, "Road vehicles — Environmental conditions and
/// testing for electrical and electronic equipment — Part 2: Electrical loads", 12 V systems).
/// An H-bridge applies ±U_B to the armature, so e_a ∈ [−12, 12] V. The paper gives no supply
/// voltage; this is hevctl's documented assumption (the charging voltage, ≈ 14 V, is the other
/// common choice).
inline constexpr double kAutomotiveSupplyVoltage = 12.0;

/// How tune_pi() places the PI zero 1/Ti (strings: to_string() / parse_pi_tuning_rule()).
enum class PiTuningRule {
  /// ["lambda"] Ti = the slowest plant time constant 1/|p_slow| (the PI zero cancels the slowest
  /// real pole: IMC / lambda tuning, Åström & Hägglund, "Advanced PID Control", 2006;
  /// Rivera, Morari & Skogestad, Ind. Eng. Chem. Process Des. Dev. 25, 1986), then Kp so that
  /// the loop crosses 0 dB where its phase is −180° + PM. The default.
  kLambda,
  /// ["crossover"] both the crossover ωc and the phase margin are imposed: the PI phase
  /// atan(ωc Ti) − 90° must make up −180° + PM − ∠G(jωc), and |C G(jωc)| = 1 gives Kp. Feasible
  /// only when that phase lies in (−90°, 0°) (a PI only lags).
  kCrossover,
};
inline constexpr core::NameTable<PiTuningRule, 2> kPiTuningRuleNames = {{
    {PiTuningRule::kLambda, "lambda"},
    {PiTuningRule::kCrossover, "crossover"},
}};
std::string_view to_string(PiTuningRule rule);
/// Throws std::invalid_argument quoting the text and listing the accepted names.
PiTuningRule parse_pi_tuning_rule(std::string_view text);

/// What tune_pi() is asked for.
struct PiTuningSpec {
  PiTuningRule rule = PiTuningRule::kLambda;
  /// Target phase margin, degrees, in (0, 90). 70° gives the throttle loop ≈ 1 % overshoot.
  double phase_margin_deg = 70.0;
  /// ωc, rad/s, for kCrossover (> 0); must be left NaN for kLambda, which chooses it.
  double crossover_frequency = std::numeric_limits<double>::quiet_NaN();
  /// U_B, V: the PI's output is limited to [−U_B, U_B]. > 0.
  double supply_voltage = kAutomotiveSupplyVoltage;
  /// h, s, of the sampled PI; > 0. The design is continuous; the ZOH costs about ωc h/2 rad of
  /// phase, reported as PiTuning::sampling_phase_loss_deg.
  double sample_period = kDefaultSamplePeriod;
  /// Evaluations the lambda rule's crossover search (TOMS 748) may make, also passed to the
  /// certificate's step_info; >= 1. A search that does not converge within them gives
  /// TuningStatus::kNumericalFailure.
  int max_iterations = 100;
};

enum class TuningStatus {
  kOk,
  kUnsupportedPlant,  ///< not stable, not minimum phase, G(0) <= 0, or (lambda) slowest pole
                      ///< complex
  kInfeasible,        ///< no PI meets the spec on this plant; message says why
  kNumericalFailure,  ///< a root search (the crossover, or one inside the margins or step
                      ///< certificates) did not converge; message says which
};

/// The tuned PI and its certificates, all computed on the continuous loop with hevctl::lti.
/// Unless status is kOk the gains are NaN; the other fields hold what was computed before the
/// rule failed (e.g. the margins of an unstable loop).
struct PiTuning {
  TuningStatus status = TuningStatus::kOk;
  std::string message;
  PiTuningSpec spec;
  PiGains gains;  ///< Kp in V/rad, Ki in V/(rad s) for the throttle loop
  double integral_time = std::numeric_limits<double>::quiet_NaN();     ///< Ti = Kp/Ki, s
  double design_crossover = std::numeric_limits<double>::quiet_NaN();  ///< ωc imposed, rad/s
  double plant_phase_at_crossover_deg = std::numeric_limits<double>::quiet_NaN();  ///< ∠G(jωc)
  /// ωc h/2 in degrees: the phase the sampled PI loses to the zero-order hold at ωc.
  double sampling_phase_loss_deg = std::numeric_limits<double>::quiet_NaN();
  /// U_B / Kp, rad: the largest reference step from equilibrium that the PI answers without
  /// reaching the supply voltage at the first instant (the P term alone then asks Kp × step).
  double largest_unsaturated_step = std::numeric_limits<double>::quiet_NaN();
  lti::TransferFunction plant;        ///< G(s), θ/E_a for the throttle
  lti::TransferFunction controller;   ///< C(s) = (Kp s + Ki)/s
  lti::TransferFunction loop;         ///< L = C G
  lti::TransferFunction closed_loop;  ///< T = L/(1 + L), θ_ref → θ
  std::vector<std::complex<double>> closed_loop_poles;
  lti::StabilityMargins margins;  ///< of L (certificate: PM, ωc, GM, closed-loop stability)
  lti::StepInfo step;             ///< of T (MATLAB stepinfo definitions)
};

/// PI tuning on a SISO plant G by the rule of spec (see PiTuningRule). The crossover of the
/// lambda rule is the lowest ω > 0 with ∠L(jω) = −180° + PM, found by a logarithmic scan for the
/// first sign change and TOMS 748 (Boost.Math toms748_solve, to 4e-16 relative) on the exact,
/// unwrapped phase ∠G(jω) = Σ arg(jω − z_i) − Σ arg(jω − p_i) (Franklin, Powell &
/// Emami-Naeini, "Feedback Control of Dynamic Systems", frequency-response design for a phase
/// margin). Throws std::invalid_argument for a bad spec (quoting the value); plant properties that
/// defeat the rule come back as a status.
PiTuning tune_pi(const lti::TransferFunction& plant, const PiTuningSpec& spec = {});

/// tune_pi() on the throttle θ/E_a of eq (16), plant::etcs_transfer_function(parameters)
/// (eq 17 at nominal_parameters()). The inner loop of Fig. 3: θ_ref → e_a.
PiTuning tune_throttle_pi(const plant::Parameters& parameters, const PiTuningSpec& spec = {});

/// The sampled PI for a successful tuning: its gains, h of the spec, output limits
/// [−U_B, U_B], back-calculation anti-windup with Tt = Ti. Throws std::invalid_argument
/// (quoting the status message) unless tuning.status is kOk.
PidParameters pi_parameters(const PiTuning& tuning);

}  // namespace hevctl::control
