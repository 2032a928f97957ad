// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study of `hevctl kharitonov`: one interval-polynomial problem (a case of the paper's Sec.
// 5.3, explicit coefficient bounds, or an interval plant with a controller) and everything the
// command computes on it: Kharitonov's theorem (eq 58), the fifth-order lambda margin (eqs
// 59-60, printed and corrected), the generalized 16-plant/32-segment test for a dynamic
// controller, and the largest robust proportional gain. Data only; report formats it.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/lti/transfer_function.h"
#include "hevctl/robust/interval_plant.h"
#include "hevctl/robust/interval_polynomial.h"
#include "hevctl/robust/lambda_margin.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/kharitonov_cases.h"

namespace hevctl::study {

/// An interval plant as named by `--plant`: the paper's eq (61) or a fixed plant as a
/// degenerate interval plant.
struct KharitonovPlant {
  robust::IntervalPlant plant;
  bool paper_interval = false;  ///< paper:G_interval (eq 61)
};

/// What to analyse, typed: exactly one of `paper_case` (1, 2 or 3: the paper's Sec. 5.3),
/// `lower`/`upper` (coefficient bounds a_n,...,a_0), `plant` (with `controller`, default
/// gain:1). The edges parse text into it (parse_kharitonov_case, parse_coefficients,
/// parse_kharitonov_plant, parse_controller_spec) or build it from objects (Python).
struct KharitonovQuery {
  std::optional<int> paper_case;
  std::optional<std::vector<double>> lower;
  std::optional<std::vector<double>> upper;
  std::optional<KharitonovPlant> plant;
  std::optional<ControllerSpec> controller;
  bool max_gain = false;   ///< also the largest robust proportional gain
  int sweep_points = 101;  ///< lambda grid of the segment cross-check (>= 2)
};

/// `--case`: paper:1 | paper:2 | paper:3. Throws core::OptionError for key "case".
int parse_kharitonov_case(std::string_view text);
/// A coefficient list a_n,...,a_0 of finite numbers. Throws core::OptionError for `key`.
std::vector<double> parse_coefficients(std::string_view text, std::string_view key);
/// `--plant`: paper:G_interval or a fixed plant spec (resolve_system's grammar). Throws
/// std::invalid_argument naming --plant.
KharitonovPlant parse_kharitonov_plant(std::string_view text);

/// The problem after resolution.
struct KharitonovProblem {
  std::string source;    ///< "paper:2", "intervals", "plant"
  std::string equation;  ///< of the characteristic polynomial, when the paper has one
  std::string plant_equation;
  std::optional<KharitonovCase> paper_case;
  std::optional<robust::IntervalPlant> plant;
  std::optional<lti::TransferFunction> controller;
  std::optional<double> gain;  ///< proportional controller
  std::optional<robust::IntervalPolynomial> characteristic;
};

/// Resolves a query; std::invalid_argument naming the option for bad input.
KharitonovProblem kharitonov_problem(const KharitonovQuery& query);

/// Everything computed on a problem.
struct KharitonovStudy {
  KharitonovProblem problem;
  bool max_gain_requested = false;
  /// Kharitonov's theorem on the characteristic interval polynomial (when there is one).
  std::optional<robust::KharitonovAnalysis> analysis;
  /// Fifth-order characteristic polynomials: eqs (59)-(60) as printed and corrected.
  std::optional<robust::LambdaMargin> lambda_printed;
  std::optional<robust::LambdaMargin> lambda_corrected;
  /// Interval plant with a dynamic controller: 16 vertices and 32 segments.
  std::optional<robust::GeneralizedKharitonovAnalysis> generalized;
  std::optional<robust::MaxRobustGain> max_gain;
  /// The verdict, and the polynomials that fail it ("p1, p3", "D1_N2", ...).
  bool robustly_stable = false;
  std::string failing;
};

KharitonovStudy kharitonov_study(const KharitonovQuery& query);

}  // namespace hevctl::study
