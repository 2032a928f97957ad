// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl hinf`: mixed-sensitivity H-infinity synthesis of Section 5.1 (eqs 52-56), either the
// emulation of the legacy MATLAB hinfopt (bisection on the scaling vartheta of eq 54, the
// paper's "iteration 7 out of 9") or a plain gamma bisection (mixsyn), with the independent
// certificate of the controller and the paper's own eq (56) controller certified in the same
// loop (docs/hinf.md).
#include "hevctl/robust/hinf.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/query_command.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/hinf_output.h"
#include "hevctl/report/json_util.h"
#include "hevctl/study/hinf_design.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

void print_summary(std::ostream& os, const study::HinfProblem& p, const study::HinfDesign& r,
                   const std::vector<std::string>& z_names, const study::PaperHinfCheck& paper) {
  auto weight_text = [](const std::optional<lti::TransferFunction>& w) {
    return w ? w->to_string() : std::string("none");
  };
  os << "plant       G(s) = " << p.g.to_string() << " (" << p.plant_spec << ")\n"
     << "weights     W1 = " << weight_text(p.weights.w1) << ", W2 = " << weight_text(p.weights.w2)
     << ", W3 = " << weight_text(p.weights.w3) << "\n";
  if (p.method == study::HinfMethod::kHinfopt) {
    os << "method      hinfopt (legacy MATLAB): bisection on vartheta in ["
       << core::format_number(p.hinfopt.vartheta_min) << ", "
       << core::format_number(p.hinfopt.vartheta_max)
       << "] from the top, ||vartheta M||inf <= 1 at gamma = 1, tol " << core::format_number(p.tol)
       << "\n";
    if (!r.trace.empty()) os << "  iter  vartheta      1/vartheta    feasible  verdict\n";
  } else {
    os << "method      bisection on gamma (mixsyn), stop when (hi - lo) <= "
       << core::format_number(p.tol) << " hi\n";
    if (!r.trace.empty()) os << "  iter  gamma         feasible  verdict\n";
  }
  for (const study::HinfTraceRow& t : r.trace) {
    char buf[160];
    if (p.method == study::HinfMethod::kHinfopt) {
      std::snprintf(buf, sizeof buf, "  %4d  %-12s  %-12s  %-8s  ", t.iteration,
                    core::format_number(t.value, 8).c_str(),
                    core::format_number(1.0 / t.value, 8).c_str(), t.feasible ? "yes" : "no");
    } else {
      std::snprintf(buf, sizeof buf, "  %4d  %-12s  %-8s  ", t.iteration,
                    core::format_number(t.value, 8).c_str(), t.feasible ? "yes" : "no");
    }
    os << buf << robust::to_string(t.info) << (t.iteration == r.best_iteration ? "  <- best" : "")
       << "\n";
  }
  if (r.status != robust::HinfStatus::kOk) {
    os << "result      " << robust::to_string(r.status) << ": " << r.message << "\n";
    return;
  }
  if (p.method == study::HinfMethod::kHinfopt) {
    os << "best        iteration " << r.best_iteration << " of " << r.trace.size()
       << ": vartheta = " << core::format_number(r.scaling, 8)
       << ", gamma = 1/vartheta = " << core::format_number(r.gamma) << "\n";
  } else {
    os << "best        gamma = " << core::format_number(r.gamma, 8) << " (iteration "
       << r.best_iteration << " of " << r.trace.size() << ")\n";
  }
  const robust::HinfCertificate& c = r.certificate;
  os << "certificate closed loop " << (c.closed_loop_stable ? "stable" : "UNSTABLE")
     << " (spectral abscissa " << core::format_number(c.spectral_abscissa)
     << "); ||M||inf = " << core::format_number(c.closed_loop_norm, 8)
     << (c.closed_loop_norm <= r.gamma * (1.0 + study::kHinfCertificateSlack) ? " <= " : " > ")
     << "gamma = " << core::format_number(r.gamma, 8) << "\n           ";
  for (std::size_t i = 0; i < z_names.size() && i < c.channel_norms.size(); ++i)
    os << " ||" << z_names[i] << "|| = " << core::format_number(c.channel_norms[i]);
  os << "\n";
  os << "controller  K(s) = " << lti::tf(r.controller).to_string() << " (order "
     << r.controller.nstates() << ")\n";
  os << "paper       vartheta " << core::format_number(paper.vartheta) << ", iteration "
     << paper.iteration << " of " << paper.iterations << ", controller order "
     << paper.controller_order << "; eq (56) in the loop of eqs (28), (55): "
     << (paper.eq56.closed_loop_stable ? "" : "UNSTABLE, ")
     << "||M||inf = " << core::format_number(paper.eq56.closed_loop_norm)
     << " (claimed 1/vartheta = " << core::format_number(1.0 / paper.vartheta) << ")\n";
  os << "timing      synthesis " << core::format_number(1e3 * r.elapsed_s, 3) << " ms, certificate "
     << core::format_number(1e3 * r.certify_elapsed_s, 3) << " ms\n";
}

// `query` is set by its fields' flags (study::hinf_query_fields), then --config.
int run_hinf(const study::HinfQuery& query, const OutputOptions& o) {
  const study::HinfProblem p = study::hinf_problem(query);
  // augw validates the weights (all none, improper W3 G) before any output is prepared.
  const std::vector<std::string> z_names = robust::augw(p.g, p.weights).z_names;
  const bool draw = figures_wanted(o.out, o.no_figures);
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const study::HinfDesign r = study::synthesize(p);
  const study::PaperHinfCheck paper = study::paper_hinf_check();
  nlohmann::json j = report::hinf_json(p, r, z_names, paper);
  if (r.status == robust::HinfStatus::kOk && !o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    batch.add(dir / "controller.json", j.dump(2) + "\n");
    batch.add(dir / "iterations.csv", report::hinf_iterations_csv(p, r));
    batch.add(dir / "timings.json", report::timings_json({{"synthesis", r.elapsed_s},
                                                          {"certificate", r.certify_elapsed_s}}));
    if (draw) write_figures(study::hinf_figures(p, r), o.out, "hevctl hinf");
    batch.commit();
  }
  if (o.json) {
    j["elapsed_s"] = r.elapsed_s;
    j["certify_elapsed_s"] = r.certify_elapsed_s;
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(std::cout, p, r, z_names, paper);
  }
  if (r.status != robust::HinfStatus::kOk) throw NumericalFailure(r.message);
  return kExitOk;
}

}  // namespace

void register_hinf(CLI::App& app, std::function<int()>& run) {
  add_query_command<study::HinfQuery>(
      app, run,
      {.name = "hinf",
       .description = "Mixed-sensitivity H-inf synthesis min ||[W1 S; W2 K S; W3 T]||inf (Section "
                      "5.1): legacy hinfopt emulation or gamma bisection, with an independent "
                      "certificate; exit 1 when an assumption fails or no controller is found",
       .files = "controller.json, iterations.csv, timings.json and the figures (fig-hinf-sigma, "
                "fig-hinf-iterations, figures.html)",
       .figures = Figures::kUnlessNoFigures},
      study::hinf_query_fields(), run_hinf);
}

}  // namespace hevctl::cli
