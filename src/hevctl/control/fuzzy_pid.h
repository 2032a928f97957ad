// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// The self-tuning fuzzy PID (STF-PID) of the paper's Section 3 (Fig. 4, eqs 31–33, Table 2;
// after Zulfatman & Rahmat, Int. J. Smart Sens. Intell. Syst. 2(2), 2009): a PID whose gains
// are set every sample from a Mamdani fuzzy inference on the speed error and its rate.
// Method, choices and their sensitivity: docs/fuzzy_pid.md.

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/control/controller.h"
#include "hevctl/control/fuzzy_engine.h"
#include "hevctl/control/pid.h"
#include "hevctl/core/name_table.h"

namespace hevctl::control {

/// data/fuzzy/stf_pid.fll, the shipped rule base: inputs e, de on [−0.1, 0.1] with triangles
/// NB NS ZE PS PB (peaks −0.1, −0.05, 0, 0.05, 0.1, feet ±0.05 from the peak); outputs Kp, Ki,
/// Kd (the normalized K′ of eq 32) on [0, 1] with triangles S MS M MB B (peaks 0, 0.25, …, 1,
/// feet ±0.25); Table 2's 25 rules, one consequent per output, the same for all three;
/// min/min/max Mamdani with centroid defuzzification on 200 midpoint intervals; default 0.5.
/// It is compiled into the library (an installed hevctl needs no source tree): its text, and
/// the loaded rule base.
std::string_view default_fuzzy_rules_text();
FuzzyInferenceSystem default_fuzzy_rules();
/// The source name of the embedded rule base (FuzzyInferenceSystem::source(), assumptions).
inline constexpr const char* kDefaultFuzzyRulesName = "data/fuzzy/stf_pid.fll (embedded)";

/// How the fuzzy surface K′(e, de) is evaluated each sample (strings in brackets as
/// to_string() / parse_fuzzy_surface_evaluation()).
enum class FuzzySurfaceEvaluation {
  /// ["engine"] fuzzylite's Mamdani inference at every sample (≈ 20–25 µs of CPU a sample with the
  /// shipped rule base; docs/fuzzy_pid.md).
  kEngine,
  /// ["table"] the surface precomputed with fuzzylite on a table_points × table_points grid
  /// over the input universe at construction, bilinearly interpolated per sample (≈ 20 ns).
  /// Exact at the grid nodes; within 4e-3 of the engine in K′ for 101 points (the surface has
  /// kinks between nodes). The default: a 20-s run then costs about what the PID costs.
  kTable,
};
inline constexpr core::NameTable<FuzzySurfaceEvaluation, 2> kFuzzySurfaceEvaluationNames = {{
    {FuzzySurfaceEvaluation::kEngine, "engine"},
    {FuzzySurfaceEvaluation::kTable, "table"},
}};
std::string_view to_string(FuzzySurfaceEvaluation method);
/// Inverse of to_string(); throws std::invalid_argument quoting the text and the names.
FuzzySurfaceEvaluation parse_fuzzy_surface_evaluation(std::string_view text);

/// The paper's PID structure for the STF-PID's inner law: paper_pid_parameters(h) (limits
/// [0, π/2] rad, clamping anti-windup, derivative on error) with the derivative filter fixed
/// at Tf = 0.3/(9 · 10) = 1/300 s, the paper PID's own Tf, instead of Kd/(Kp N) recomputed from
/// the fuzzy gains every sample.
PidParameters fuzzy_pid_base_parameters(double sample_period = kDefaultSamplePeriod);

/// Everything that defines a FuzzyPidController. At sample k (h the sample period):
///
///   e_k = r_k − y_k (m/s),   ė_k = (T_ė ė_k−1 + e_k − e_k−1)/(T_ė + h)   (backward Euler of
///                                                             s/(T_ė s + 1); T_ė = 0: Δe/h)
///   x_e = clamp(k_e e_k),   x_ė = clamp(k_ė ė_k)     (clamped to the inputs' universes)
///   K′ = fuzzy(x_e, x_ė) ∈ [0, 1]³                     (Table 2, Mamdani, centroid)
///   K = K_min + (K_max − K_min) K′                     (eq 33: K = 9.9 K′ + 0.1)
///   u_k = PID_K(r_k, y_k)                              (PidController::set_gains, bumpless)
///
/// The paper does not give k_e and k_ė; the defaults map a 2 m/s speed error and a 5 m/s²
/// error rate to the universe's edge ±0.1 (docs/fuzzy_pid.md shows IAE/ISE over a grid of both).
struct FuzzyPidOptions {
  /// FLL or FIS file of the rule base; empty: the embedded default_fuzzy_rules().
  std::filesystem::path rules_file;
  /// k_e, 1/(m/s): scaled error x_e = k_e e. > 0, finite.
  double error_scale = 0.05;
  /// k_ė, s²/m: scaled error rate x_ė = k_ė ė. > 0, finite.
  double error_rate_scale = 0.02;
  /// T_ė, s: first-order filter of the error rate. >= 0 (0: plain backward difference).
  double error_rate_filter_time_constant = 0.01;
  /// K_min, K_max of eq (32), common to Kp, Ki, Kd (the paper: [0.1, 10], data/paper.toml
  /// stf_pid.gain_range; study/test/paper_defaults_test.cc checks). 0 <= min < max.
  double gain_min = 0.1;
  double gain_max = 10.0;
  /// Names of the rule base's variables the law reads and writes.
  std::string error_input = "e";
  std::string error_rate_input = "de";
  std::string kp_output = "Kp";
  std::string ki_output = "Ki";
  std::string kd_output = "Kd";
  /// Centroid resolution (midpoint intervals); 0 keeps the file's (FIS files carry none, and
  /// fuzzylite then uses 100). >= 0.
  int centroid_resolution = 0;
  FuzzySurfaceEvaluation evaluation = FuzzySurfaceEvaluation::kTable;
  /// Grid points per input for kTable; >= 2.
  int table_points = 101;
  /// The PID the gains are set on (sample period, limits, filter, anti-windup); its gains are
  /// replaced at reset() and every sample.
  PidParameters pid = fuzzy_pid_base_parameters();
};

/// Throws std::invalid_argument naming the field and quoting the value for a scale <= 0 or not
/// finite, T_ė < 0 or NaN, a gain range that is not 0 <= min < max < inf, resolution < 0 or
/// table_points < 2 — and for the PID parameters as validate(PidParameters) does.
void validate(const FuzzyPidOptions& options);

/// Reads a user rule base (`hevctl simulate --fuzzy-rules FILE`; .fll or .fis) and checks that
/// it fits the STF-PID of `options`: inputs named error_input and error_rate_input, outputs
/// kp_output, ki_output, kd_output with ranges inside [0, 1] (so that eq 33 keeps the gains in
/// [K_min, K_max]); other variables are allowed and ignored (their inputs are held at the
/// midpoints of their ranges). Throws FuzzyRuleBaseError (an std::invalid_argument) naming the
/// file and what is missing or wrong.
FuzzyInferenceSystem load_fuzzy_rules(const std::filesystem::path& path,
                                      const FuzzyPidOptions& options = {});

/// The normalized gains K′ of eq (32).
struct NormalizedGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

/// The STF-PID as a Controller (name "stf-pid"). A regular value type; copying (and clone())
/// duplicates the state; with kTable the precomputed surface is shared, read-only, between the
/// copies (a std::shared_ptr<const>, so that Monte Carlo clones do not recompute it).
/// update() allocates nothing. diagnostics() is the inner PID's (kp, ki, kd are the gains K
/// of eq 33 in use at the last sample; K′ = (K − K_min)/(K_max − K_min)).
class FuzzyPidController final : public Controller {
 public:
  /// Loads options.rules_file (or the default) with load_fuzzy_rules(), then as below.
  explicit FuzzyPidController(const FuzzyPidOptions& options = {});
  /// Uses `rules` (checked as load_fuzzy_rules() does). Validates the options (see validate()),
  /// builds the surface table for kTable (table_points² fuzzylite evaluations: ≈ 0.15–0.3 s for the
  /// default 101 points at resolution 200), and starts from rest. Throws std::invalid_argument
  /// (FuzzyRuleBaseError for the rule base) or FuzzyEvaluationError.
  FuzzyPidController(FuzzyInferenceSystem rules, const FuzzyPidOptions& options);

