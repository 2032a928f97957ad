// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl kharitonov`: interval-polynomial robust stability (Kharitonov, eq 58), the paper's
// fifth-order λ-margin (eqs 59-60, printed and corrected), the largest robust proportional gain,
// and the 16-plant / 32-segment generalized Kharitonov test for a dynamic controller.
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/kharitonov_output.h"
#include "hevctl/study/kharitonov_study.h"

namespace hevctl::cli {

namespace {

struct KharitonovOptions {
  study::KharitonovQuery query;
  // The flags' text, parsed into query by typed_query (text ends here).
  std::string paper_case;
  std::string lower;
  std::string upper;
  std::string plant;
  std::string controller;
  OutputOptions output;
};

study::KharitonovQuery typed_query(const KharitonovOptions& o) {
  study::KharitonovQuery q = o.query;
  if (!o.paper_case.empty()) q.paper_case = study::parse_kharitonov_case(o.paper_case);
  if (!o.lower.empty()) q.lower = study::parse_coefficients(o.lower, "lower");
  if (!o.upper.empty()) q.upper = study::parse_coefficients(o.upper, "upper");
  if (!o.plant.empty()) q.plant = study::parse_kharitonov_plant(o.plant);
  if (!o.controller.empty()) q.controller = study::parse_controller_spec(o.controller);
  return q;
}

int run_kharitonov(const KharitonovOptions& o) {
  const study::KharitonovStudy st = study::kharitonov_study(typed_query(o));
  const report::KharitonovDocuments d = report::kharitonov_documents(st);
  // Every input is valid by now (and gnuplot there when it draws): only then --out.
  const OutputOptions& out = o.output;
  const bool draw = figures_wanted(out.out, out.no_figures);
  if (!out.out.empty()) {
    report::prepare_output_directory(out.out);
    report::FileBatch batch;
    batch.add(std::filesystem::path(out.out) / "kharitonov.json", d.json.dump(2) + "\n");
    if (draw) write_figures(study::kharitonov_figures(st), out.out, "hevctl kharitonov");
    batch.commit();
  }
  if (out.json) {
    std::cout << d.json.dump(2) << "\n";
  } else {
    std::cout << d.text;
  }
  if (!st.robustly_stable) {
    throw NumericalFailure(
        "the interval family is not robustly stable (not Hurwitz: " + st.failing + ")");
  }
  return kExitOk;
}

}  // namespace

void register_kharitonov(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, options] = add_command<KharitonovOptions>(
      app, run, "kharitonov",
      "Interval-polynomial robust stability (Kharitonov), the paper's lambda margin (eqs 59-60) "
      "and robust gains; exit 1 when the family is not robustly stable",
      run_kharitonov);
  cmd.add_option("--case", options.paper_case,
                 "a case of the paper's Sec. 5.3: paper:1 (eq 63), paper:2 (eq 65), paper:3 "
                 "(eq 67)");
  cmd.add_option("--lower", options.lower, "lower coefficient bounds a_n,...,a_0");
  cmd.add_option("--upper", options.upper, "upper coefficient bounds a_n,...,a_0");
  cmd.add_option("--plant", options.plant,
                 "interval plant: paper:G_interval (eq 61), or a fixed plant (paper:G_N, "
                 "transfer function string)");
  cmd.add_option("--controller", options.controller,
                 "controller with --plant: gain:K (default gain:1), paper:C_hinf, or a transfer "
                 "function string (dynamic: 16-plant/segment test)");
  cmd.add_flag("--max-gain", options.query.max_gain,
               "largest robust proportional gain for the interval plant (bisection + exact)");
  cmd.add_option("--sweep-points", options.query.sweep_points,
                 "lambda grid points of the segment cross-check (dynamic controller)")
      ->capture_default_str();
  add_output_options(cmd, options.output,
                     "kharitonov.json (the --json document; also when the family is not robustly "
                     "stable) and the figure (fig-value-sets, figures.html)",
                     Figures::kUnlessNoFigures);
}

}  // namespace hevctl::cli
