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
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

using report::complex_list;
using report::matrix_json;
using report::number;
using report::number_list;

namespace {

struct DiscretizeOptions {
  std::string controller;
  std::string sample_period;
  std::string method = "tustin";
  std::string prewarp;  // empty: none
  bool json = false;
};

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

void check_resolution(const DiscretizeOptions& o, const Request& r) {
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& p : r.law.poles())
    if (std::abs(p) > 0.0) slowest = std::min(slowest, std::abs(p));
  if (std::isfinite(slowest) && !(slowest * r.sample_period >= kMinPoleStep)) {
    throw std::invalid_argument(
        "--sample-period " + o.sample_period + ": too short for the controller's slowest pole (|" +
        "p| = " + core::format_number(slowest, 6) +
        " rad/s): |p| T = " + core::format_number(slowest * r.sample_period, 3) + " < " +
        core::format_number(kMinPoleStep, 3) + ", the discrete pole would keep fewer than 6 " +
        "digits of its distance from 1; use T >= " +
        core::format_number(kMinPoleStep / slowest, 3) + " s");
  }
}

// The discrete system must keep what every method keeps exactly: the DC gain (z = 1 is s = 0
// in zoh, foh, tustin, matched and backward Euler) and, for a stable controller, stability
// (each maps the open left half-plane into the unit disk). A result that does not is a
// numerical failure (exit 1), never printed as if it were right.
void verify_discretization(const lti::StateSpace& continuous, const lti::DiscreteStateSpace& d) {
  const double dc_c = continuous.dcgain()(0, 0);
  const double dc_d = d.dcgain()(0, 0);
  // Relative to the terms the DC gain is the difference of, D and C A^-1 B (the H-inf
  // controller's 7.7e-5 is 0.23 - 0.2299...): their rounding is not the method's error.
  const double d_c = continuous.d()(0, 0);
  const double d_d = d.d()(0, 0);
  const double scale = std::max({std::abs(dc_c), std::abs(d_c) + std::abs(d_c - dc_c),
                                 std::abs(d_d) + std::abs(d_d - dc_d), 1e-300});
  if (std::isfinite(dc_c) && !(std::abs(dc_d - dc_c) <= 1e-6 * scale)) {
    throw NumericalFailure("the discrete DC gain " + core::format_number(dc_d) +
                           " differs from the continuous " + core::format_number(dc_c) +
                           " (every method keeps it): the discretization lost its accuracy");
  }
  if (continuous.is_stable() && !d.is_stable()) {
    throw NumericalFailure(
        "the controller is stable but its discretization has a pole on or outside the unit "
        "circle (every method maps the left half-plane inside it): the discretization lost its "
        "accuracy");
  }
}

Request parse_request(const DiscretizeOptions& o) {
  Request r;
  r.options.method = lti::parse_c2d_method(o.method);
  const std::optional<double> t = study::finite_number(o.sample_period);
  if (!t || !(*t > 0.0)) {
    throw std::invalid_argument("--sample-period '" + o.sample_period +
                                "': must be a finite number of seconds > 0");
  }
  r.sample_period = *t;
  if (!o.prewarp.empty()) {
    if (r.options.method != lti::C2dMethod::kTustin) {
      throw std::invalid_argument("--prewarp " + o.prewarp +
                                  ": prewarping needs --method tustin, not " + o.method);
    }
    const std::optional<double> w = study::finite_number(o.prewarp);
    const double nyquist = std::numbers::pi / r.sample_period;
    if (!w || !(*w > 0.0) || !(*w < nyquist)) {
      throw std::invalid_argument("--prewarp '" + o.prewarp + "': must be in (0, pi/T) = (0, " +
                                  core::format_number(nyquist, 9) + ") rad/s for --sample-period " +
                                  o.sample_period);
    }
    r.options.prewarp_rad_s = *w;
  }
  // One grammar with simulate and analyze; improper controllers are refused there.
  const study::ControllerSpec spec = study::parse_controller_spec(o.controller, "--controller");
  r.controller = study::controller_transfer_function(spec, "--controller");
  r.law = *spec.law;
  check_resolution(o, r);
  return r;
}

