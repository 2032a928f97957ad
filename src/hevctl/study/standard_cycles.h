// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Beyond the paper: the standard drive cycles (issue 17). The paper's PID, STF-PID and SM-MRAS
// in the cascade and the best LTI controller of the controllers-in-the-loop study (the H∞
// design on the trim linearization, hinf_trim: IAE 34 m on the paper's profile against 96-100 m
// for Table 7's designs on G_N) in the single loop, each on NEDC, WLTC class 3b and FTP-75 at
// Table 1's nominal, lower and upper parameters, from standstill on a level road with the
// friction brake and standstill hold (sim::BrakeOptions), sampled at 1 ms. Each run is rated
// with SAE J2951, EPA's trace tolerance and the energy per km (study/drive_metrics.h).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hevctl/sim/cycles.h"
#include "hevctl/study/drive_metrics.h"
#include "hevctl/study/figure.h"
#include "hevctl/study/scenario.h"

namespace hevctl::study {

/// The id of the trim H-infinity controller among the studies' controllers (designed in
/// study, not a controller spec): standard_cycles' and nonlinear_table7's `hinf_trim`.
inline constexpr std::string_view kTrimHinfId = "hinf_trim";

struct StandardCyclesOptions {
  unsigned threads = 0;  ///< 0 = all cores; results do not depend on it
  /// Each run's length, s; 0: the whole cycle (what the report shows; tests shorten it).
  double t_final = 0.0;
};

/// One controller on one cycle at one Table 1 column.
struct StandardCycleRun {
  std::string controller;  ///< "pid", "stf-pid", "sm-mras", "hinf_trim"
  std::string column;      ///< "nominal", "lower", "upper"
  sim::ClosedLoopResult result;
  std::optional<DriveMetrics> metrics;  ///< empty when the run did not finish
};

struct StandardCycleStudy {
  sim::DriveCycle cycle = sim::DriveCycle::kNedc;
  std::string name;  ///< "nedc", "wltc3b", "ftp75"
  sim::ReferenceProfile target = sim::paper_drive_profile();
  double t_final_s = 0.0;              ///< the runs' length, s
  std::vector<StandardCycleRun> runs;  ///< controller-major, columns nominal, lower, upper
};

struct StandardCyclesResult {
  /// The controllers in run order with their labels ("PID (Kp 9, Ki 0.1, Kd 0.3)", ...).
  std::vector<std::pair<std::string, std::string>> controllers;
  std::vector<StandardCycleStudy> cycles;  ///< NEDC, WLTC class 3b, FTP-75
  Scenario scenario;                       ///< the runs' scenario (profile and controller vary)
  std::string lti_note;                    ///< how the LTI controller was designed
};

/// Runs the 36 runs (see the file comment), in parallel; results by index, so independent of
/// the thread count. Throws std::runtime_error when the trim H∞ design fails.
StandardCyclesResult standard_cycles(const StandardCyclesOptions& options = {});

/// One speed trace on a drive cycle: its legend label and its logged trajectory.
struct CycleTrace {
  std::string label;
  const sim::Trajectory* trajectory = nullptr;  ///< not owned; must outlive the call
};

/// The drive-cycle figure of any runs, id "cycle-NAME": (a) the target on [0, t_final_s],
/// EPA's ±2 mph band around its highest and lowest speed within ±1 s, and each trace's speed;
/// (b) each trace's v − v_ref with the band's offsets from v_ref, and the points outside the
/// band marked. Drawn at the traces' rows at whole seconds (the cycles' own resolution).
Figure cycle_tolerance_figure(sim::DriveCycle cycle, const sim::ReferenceProfile& target,
                              double t_final_s, const std::vector<CycleTrace>& traces);

/// One figure per cycle, id "cycles-NAME": (a) the target, EPA's ±2 mph band around its
/// highest and lowest speed within ±1 s, and each controller's speed at nominal parameters;
/// (b) each controller's v − v_ref with the band's offsets from v_ref, and the points outside
/// the band marked. Drawn at 1 s (the cycles' own resolution).
Figure standard_cycle_figure(const StandardCyclesResult& result, const StandardCycleStudy& cycle);

}  // namespace hevctl::study
