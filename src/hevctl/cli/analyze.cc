// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/json_util.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/loop_analysis.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/report/atomic_file.h"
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

std::vector<std::complex<double>> sorted(std::vector<std::complex<double>> v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return v;
}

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

const char* step_status_name(lti::StepStatus s) {
  switch (s) {
    case lti::StepStatus::kOk:
      return "ok";
    case lti::StepStatus::kUnstable:
      return "unstable";
    case lti::StepStatus::kNotSettled:
      return "not-settled";
    case lti::StepStatus::kZeroFinalValue:
      return "zero-final-value";
  }
  return "unknown";
}

nlohmann::json to_json(const lti::LoopAnalysis& a) {
  using nlohmann::json;
  json j;
  j["plant"] = {
      {"tf", {{"num", a.plant.num().coefficients()}, {"den", a.plant.den().coefficients()}}},
      {"poles", complex_list(sorted(a.plant_poles))},
      {"dcgain", number(a.plant_dcgain)}};
  j["controller"] = {
      {"tf",
       {{"num", a.controller.num().coefficients()}, {"den", a.controller.den().coefficients()}}}};
  const auto& m = a.margins;
  const auto& s = a.step;
  j["loop"] = {{"stable", a.stable},
               {"closed_loop_poles", complex_list(sorted(a.closed_loop_poles))},
               {"margins",
                {{"gain_margin_db", number(m.gain_margin_db)},
                 {"gain_margin", number(m.gain_margin)},
                 {"phase_crossover_rad_s", number(m.phase_crossover)},
                 {"phase_margin_deg", number(m.phase_margin_deg)},
                 {"gain_crossover_rad_s", number(m.gain_crossover)},
                 {"stability_margin", number(m.stability_margin)},
                 {"stability_margin_rad_s", number(m.sm_frequency)},
                 {"all_phase_crossovers_rad_s", number_list(m.all_phase_crossovers)},
                 {"all_gain_margins", number_list(m.all_gain_margins)},
                 {"all_gain_crossovers_rad_s", number_list(m.all_gain_crossovers)},
                 {"all_phase_margins_deg", number_list(m.all_phase_margins_deg)}}},
               {"step",
                {{"rise_time_s", number(s.rise_time)},
                 {"settling_time_s", number(s.settling_time)},
                 {"overshoot_pct", number(s.overshoot)},
                 {"undershoot_pct", number(s.undershoot)},
                 {"settling_min", number(s.settling_min)},
                 {"settling_max", number(s.settling_max)},
                 {"peak", number(s.peak)},
                 {"peak_time_s", number(s.peak_time)},
                 {"final_value", number(s.final_value)},
                 {"status", step_status_name(s.status)},
                 {"message", s.message}}},
               {"hinf_norm",
                {{"S", number(a.hinf_s.value)},
                 {"T", number(a.hinf_t.value)},
                 {"S_peak_rad_s", number(a.hinf_s.peak_frequency)},
                 {"T_peak_rad_s", number(a.hinf_t.peak_frequency)}}},
               {"disk_margin",
                {{"alpha", number(a.disk_margin.alpha)},
                 {"frequency_rad_s", number(a.disk_margin.frequency_rad_s)},
                 {"gain_min", number(a.disk_margin.gain_min)},
                 {"gain_max", number(a.disk_margin.gain_max)},
                 {"phase_margin_deg", number(a.disk_margin.phase_margin_deg)},
                 {"skew", number(a.disk_margin.skew)}}},
               {"max_stable_gain", number(a.max_stable_gain)},
               {"max_gain_multiplier", number(a.max_gain_multiplier)}};
  j["conventions"] =
      "null = infinite or undefined (e.g. no phase crossover: gain margin infinite; monotone "
      "step: peak time infinite); margins as MATLAB margin; step as MATLAB stepinfo with crossings "
      "refined on the exact response; max_stable_gain = largest K with K*P stable on (0, K); "
      "max_gain_multiplier = largest k with k*C*P stable on (0, k); disk_margin as Seiler, "
      "Packard & Gahinet (2020) / MATLAB diskmargin: alpha = 1/||S + (skew-1)/2||inf, loop gains "
      "and phases in the disk of [gain_min, gain_max] and +-phase_margin_deg are tolerated "
      "(alpha 0, gains 1 for an unstable loop)";
  return j;
}

void print_summary(const lti::LoopAnalysis& a, std::ostream& os) {
  const auto& m = a.margins;
  const auto& s = a.step;
  os << "plant       P(s) = " << a.plant.to_string() << "\n"
     << "controller  C(s) = " << a.controller.to_string() << "\n"
     << "plant poles       " << poles_text(sorted(a.plant_poles)) << "\n"
     << "plant dcgain      " << fmt(a.plant_dcgain) << "\n"
     << "closed loop       " << (a.stable ? "stable" : "UNSTABLE") << "; poles "
     << poles_text(sorted(a.closed_loop_poles)) << "\n"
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

std::string step_csv(const lti::LoopAnalysis& a) {
  std::ostringstream os;
  os.precision(10);
  os << "t_s,y\n";
  if (!a.stable) return os.str();
  const lti::TimeResponse r = lti::step_response(lti::ss(a.closed_loop));
  for (Eigen::Index k = 0; k < r.t.size(); ++k) os << r.t(k) << "," << r.y(k, 0) << "\n";
  return os.str();
}

std::string bode_csv(const lti::LoopAnalysis& a) {
  std::ostringstream os;
  os.precision(10);
  const lti::Bode b = lti::bode(a.loop, lti::default_frequencies(a.loop, 1000));
  os << "omega_rad_s,magnitude_db,phase_deg\n";
  for (Eigen::Index k = 0; k < b.omega.size(); ++k)
    os << b.omega(k) << "," << b.magnitude_db(k) << "," << b.phase_deg(k) << "\n";
  return os.str();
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
    batch.add(dir / "step.csv", step_csv(a));
    batch.add(dir / "bode.csv", bode_csv(a));
    batch.commit();
  }
  if (o.json) {
    std::cout << to_json(a).dump(2) << "\n";
  } else {
    print_summary(a, std::cout);
  }
  if (!a.stable) {
    throw NumericalFailure("the closed loop is unstable (closed-loop poles " +
                           poles_text(sorted(a.closed_loop_poles)) + ")");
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
