// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "hevctl/control/fuzzy_pid.h"
#include "hevctl/control/sm_mras.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::study {

/// What kind of law a controller spec names.
enum class ControllerFamily {
  kPid,     ///< "pid": the paper's PID (Section 6, paper_pid_parameters)
  kStfPid,  ///< "stf-pid": the self-tuning fuzzy PID (Section 3), sampled only
  kSmMras,  ///< "sm-mras": the sliding-mode MRAS (Section 4), sampled only
  kLti,     ///< any proper LTI controller: gain:K, paper:NAME, a TF string, a controller file
};
inline constexpr core::NameTable<ControllerFamily, 4> kControllerFamilyNames = {{
    {ControllerFamily::kPid, "pid"},
    {ControllerFamily::kStfPid, "stf-pid"},
    {ControllerFamily::kSmMras, "sm-mras"},
    {ControllerFamily::kLti, "lti"},
}};
std::string_view to_string(ControllerFamily family);

/// A controller as named on the command line or in a scenario — one grammar for analyze,
/// simulate, montecarlo, reduce and discretize:
/// - `pid`, `stf-pid`, `sm-mras` — the paper's laws;
/// - `gain:K` — the static gain K (Table 7's P controllers: gain:1e-4, gain:6.82e-5);
/// - `paper:NAME` — a published controller (paper:C_hinf = eq 56, its Routh reductions
///   paper:C_hinf_r2, _r1, _r0 of the Appendix; any name of plant::paper_transfer_function);
/// - `FILE.json` — a controller file written by `hevctl hinf --out` or `hevctl reduce --out`
///   (its top-level "realization": {"a", "b", "c", "d"}, the controller's state space);
/// - anything else — a transfer-function string, e.g. "(100s+1)/(s+100)".
struct ControllerSpec {
  std::string text;  ///< as given
  ControllerFamily family = ControllerFamily::kPid;
  /// The continuous LTI law from e to u (kLti: the file's realization, or a balanced
  /// realization of the transfer function; kPid: the paper PID's C(s) with its filter).
  std::optional<lti::StateSpace> law;
  /// Where the law comes from, for the assumptions ("paper eq (56)", "file x.json (hinf)").
  std::string source;
  /// The law's options given in memory (a study's table varies them), used by
  /// PreparedScenario in place of those it builds from the scenario's text: kStfPid's (then
  /// Scenario::fuzzy_rules is not read) and kSmMras's (then Scenario::reference_model,
  /// switching and boundary_layer are not read). The scenario still sets the sample period
  /// and the output's lower limit (pid.sample_period, pid.u_min; sample_period, u_min), as for
  /// the options it builds. parse_controller_spec leaves both empty.
  std::optional<control::FuzzyPidOptions> fuzzy_pid;
  std::optional<control::SmMrasOptions> sm_mras;
  /// kLti from a transfer function (text or object): the transfer function itself, which
  /// controller_transfer_function() returns without a round trip through the realization.
  std::optional<lti::TransferFunction> transfer_function;
};

/// parse_controller_spec("pid"): the default controller of a Scenario.
ControllerSpec pid_controller_spec();

/// An LTI controller given as an object (Python's TransferFunction, a design in memory),
/// labelled `label` in the outputs. Throws std::invalid_argument for an improper one.
ControllerSpec lti_controller_spec(const lti::TransferFunction& law, std::string label);

/// Parses `text` (see ControllerSpec). Throws std::invalid_argument whose message names
/// `what` ("--controller") and the offending text: an unknown paper name, a malformed gain
/// or transfer function, an improper transfer function, an unreadable controller file or one
/// without a valid "realization".
ControllerSpec parse_controller_spec(std::string_view text, std::string_view what = "--controller");

/// The transfer function of an LTI spec (kLti or kPid); throws std::invalid_argument naming
/// `what` for the sampled-only laws (stf-pid, sm-mras), which have none.
lti::TransferFunction controller_transfer_function(const ControllerSpec& spec,
                                                   std::string_view what = "--controller");

/// Reads a controller file's "realization" (see ControllerSpec); throws
/// std::invalid_argument naming the file and what is wrong.
lti::StateSpace read_controller_file(const std::string& path);

}  // namespace hevctl::study
