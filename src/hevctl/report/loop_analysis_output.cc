// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/loop_analysis_output.h"

#include <algorithm>
#include <sstream>

#include "hevctl/lti/frequency.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/report/json_util.h"

namespace hevctl::report {

std::vector<std::complex<double>> sorted_poles(std::vector<std::complex<double>> poles) {
  std::sort(poles.begin(), poles.end(), [](const auto& a, const auto& b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return poles;
}

nlohmann::json loop_analysis_json(const lti::LoopAnalysis& a) {
  using nlohmann::json;
  json j;
  j["plant"] = {
      {"tf", {{"num", a.plant.num().coefficients()}, {"den", a.plant.den().coefficients()}}},
      {"poles", complex_list(sorted_poles(a.plant_poles))},
      {"dcgain", number(a.plant_dcgain)}};
  j["controller"] = {
      {"tf",
       {{"num", a.controller.num().coefficients()}, {"den", a.controller.den().coefficients()}}}};
  const auto& m = a.margins;
  const auto& s = a.step;
  j["loop"] = {{"stable", a.stable},
               {"closed_loop_poles", complex_list(sorted_poles(a.closed_loop_poles))},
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
                 {"all_phase_margins_deg", number_list(m.all_phase_margins_deg)},
                 {"status", m.ok ? "ok" : "solver_failure"},
                 {"message", m.message}}},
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
                 {"status", std::string(lti::to_string(s.status))},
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

std::string loop_step_csv(const study::LoopResponses& r) {
  std::ostringstream os;
  os.precision(10);
  os << "t_s,y\n";
  if (!r.step) return os.str();
  for (Eigen::Index k = 0; k < r.step->t.size(); ++k)
    os << r.step->t(k) << "," << r.step->y(k, 0) << "\n";
  return os.str();
}

std::string loop_bode_csv(const study::LoopResponses& r) {
  std::ostringstream os;
  os.precision(10);
  const lti::Bode& b = r.bode;
  os << "omega_rad_s,magnitude_db,phase_deg\n";
  for (Eigen::Index k = 0; k < b.omega.size(); ++k)
    os << b.omega(k) << "," << b.magnitude_db(k) << "," << b.phase_deg(k) << "\n";
  return os.str();
}

}  // namespace hevctl::report
