// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hevctl::sim: what the sampled and the continuous loops share — option checks,
// the start (trim or rest), the laws' resets, failure statuses, and the metrics at the end.
#pragma once

#include <array>
#include <exception>
#include <span>

#include "hevctl/sim/closed_loop.h"

namespace hevctl::sim::detail {

/// The two realizations of simulate() (sampled_loop.cc, continuous_loop.cc), whatever
/// options.realization says.
ClosedLoopResult simulate_sampled(const plant::HevModel& model, const LoopLaws& laws,
                                  const ReferenceProfile& reference, const GradeProfile& grade,
                                  const ClosedLoopOptions& options);
ClosedLoopResult simulate_continuous(const plant::HevModel& model, const control::Controller* speed,
                                     const control::Controller* throttle,
                                     const ReferenceProfile& reference, const GradeProfile& grade,
                                     const ClosedLoopOptions& options);

/// Throws std::invalid_argument for a non-positive or non-finite period, t_final < period,
/// log_every < 1.
void check_options(const ClosedLoopOptions& options);

/// The resets of the laws for a start (bumpless for a steady start): the speed law to θ (the
/// cascade) or to e_a (the single loop), the throttle law to e_a. Made through `reset` so that
/// the same values serve Controller::reset and ContinuousLaw::continuous_initial_state.
struct LawInits {
  control::ControllerInit speed, throttle;
};

/// The start of a run: the plant states, the signals the laws are reset to, and their resets.
struct LoopStart {
  std::array<double, plant::HevModel::kStateSize> plant{};
  double theta = 0.0;  ///< θ held at the start, rad
  double e_a = 0.0;    ///< e_a held at the start, V
  LawInits inits{};
};

/// The plant part of the initial state and the θ, e_a a steady start holds: the trim of the
/// reference's initial speed at the initial grade (speed loops), the throttle hold of the
/// initial angle (throttle only), or rest (a standing start); and the laws' resets for it.
/// Returns false, with the status set to kInfeasibleStart, when a steady start has no trim.
bool initial_state(const plant::HevModel& model, const ReferenceProfile& reference,
                   const GradeProfile& grade, StartMode start, LoopTopology topology,
                   LoopStart& out, ClosedLoopResult& result);

/// Sets a solver-failure status with the time and state where it happened.
void solver_failed(const OdeResult& step, ClosedLoopResult& result);

/// A non-finite state or |V| above the limit: sets kDiverged and returns true.
bool diverged(std::span<const double> x, double t, double speed_limit, ClosedLoopResult& result);

/// Metrics from the final state and the trajectory (step metrics for the speed loops).
void finish(ClosedLoopResult& result, std::span<const double> xf, const IntegralMetrics& integral,
            const OdeCounters& counters, const ReferenceProfile& reference, int output_index,
            bool speed_loop, double v0);

/// A steady start whose trim asks a law for an output beyond its limits (the law's reset
/// threw `why`): the run is an infeasible start, with the law's message.
void infeasible_law_start(const std::exception& why, ClosedLoopResult& result);

}  // namespace hevctl::sim::detail