  FuzzyPidController(const FuzzyPidController&);
  FuzzyPidController& operator=(const FuzzyPidController&);
  FuzzyPidController(FuzzyPidController&&) noexcept;
  FuzzyPidController& operator=(FuzzyPidController&&) noexcept;
  ~FuzzyPidController() override;

  /// Sets ė = 0, e_k−1 = r0 − y0, the gains from the surface at (k_e (r0 − y0), 0), then resets
  /// the inner PID (bumpless as PidController::reset).
  void reset(const ControllerInit& init) override;
  double update(const ControllerInput& input) override;
  double sample_period() const override { return options_.pid.sample_period; }
  std::string name() const override { return "stf-pid"; }
  Diagnostics diagnostics() const override { return pid_.diagnostics(); }
  std::unique_ptr<Controller> clone() const override;

  /// K′ in use (after the last reset() or update()).
  const NormalizedGains& normalized_gains() const { return normalized_; }
  /// (x_e, x_ė) of the last sample, after clamping.
  std::array<double, 2> scaled_inputs() const { return {x_e_, x_de_}; }
  /// The surface K′(x_e, x_ė) as this controller evaluates it (engine or table); inputs are
  /// clamped to the universes. Not const: fuzzylite's engine keeps its last evaluation.
  NormalizedGains surface(double x_e, double x_de);
  /// Changes k_e and k_ė (FuzzyPidOptions) from the next sample on; the surface does not depend
  /// on them, so a copy with new scales costs no table rebuild (the scaling-gain sensitivity
  /// study). Throws std::invalid_argument as validate() does.
  void set_input_scales(double error_scale, double error_rate_scale);
  /// K of eq (33) for given K′.
  PidGains gains_from_normalized(const NormalizedGains& k) const;
  const FuzzyPidOptions& options() const { return options_; }
  const PidController& pid() const { return pid_; }
  /// Where the rule base was read from.
  const std::string& rules_source() const { return rules_source_; }

 private:
  struct Surface;

  FuzzyPidOptions options_;
  std::string rules_source_;
  // kEngine: the engine (evaluated every sample); kTable: null after construction.
  std::unique_ptr<FuzzyInferenceSystem> engine_;
  std::shared_ptr<const Surface> table_;  // kTable only (see the class comment)
  std::array<std::size_t, 2> input_index_{};
  std::array<std::size_t, 3> output_index_{};
  std::array<double, 2> input_lo_{};
  std::array<double, 2> input_hi_{};
  std::vector<double> in_buffer_;   // engine inputs (other inputs held at mid-range)
  std::vector<double> out_buffer_;  // engine outputs
  PidController pid_;
  NormalizedGains normalized_;
  double previous_e_ = 0.0;
  double rate_ = 0.0;
  double x_e_ = 0.0;
  double x_de_ = 0.0;
};

}  // namespace hevctl::control
