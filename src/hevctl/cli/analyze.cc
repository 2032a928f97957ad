// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/report/atomic_file.h"
#include "hevctl/report/loop_analysis_output.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

struct AnalyzeOptions {
  std::string plant;
  std::string controller = "gain:1";
  std::string skew = "0";
  bool json = false;
  std::string out;
};

std::string fmt(double x, const char* unit = "") {
  if (std::isnan(x)) return "undefined";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g%s", x, unit);
  return buf;
}

std::string poles_text(const std::vector<std::complex<double>>& poles) {
  std::string out;
  for (const auto& p : poles) {
    if (!out.empty()) out += ", ";
    out += fmt(p.real());
    if (p.imag() != 0.0) out += (p.imag() > 0 ? "+" : "-") + fmt(std::abs(p.imag())) + "j";
  }
  return out;
}

void print_summary(const lti::LoopAnalysis& a, std::ostream& os) {
  const auto& m = a.margins;
  const auto& s = a.step;
  os << "plant       P(s) = " << a.plant.to_string() << "\n"
     << "controller  C(s) = " << a.controller.to_string() << "\n"
     << "plant poles       " << poles_text(report::sorted_poles(a.plant_poles)) << "\n"
     << "plant dcgain      " << fmt(a.plant_dcgain) << "\n"
     << "closed loop       " << (a.stable ? "stable" : "UNSTABLE") << "; poles "
     << poles_text(report::sorted_poles(a.closed_loop_poles)) << "\n"
     << "gain margin       " << fmt(m.gain_margin_db, " dB") << " (" << fmt(m.gain_margin)
     << ") at " << fmt(m.phase_crossover, " rad/s") << "\n"
     << "phase margin      " << fmt(m.phase_margin_deg, " deg") << " at "
     << fmt(m.gain_crossover, " rad/s") << "\n"
     << "step response     ";
  if (s.status == lti::StepStatus::kOk) {
    os << "rise " << fmt(s.rise_time, " s") << ", settling (2 %) " << fmt(s.settling_time, " s")
       << ", overshoot " << fmt(s.overshoot, " %") << ", peak " << fmt(s.peak) << " at "
       << fmt(s.peak_time, " s") << ", final " << fmt(s.final_value) << "\n";
  } else {
    os << s.message << "\n";
  }
  const auto& dm = a.disk_margin;
  os << "disk margin       ";
  if (dm.closed_loop_stable) {
    os << "alpha " << fmt(dm.alpha) << " (skew " << fmt(dm.skew) << ") at "
       << fmt(dm.frequency_rad_s, " rad/s") << ": gain [" << fmt(dm.gain_min) << ", "
       << fmt(dm.gain_max) << "], phase +-" << fmt(dm.phase_margin_deg, " deg") << "\n";
  } else {
    os << "none (" << dm.message << ")\n";
  }
  os << "H-inf norms       ||S|| = " << fmt(a.hinf_s.value) << ", ||T|| = " << fmt(a.hinf_t.value)
     << "\n"
     << "max stable gain   " << fmt(a.max_stable_gain)
     << " (proportional K on the plant); loop gain multiplier " << fmt(a.max_gain_multiplier)
     << "\n";
}

int run_analyze(const AnalyzeOptions& o) {
  const lti::TransferFunction plant = study::resolve_system(o.plant, "--plant");
  const lti::TransferFunction controller = study::controller_transfer_function(
      study::parse_controller_spec(o.controller, "--controller"), "--controller");
  const std::optional<double> skew = study::finite_number(o.skew);
  if (!skew) throw std::invalid_argument("--skew '" + o.skew + "': not a finite number");
  if (!o.out.empty()) report::prepare_output_directory(o.out);
  const lti::LoopAnalysis a = lti::analyze_loop(plant, controller, *skew);
  if (!o.out.empty()) {
    report::FileBatch batch;
    const std::filesystem::path dir(o.out);
    batch.add(dir / "step.csv", report::loop_step_csv(a));
    batch.add(dir / "bode.csv", report::loop_bode_csv(a));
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
  if (!a.hinf_s.ok || !a.hinf_t.ok) {
    throw NumericalFailure("H-inf norm computation failed: " + a.hinf_s.message + " " +
                           a.hinf_t.message);
  }
  return kExitOk;
}

}  // namespace

void register_analyze(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Margins, step info, poles and H-inf norms of the unity-feedback loop C*P");
  cmd->add_option("--plant", options->plant,
                  "plant: paper:G_N|G_L|G_U|G_ETCS|G_vehicle, gain:K, or a transfer function "
                  "string such as \"2/(s^2+s+0.01)\"")
      ->required();
  cmd->add_option("--controller", options->controller,
                  "controller: paper:C_hinf, gain:K, or a transfer function string")
      ->capture_default_str();
  cmd->add_option(
         "--skew", options->skew,
         "skew sigma of the disk margin (finite): 0 balanced; > 0 allows more gain increase "
         "(1: alpha = 1/||S||inf), < 0 more gain decrease (-1: alpha = 1/||T||inf)")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "machine-readable JSON on stdout");
  cmd->add_option("--out", options->out, "write step.csv and bode.csv under this directory");
  cmd->callback([options, &run] { run = [options] { return run_analyze(*options); }; });
}

}  // namespace hevctl::cli
