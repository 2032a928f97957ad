// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl discretize`: c2d of a controller in state space (docs/discretize.md): the controller
// is realized by lti::balanced_realization and discretized by lti::c2d.
#include "hevctl/lti/discretize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/field_options.h"
#include "hevctl/cli/query_command.h"
#include "hevctl/core/fields.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/report/discretize_output.h"
#include "hevctl/study/controller_discretization.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// What to discretize, by the table below: the flags, the --config FILE keys.
struct DiscretizeOptions {
  std::string controller;                // required
  std::optional<double> sample_period;   // required
  std::optional<lti::C2dMethod> method;  // default tustin
  std::optional<double> prewarp;         // default none
};

const core::FieldTable<DiscretizeOptions>& discretize_fields() {
  static const core::FieldTable<DiscretizeOptions> kTable({
      string_field("controller", &DiscretizeOptions::controller, "a controller spec",
                   "controller: paper:C_hinf, gain:K, or a transfer function string (required)"),
      optional_number_field<DiscretizeOptions>(
          "sample-period", &DiscretizeOptions::sample_period, "s", "> 0",
          "sample period T in seconds (> 0; required)", "must be a finite number of seconds > 0",
          [](double t) { return t > 0.0; }),
      discretization_field(&DiscretizeOptions::method,
                           "c2d method: zoh | foh | tustin | matched | backward-euler (default "
                           "tustin)"),
      optional_number_field<DiscretizeOptions>(
          "prewarp", &DiscretizeOptions::prewarp, "rad/s", "0 < W < pi/T",
          "tustin only: match the continuous response exactly at this frequency (rad/s, 0 < W "
          "< pi/T)",
          "must be a finite number of rad/s"),
  });
  return kTable;
}

// The request after validation, in the order the flags are checked.
struct Request {
  lti::TransferFunction controller;
  lti::StateSpace law;  // the spec's realization: balanced for a TF, the file's for a file
  double sample_period = 0.0;
  lti::C2dOptions options;
};

// The limit within which a discretization is determined by its sample period (issue 28:
// T = 1e-12 gave a DC gain 4 % off with exit 0, 1e-300 an infinite one). Bad input (exit 2),
// refused before anything is computed; docs/discretize.md states it. (A transfer function
// whose coefficients do not determine it, (s + 1)^150, is refused where it is parsed:
// study::resolve_system.) Every nonzero pole λ of the realization must move by
// |λ| T >= 2.2e-10 in a sample: the discrete pole 1 + λT is held to eps = 2.2e-16
// absolutely, so what separates it from 1 keeps eps / (|λ| T) <= 1e-6 relative accuracy (the
// DC gain, D + C (I - Ad)^-1 Bd, is computed from that separation).
constexpr double kMinPoleStep = 1e6 * std::numeric_limits<double>::epsilon();

void check_resolution(const Request& r) {
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& p : r.law.poles())
    if (std::abs(p) > 0.0) slowest = std::min(slowest, std::abs(p));
  if (std::isfinite(slowest) && !(slowest * r.sample_period >= kMinPoleStep)) {
    throw std::invalid_argument(
        "--sample-period " + core::format_value(r.sample_period) +
        ": too short for the controller's slowest pole (|" +
        "p| = " + core::format_number(slowest, 6) +
        " rad/s): |p| T = " + core::format_number(slowest * r.sample_period, 3) + " < " +
        core::format_number(kMinPoleStep, 3) + ", the discrete pole would keep fewer than 6 " +
        "digits of its distance from 1; use T >= " +
        core::format_number(kMinPoleStep / slowest, 3) + " s");
  }
}

Request parse_request(const DiscretizeOptions& o) {
  require_option(!o.controller.empty(), "controller");
  require_option(o.sample_period.has_value(), "sample-period");
  Request r;
  r.options.method = o.method.value_or(lti::C2dMethod::kTustin);
  r.sample_period = *o.sample_period;
  if (o.prewarp) {
    r.options.prewarp_rad_s = checked_prewarp(*o.prewarp, o.method, r.sample_period);
  }
  // One grammar with simulate and analyze; improper controllers are refused there.
  const study::ControllerSpec spec = study::parse_controller_spec(o.controller, "--controller");
  r.controller = study::controller_transfer_function(spec, "--controller");
  r.law = *spec.law;
  check_resolution(r);
  return r;
}

void print_matrix(const char* name, const Eigen::MatrixXd& m) {
  std::cout << name << " =";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::cout << (i == 0 ? " [" : "      ");
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      std::cout << " " << std::setw(12) << core::format_number(m(i, j));
    std::cout << (i + 1 == m.rows() ? " ]" : "") << "\n";
  }
  if (m.rows() == 0) std::cout << " []\n";
}

void print_summary(const study::ControllerDiscretization& r) {
  const lti::DiscreteStateSpace& d = r.discrete;
  const double prewarp = r.options.prewarp_rad_s;
  std::cout << "controller  C(s) = " << r.controller.to_string() << " (" << r.spec
            << "), balanced realization, " << r.continuous.nstates() << " states\n"
            << "method      " << lti::to_string(r.options.method)
            << ", T = " << core::format_number(d.sample_period()) << " s"
            << (prewarp > 0.0 ? ", prewarp " + core::format_number(prewarp) + " rad/s"
                              : std::string())
            << "\n"
            << "discrete    " << d.nstates() << " states, " << (r.stable ? "stable" : "NOT stable")
            << " (largest |z| " << core::format_number(r.spectral_radius, 9) << ")\n"
            << "dcgain      " << core::format_number(r.dcgain) << " (continuous "
            << core::format_number(r.continuous_dcgain) << ")\n";
  print_matrix("  A", d.a());
  print_matrix("  B", d.b());
  print_matrix("  C", d.c());
  print_matrix("  D", d.d());
}

int run_discretize(const DiscretizeOptions& query, const OutputOptions& o) {
  const Request req = parse_request(query);
  const study::ControllerDiscretization r = study::discretize_controller(
      query.controller, req.controller, req.law, req.sample_period, req.options);
  // A result that lost what every method keeps is a numerical failure (exit 1), never printed
  // as if it were right.
  if (!r.ok) throw NumericalFailure(r.message);
  const nlohmann::json j = report::discretize_json(r);
  write_out_files(o.out, {{"discretize.json", j.dump(2) + "\n"}});
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(r);
  }
  return kExitOk;
}

}  // namespace

void register_discretize(CLI::App& app, std::function<int()>& run) {
  CLI::App* cmd = add_query_command<DiscretizeOptions>(
      app, run,
      {.name = "discretize",
       .description = "c2d of a controller in state space (balanced realization; zoh, foh, tustin "
                      "with optional prewarp, matched, backward-euler)",
       .files = "discretize.json (the --json document)"},
      discretize_fields(), run_discretize);
  add_renamed_flag(*cmd, "--method", "--discretization");
}

}  // namespace hevctl::cli
