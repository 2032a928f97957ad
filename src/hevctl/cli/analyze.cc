// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/cli/figure_options.h"
#include "hevctl/cli/query_command.h"
#include "hevctl/core/format.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/command_figures.h"
#include "hevctl/report/loop_analysis_output.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/loop_query.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

std::string poles_text(const std::vector<std::complex<double>>& poles) {
  std::string out;
  for (const auto& p : poles) {
    if (!out.empty()) out += ", ";
    out += core::format_number(p.real());
    if (p.imag() != 0.0)
      out += (p.imag() > 0 ? "+" : "-") + core::format_number(std::abs(p.imag())) + "j";
  }
  return out;
}

void print_summary(const lti::LoopAnalysis& a, std::ostream& os) {
  const auto& m = a.margins;
  const auto& s = a.step;
  os << "plant       P(s) = " << a.plant.to_string() << "\n"
     << "controller  C(s) = " << a.controller.to_string() << "\n"
     << "plant poles       " << poles_text(report::sorted_poles(a.plant_poles)) << "\n"
     << "plant dcgain      " << core::format_number(a.plant_dcgain) << "\n"
     << "closed loop       " << (a.stable ? "stable" : "UNSTABLE") << "; poles "
     << poles_text(report::sorted_poles(a.closed_loop_poles)) << "\n"
     << "gain margin       " << core::format_number(m.gain_margin_db, 6, " dB") << " ("
     << core::format_number(m.gain_margin) << ") at "
     << core::format_number(m.phase_crossover, 6, " rad/s") << "\n"
     << "phase margin      " << core::format_number(m.phase_margin_deg, 6, " deg") << " at "
     << core::format_number(m.gain_crossover, 6, " rad/s") << "\n"
     << "step response     ";
  if (s.status == lti::StepStatus::kOk) {
    os << "rise " << core::format_number(s.rise_time, 6, " s") << ", settling (2 %) "
       << core::format_number(s.settling_time, 6, " s") << ", overshoot "
       << core::format_number(s.overshoot, 6, " %") << ", peak " << core::format_number(s.peak)
       << " at " << core::format_number(s.peak_time, 6, " s") << ", final "
       << core::format_number(s.final_value) << "\n";
  } else {
    os << s.message << "\n";
  }
  const auto& dm = a.disk_margin;
  os << "disk margin       ";
  if (dm.closed_loop_stable) {
    os << "alpha " << core::format_number(dm.alpha) << " (skew " << core::format_number(dm.skew)
       << ") at " << core::format_number(dm.frequency_rad_s, 6, " rad/s") << ": gain ["
       << core::format_number(dm.gain_min) << ", " << core::format_number(dm.gain_max)
       << "], phase +-" << core::format_number(dm.phase_margin_deg, 6, " deg") << "\n";
  } else {
    os << "none (" << dm.message << ")\n";
  }
  os << "H-inf norms       ||S|| = " << core::format_number(a.hinf_s.value)
     << ", ||T|| = " << core::format_number(a.hinf_t.value) << "\n"
     << "max stable gain   " << core::format_number(a.max_stable_gain)
     << " (proportional K on the plant); loop gain multiplier "
     << core::format_number(a.max_gain_multiplier) << "\n";
}

// `q` is set by its fields' flags (study::loop_query_fields), then --config.
int run_analyze(const study::LoopQuery& q, const OutputOptions& o) {
  if (q.plant.empty()) throw std::invalid_argument("--plant is required (or plant in --config)");
  const lti::TransferFunction plant = study::resolve_system(q.plant, "--plant");
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(q.controller, "--controller"), "--controller");
  study::loop_query_fields().check(q);
  const bool draw = figures_wanted(o.out, o.no_figures);
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const lti::LoopAnalysis a = lti::analyze_loop(plant, controller, q.skew);
  if (!o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    const study::LoopResponses responses = study::loop_responses(a);
    batch.add(dir / "step.csv", report::loop_step_csv(responses));
    batch.add(dir / "bode.csv", report::loop_bode_csv(responses));
    if (draw) write_figures(study::loop_analysis_figures(a), o.out, "hevctl analyze");
    batch.commit();
  }
  if (o.json) {
    std::cout << report::loop_analysis_json(a).dump(2) << "\n";
  } else {
    print_summary(a, std::cout);
  }
  if (!a.stable) {
    throw NumericalFailure("the closed loop is unstable (closed-loop poles " +
                           poles_text(report::sorted_poles(a.closed_loop_poles)) + ")");
  }
  // A stable loop whose step response does not settle within any horizon step_info tries
  // (poles practically on the imaginary axis) has no step characteristics to report.
  if (a.step.status == lti::StepStatus::kNotSettled) {
    throw NumericalFailure("step response: " + a.step.message);
  }
  // A crossover or peak search that did not converge leaves its margin NaN: say so, exit 1.
  if (!a.margins.ok) throw NumericalFailure("stability margins: " + a.margins.message);
  if (!a.hinf_s.ok || !a.hinf_t.ok) {
    throw NumericalFailure("H-inf norm computation failed: " + a.hinf_s.message + " " +
                           a.hinf_t.message);
  }
  return kExitOk;
}

}  // namespace

void register_analyze(CLI::App& app, std::function<int()>& run) {
  add_query_command<study::LoopQuery>(
      app, run,
      {.name = "analyze",
       .description = "Margins, step info, poles and H-inf norms of the unity-feedback loop C*P",
       .files = "step.csv, bode.csv and the figures (fig-step, fig-bode, fig-nyquist, "
                "figures.html)",
       .figures = Figures::kUnlessNoFigures},
      study::loop_query_fields(), run_analyze);
}

}  // namespace hevctl::cli
