// SPDX-License-Identifier: GPL-3.0-or-later
//
// `hevctl codegen` as a function: a controller of the paper's loops as C99 for an ECU, with
// test vectors from the paper's scenario and the float error it brings (docs/codegen.md).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hevctl/codegen/c_writer.h"
#include "hevctl/codegen/module.h"
#include "hevctl/codegen/realization.h"
#include "hevctl/core/limits.h"

namespace hevctl::codegen {

/// What to generate. Every field is the flag of the same name; std::nullopt = not given.
struct CodegenRequest {
  /// Any LTI controller spec of study::parse_controller_spec (gain:K, paper:NAME, a transfer
  /// function, a hinf/reduce --out file), `pid` (the paper's speed PID, Section 6),
  /// `throttle-pi` (the inner throttle PI) or `cascade` (both loops of Fig. 3 in one module).
  std::string controller;
  double sample_period = 1e-3;  ///< T, s: (0, 0.1]
  /// LTI controllers: zoh | foh | tustin | matched | backward-euler (default tustin).
  std::optional<std::string> method;
  std::optional<double> prewarp;  ///< tustin: rad/s in (0, π/T)
  Precision precision = Precision::kDouble;
  /// LTI controllers: the realization to emit; std::nullopt = the least sensitive
  /// (choose_realization).
  std::optional<RealizationKind> realization;
  /// Output limits [lo, hi] in place of the loop's (single loop: ±U_B on e_a; pid: [0, π/2];
  /// throttle-pi: ±U_B). Not for cascade.
  std::optional<std::pair<double, double>> limits;
  /// LTI: auto | none | hanus | clamping; pid, throttle-pi: none | clamping |
  /// back-calculation. Not for cascade (each loop keeps its own).
  std::optional<std::string> anti_windup;
  std::string name = "hevctl_controller";
  std::string version = "unknown";  ///< recorded in the header comment
  /// The most test-vector rows (20 s / T + 1, one a sample of the paper scenario; about 50
  /// bytes each): generate() refuses a smaller T before it runs (`--max-samples N`).
  double max_vector_samples = core::kMaxCodegenVectorSamples;
};

enum class ModuleKind { kLti, kPid, kThrottlePi, kCascade };
inline constexpr core::NameTable<ModuleKind, 4> kModuleKindNames = {{
    {ModuleKind::kLti, "lti"},
    {ModuleKind::kPid, "pid"},
    {ModuleKind::kThrottlePi, "throttle-pi"},
    {ModuleKind::kCascade, "cascade"},
}};
std::string_view to_string(ModuleKind kind);

/// The vectors: per sample k (t_k = k T) the inputs and hevctl's own controller's output.
struct Vectors {
  std::vector<double> t;
  /// kLti, kPid, kThrottlePi: one input column, the error e. kCascade: v_ref, v, θ.
  std::vector<std::vector<double>> inputs;
  std::vector<double> output;     ///< u (kCascade: e_a)
  std::vector<double> theta_ref;  ///< kCascade only: the outer loop's output
  /// The init arguments: {u0}, or {θ_ref0, e_a0} for the cascade.
  std::vector<double> init;
};

/// The errors of the generated arithmetic over the vectors (kernel.h, no compiler involved).
struct PrecisionReport {
  double max_abs_output = 0.0;      ///< max |u| over the vectors (the scale of "relative")
  double double_max_abs_error = 0;  ///< double kernel vs the vectors
  double float_max_abs_error = 0;   ///< float kernel vs the vectors
  /// The derived bound on |u_float − u| (NaN when not derived: `float_bound_note` says why).
  double float_bound = 0.0;
  std::string float_bound_note;
  long saturated_samples = 0;  ///< samples where the double law's output was saturated
};

struct CodegenResult {
  ModuleKind kind = ModuleKind::kLti;
  Module module;
  /// kLti: the candidates measured at the request's precision and the chosen realization.
  std::optional<RealizationChoice> choice;
  /// kLti: the candidates' sensitivity in float as well (the choice's figure of merit there).
  std::vector<Sensitivity> float_sensitivity;
  /// kLti: each candidate's max |u_float − u| over the vectors (float kernel; NaN where the
  /// candidate does not exist), aligned with float_sensitivity: what the choice trades.
  std::vector<double> candidate_float_error;
  std::vector<std::string> design;  ///< the header comment
  CSource code;
  Vectors vectors;
  std::string vectors_csv;  ///< NAME_vectors.csv
  PrecisionReport precision;
  std::string loop;             ///< "single" | "cascade"
  double iae = 0.0, ise = 0.0;  ///< the paper scenario's run with hevctl's controller
};

/// The paper scenario could not be run (solver failure, divergence): exit 1 in the CLI.
class CodegenRunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Validates the request (std::invalid_argument naming the flag and the value), designs the
/// law as `hevctl simulate` would, chooses the realization, writes the C source, runs the
/// paper scenario to record the vectors and measures the double and float arithmetic on them.
CodegenResult generate(const CodegenRequest& request);

/// The vectors as CSV: '#' comment lines (how to replay), a header, one row per sample with
/// every number as the shortest text that reads back exactly.
std::string vectors_csv(const Vectors& vectors, ModuleKind kind, const std::string& name,
                        Precision precision);

}  // namespace hevctl::codegen