int run_discretize(const DiscretizeOptions& o) {
  const Request req = parse_request(o);
  const lti::StateSpace& continuous = req.law;
  const lti::DiscreteStateSpace d = lti::c2d(continuous, req.sample_period, req.options);
  verify_discretization(continuous, d);
  const double dcgain = d.dcgain()(0, 0);
  const double continuous_dcgain = continuous.dcgain()(0, 0);
  const auto poles = d.poles();
  const bool stable = d.is_stable();
  const std::string method(lti::to_string(req.options.method));
  if (o.json) {
    nlohmann::json j;
    j["controller"] = {
        {"spec", o.controller},
        {"num", number_list(req.controller.num().coefficients())},
        {"den", number_list(req.controller.den().coefficients())},
        {"realization", o.controller.ends_with(".json") ? "from the file" : "balanced"}};
    j["ss"] = {{"a", matrix_json(d.a())},
               {"b", matrix_json(d.b())},
               {"c", matrix_json(d.c())},
               {"d", matrix_json(d.d())}};
    j["nstates"] = d.nstates();
    j["sample_period"] = d.sample_period();
    j["method"] = method;
    j["prewarp_rad_s"] =
        req.options.prewarp_rad_s > 0.0 ? nlohmann::json(req.options.prewarp_rad_s) : nullptr;
    j["dcgain"] = number(dcgain);
    j["continuous_dcgain"] = number(continuous_dcgain);
    j["poles"] = complex_list(poles);
    j["stable"] = stable;
    j["conventions"] =
        "x[k+1] = a x[k] + b u[k], y[k] = c x[k] + d u[k] at sample_period (s); matrices as "
        "arrays of rows; poles as [re, im] (eigenvalues of a); stable = every |pole| < 1; "
        "dcgain = d + c (I - a)^-1 b; null = infinite or undefined";
    std::cout << j.dump(2) << "\n";
  } else {
    double radius = 0.0;
    for (const auto& z : poles) radius = std::max(radius, std::abs(z));
    std::cout << "controller  C(s) = " << req.controller.to_string() << " (" << o.controller
              << "), balanced realization, " << continuous.nstates() << " states\n"
              << "method      " << method << ", T = " << core::format_number(d.sample_period())
              << " s"
              << (req.options.prewarp_rad_s > 0.0
                      ? ", prewarp " + core::format_number(req.options.prewarp_rad_s) + " rad/s"
                      : std::string())
              << "\n"
              << "discrete    " << d.nstates() << " states, " << (stable ? "stable" : "NOT stable")
              << " (largest |z| " << core::format_number(radius, 9) << ")\n"
              << "dcgain      " << core::format_number(dcgain) << " (continuous "
              << core::format_number(continuous_dcgain) << ")\n";
    auto print = [](const char* name, const Eigen::MatrixXd& m) {
      std::cout << name << " =";
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        std::cout << (i == 0 ? " [" : "      ");
        for (Eigen::Index j = 0; j < m.cols(); ++j)
          std::cout << " " << std::setw(12) << core::format_number(m(i, j));
        std::cout << (i + 1 == m.rows() ? " ]" : "") << "\n";
      }
      if (m.rows() == 0) std::cout << " []\n";
    };
    print("  A", d.a());
    print("  B", d.b());
    print("  C", d.c());
    print("  D", d.d());
  }
  return kExitOk;
}

}  // namespace

void register_discretize(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<DiscretizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "discretize",
      "c2d of a controller in state space (balanced realization; zoh, foh, tustin with optional "
      "prewarp, matched, backward-euler)");
  cmd->add_option("--controller", options->controller,
                  "controller: paper:C_hinf, gain:K, or a transfer function string")
      ->required();
  cmd->add_option("--sample-period", options->sample_period, "sample period T in seconds (> 0)")
      ->required();
  cmd->add_option("--method", options->method, "zoh | foh | tustin | matched | backward-euler")
      ->capture_default_str();
  cmd->add_option("--prewarp", options->prewarp,
                  "tustin only: match the continuous response exactly at this frequency "
                  "(rad/s, 0 < W < pi/T)");
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->callback([options, &run] { run = [options] { return run_discretize(*options); }; });
}

}  // namespace hevctl::cli
