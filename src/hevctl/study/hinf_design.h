// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The H-inf design study of `hevctl hinf` (Section 5.1, eqs 52-56): one problem, either
// synthesis method (the legacy hinfopt emulation or a plain gamma bisection), the outcome in
// one shape whichever the method, and the paper's own eq (56) controller certified in the
// paper's loop. docs/hinf.md.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/core/fields.h"
#include "hevctl/core/name_table.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/robust/hinf.h"

namespace hevctl::study {

enum class HinfMethod {
  kHinfopt,    ///< bisection on the scaling vartheta = 1/gamma of eq (54), as the paper
  kBisection,  ///< bisection on gamma (mixsyn)
};
inline constexpr core::NameTable<HinfMethod, 2> kHinfMethodNames = {{
    {HinfMethod::kHinfopt, "hinfopt"},
    {HinfMethod::kBisection, "bisection"},
}};

/// "hinfopt" | "bisection" (kHinfMethodNames).
std::string_view to_string(HinfMethod method);
/// Inverse of to_string; std::invalid_argument naming the text and the valid names otherwise.
HinfMethod hinf_method_from_string(std::string_view text);

/// The default relative tolerance of a method: hinfopt's is the paper's printed tolerance
/// (data/paper.toml hinf.tolerance, "under the tolerance of 0.0100"); bisection's 1e-3, a
/// relative gap of 0.1 % on gamma, is hevctl's.
double default_hinf_tolerance(HinfMethod method);

/// Relative slack of the certificate ||M||inf <= gamma: the feasibility test accepts
/// gamma (1 + 1e-6) by the bounded-real test, and AB13DD's norm of the same loop can sit ~1e-6
/// above that near gamma_opt (docs/hinf.md, "The certificate").
inline constexpr double kHinfCertificateSlack = 1e-5;

/// A mixed-sensitivity problem: the plant, the weights (each may be absent), the method and its
/// options, and the specs they were resolved from (for the record).
struct HinfProblem {
  std::string plant_spec;
  std::string w1_spec;
  std::string w2_spec;
  std::string w3_spec;
  lti::TransferFunction g;
  robust::MixsynWeights weights;
  HinfMethod method = HinfMethod::kHinfopt;
  double tol = 0.0;  ///< the method's relative tolerance (set in bisection or hinfopt too)
  robust::HinfOptions bisection;
  robust::HinfoptOptions hinfopt;
};

/// A system of a query: named by text (study::resolve_system's grammar; "none" leaves a weight
/// out) or given as an object (Python's TransferFunction, a design in memory), which is used as
/// it is and labelled by `text`.
struct SystemChoice {
  std::string text;
  std::optional<lti::TransferFunction> given;
};

/// A mixed-sensitivity problem as `hevctl hinf` and the Python hevctl.robust.mixsyn give it:
/// the systems as SystemChoice, the method and the numbers typed (std::nullopt leaves the
/// method's default).
struct HinfQuery {
  SystemChoice plant{"paper:G_N", std::nullopt};
  SystemChoice w1{"paper:W1", std::nullopt};
  SystemChoice w2{"paper:W2", std::nullopt};
  SystemChoice w3{"paper:W3", std::nullopt};
  HinfMethod method = HinfMethod::kHinfopt;
  std::optional<double> tol;        ///< relative tolerance (default_hinf_tolerance), > 0
  std::optional<double> gamma_min;  ///< bisection: lower γ (>= 0); hinfopt: ϑ ≤ 1/gamma_min
  std::optional<double> gamma_max;  ///< bisection: upper γ (> 0); hinfopt: ϑ ≥ 1/gamma_max
};

/// HinfQuery's options, once (core/fields.h): plant, w1, w2, w3, method, tol, gamma-min,
/// gamma-max. They are `hevctl hinf`'s flags (--KEY), the keys of its --config TOML and the
/// option table of docs/hinf.md; a number left unset ("" as text) is the method's default. A
/// value that does not parse throws core::OptionError naming the key; ranges are checked by
/// hinf_problem.
const core::FieldTable<HinfQuery>& hinf_query_fields();

/// The query resolved and validated. Throws std::invalid_argument naming the option as the
/// CLI spells it (--plant, --w1, --tol, --gamma-min, ...) and quoting the value: a system that
/// does not resolve, a number that is not finite or out of its range, gamma_min >= gamma_max.
HinfProblem hinf_problem(const HinfQuery& query);

/// One row of the iteration trace, whichever the method.
struct HinfTraceRow {
  int iteration = 0;
  double value = 0.0;  ///< vartheta (hinfopt) or gamma (bisection)
  bool feasible = false;
  robust::HinfInfo info = robust::HinfInfo::kOk;
};

/// The outcome of either method in one shape.
struct HinfDesign {
  robust::HinfStatus status = robust::HinfStatus::kOk;
  std::string message;
  std::vector<HinfTraceRow> trace;
  int best_iteration = 0;
  double gamma = std::numeric_limits<double>::infinity();
  double scaling = 0.0;  ///< vartheta = 1/gamma (0 when gamma is infinite)
  lti::StateSpace controller;
  robust::HinfCertificate certificate;
  double elapsed_s = 0.0;          ///< wall time of the synthesis (every SB10FD trial)
  double certify_elapsed_s = 0.0;  ///< wall time of the certificate
  /// The certificate's verdict: a stable closed loop with ||M||inf <= gamma (1 + slack).
  bool bound_holds() const;
};

/// Runs the problem's method.
HinfDesign synthesize(const HinfProblem& problem);

/// The paper's numbers (data/paper.toml [hinf]) and eq (56) certified in the paper's own loop
/// (G_N of eq 28 and the weights of eq 55), whatever the problem's plant and weights.
struct PaperHinfCheck {
  double vartheta = 0.0;
  int iteration = 0;
  int iterations = 0;
  double tolerance = 0.0;
  int controller_order = 0;
  robust::HinfCertificate eq56;
  std::vector<std::string> z_names;
};

PaperHinfCheck paper_hinf_check();

}  // namespace hevctl::study
