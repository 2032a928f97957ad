// SPDX-License-Identifier: GPL-3.0-or-later
// Every loop in tools/reference/analyze_reference.json (GNU Octave 7.3 + control 3.4, script
// tools/reference/analyze_reference.m) analysed by hevctl and compared number by number.
// Octave's values carry ~1e-10 relative accuracy (the script's two-grid estimates), so the
// tolerances below are 1e-7 relative, far inside the 4 significant digits the issue asks for.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hevctl/lti/loop_analysis.h"
#include "hevctl/test_support/source_tree.h"
#include "hevctl/test_support/test_name.h"

namespace hevctl::lti {
namespace {

using nlohmann::json;

const json& reference() {
  return test_support::reference_json("tools/reference/analyze_reference.json");
}

double value(const json& j) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "Inf") return std::numeric_limits<double>::infinity();
    if (s == "-Inf") return -std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::quiet_NaN();
  }
  return j.get<double>();
}

std::vector<double> coefficients(const json& j) {
  if (j.is_number()) return {j.get<double>()};
  return j.get<std::vector<double>>();
}

TransferFunction tf_of(const json& j) {
  return {Polynomial(coefficients(j.at("num"))), Polynomial(coefficients(j.at("den")))};
}

void expect_close(double ours, double theirs, double rel, const std::string& what) {
  if (std::isnan(theirs)) {
    EXPECT_TRUE(std::isnan(ours)) << what << ": ours " << ours << ", Octave NaN";
  } else if (std::isinf(theirs)) {
    EXPECT_EQ(ours, theirs) << what;
  } else {
    EXPECT_NEAR(ours, theirs, rel * std::max(std::abs(theirs), 1e-12)) << what;
  }
}

class OctaveLoop : public ::testing::TestWithParam<int> {};

TEST_P(OctaveLoop, MatchesOctave) {
  const json& loop = reference().at("loops").at(static_cast<std::size_t>(GetParam()));
  const std::string name = loop.at("name").get<std::string>();
  SCOPED_TRACE(name);
  const LoopAnalysis a = analyze_loop(tf_of(loop.at("plant")), tf_of(loop.at("controller")));
  EXPECT_EQ(a.stable, loop.at("stable").get<bool>());
  expect_close(a.plant_dcgain, value(loop.at("plant_dcgain")), 1e-9, "plant dcgain");

  // Margins with MATLAB's conventions (Octave's raw margin() differs for missing and unstable
  // cases; the script records the MATLAB rule separately).
  const json& m = loop.at("margins").at("matlab_rule");
  expect_close(a.margins.gain_margin_db, value(m.at("gain_margin_db")), 1e-7, "GM dB");
  expect_close(a.margins.phase_crossover, value(m.at("phase_crossover_freq")), 1e-7, "wpc");
  expect_close(a.margins.phase_margin_deg, value(m.at("phase_margin_deg")), 1e-7, "PM");
  expect_close(a.margins.gain_crossover, value(m.at("gain_crossover_freq")), 1e-7, "wgc");

  // Closed-loop poles, as sorted lists (Octave sorts by real then imaginary part).
  std::vector<std::complex<double>> ours = a.closed_loop_poles;
  std::vector<std::complex<double>> theirs;
  for (const auto& p : loop.at("closed_loop_poles")) theirs.emplace_back(value(p[0]), value(p[1]));
  ASSERT_EQ(ours.size(), theirs.size());
  auto order = [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(ours.begin(), ours.end(), order);
  std::sort(theirs.begin(), theirs.end(), order);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    EXPECT_LT(std::abs(ours[i] - theirs[i]), 1e-7 * std::max(1.0, std::abs(theirs[i])))
        << "pole " << i << ": ours " << ours[i] << ", Octave " << theirs[i];
  }

  expect_close(a.hinf_s.value, value(loop.at("hinf_S")), 1e-7, "||S||inf");
  expect_close(a.hinf_t.value, value(loop.at("hinf_T")), 1e-7, "||T||inf");

  const json& s = loop.at("step");
  if (!a.stable) {
    EXPECT_EQ(a.step.status, StepStatus::kUnstable);
    return;
  }
  ASSERT_EQ(a.step.status, StepStatus::kOk) << a.step.message;
  expect_close(a.step.final_value, value(s.at("final_value")), 1e-9, "final value");
  expect_close(a.step.rise_time, value(s.at("rise_time")), 1e-7, "rise time");
  expect_close(a.step.settling_time, value(s.at("settling_time")), 1e-7, "settling time");
  EXPECT_NEAR(a.step.overshoot, value(s.at("overshoot")), 1e-6) << "overshoot %";
  expect_close(a.step.peak, value(s.at("peak")), 1e-7, "peak");
  expect_close(a.step.peak_time, value(s.at("peak_time")), 1e-6, "peak time");
}

// Each case is named after its loop in the file: .../OctaveLoop.MatchesOctave/G_N_1e_4.
INSTANTIATE_TEST_SUITE_P(AnalyzeReference, OctaveLoop, ::testing::Range(0, 14),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return test_support::test_name(
                               reference().at("loops").at(p.param).at("name").get<std::string>());
                         });

TEST(OctaveReference, CoversEveryLoopInTheFile) { EXPECT_EQ(reference().at("loops").size(), 14u); }

TEST(OctaveReference, MaxStableGainOfEachPlant) {
  const json& k = reference().at("max_stable_gain");
  const json& loops = reference().at("loops");
  for (const auto& loop : loops) {
    const std::string name = loop.at("name").get<std::string>();
    const std::string plant = name.substr(0, name.find('*'));
    if (!k.contains(plant)) continue;
    const StableGainRanges r = stable_gain_ranges(tf_of(loop.at("plant")));
    EXPECT_NEAR(r.max_stable_gain, value(k.at(plant).at("k_max")),
                1e-8 * value(k.at(plant).at("k_max")))
        << plant;
  }
}

TEST(OctaveReference, ReferenceModelsOfTable3) {
  for (const char* rm : {"RM1", "RM2"}) {
    const json& j = reference().at("reference_models").at(rm);
    const StepInfo i = step_info(tf_of(j));
    const json& s = j.at("step");
    SCOPED_TRACE(rm);
    expect_close(i.rise_time, value(s.at("rise_time")), 1e-7, "rise time");
    expect_close(i.settling_time, value(s.at("settling_time")), 1e-7, "settling time");
    EXPECT_NEAR(i.overshoot, value(s.at("overshoot")), 1e-6);
  }
}

}  // namespace
}  // namespace hevctl::lti
