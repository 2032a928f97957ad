// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/loop_support.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hevctl::sim::detail {

namespace {

using plant::HevModel;

std::string state_text(std::span<const double> x) {
  std::ostringstream os;
  os.precision(6);
  const auto& names = HevModel::state_names();
  for (int i = 0; i < HevModel::kStateSize && i < static_cast<int>(x.size()); ++i) {
    os << (i ? ", " : "") << names[static_cast<std::size_t>(i)] << " = "
       << x[static_cast<std::size_t>(i)];
  }
  return os.str();
}

}  // namespace

void check_options(const ClosedLoopOptions& options) {
  const double h = options.sample_period;
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument("sample period must be positive, got " + std::to_string(h));
  }
  if (!(options.t_final >= h) || !std::isfinite(options.t_final)) {
    throw std::invalid_argument("t_final must be at least one sample period, got " +
                                std::to_string(options.t_final));
  }
  if (options.log_every < 1) {
    throw std::invalid_argument("log_every must be >= 1, got " + std::to_string(options.log_every));
  }
  if (options.brake.enabled) validate(options.brake);
}

namespace {

LawInits law_inits(LoopTopology topology, const ReferenceProfile& reference, const LoopStart& start,
                   StartMode mode) {
  const double r0 = reference.value(0.0);
  const bool bumpless = mode == StartMode::kSteady;
  const double v0 = start.plant[HevModel::kSpeed];
  const double theta0 = start.plant[HevModel::kAngle];
  LawInits inits;
  switch (topology) {
    case LoopTopology::kCascade:
      inits.speed = {0.0, r0, v0, start.theta, bumpless};
      inits.throttle = {0.0, start.theta, theta0, start.e_a, bumpless};
      break;
    case LoopTopology::kSingle:
      inits.speed = {0.0, r0, v0, start.e_a, bumpless};
      break;
    case LoopTopology::kThrottleOnly:
      inits.throttle = {0.0, r0, theta0, start.e_a, bumpless};
      break;
  }
  return inits;
}

}  // namespace

bool initial_state(const HevModel& model, const ReferenceProfile& reference,
                   const GradeProfile& grade, StartMode start, LoopTopology topology,
                   LoopStart& out, ClosedLoopResult& result) {
  const double r0 = reference.value(0.0);
  out = LoopStart{};  // rest, unless a steady start
  if (start == StartMode::kSteady && topology != LoopTopology::kThrottleOnly) {
    result.start_trim = plant::trim(model, r0, grade.beta(0.0, 0.0));
    if (!result.start_trim.feasible()) {
      result.status = RunStatus::kInfeasibleStart;
      result.message = "no steady state to start from: " + result.start_trim.message;
      return false;
    }
    for (int i = 0; i < HevModel::kStateSize; ++i)
      out.plant[static_cast<std::size_t>(i)] = result.start_trim.state[static_cast<std::size_t>(i)];
    out.theta = result.start_trim.state[HevModel::kAngle];
    out.e_a = result.start_trim.input.e_a;
  } else if (start == StartMode::kSteady) {
    const auto hold = model.throttle().hold(r0);
    out.plant[HevModel::kAngle] = r0;
    out.plant[HevModel::kCurrent] = hold.i_a;
    out.theta = r0;
    out.e_a = hold.e_a;
  }
  out.inits = law_inits(topology, reference, out, start);
  return true;
}

void solver_failed(const OdeResult& step, ClosedLoopResult& result) {
  result.status = RunStatus::kSolverFailure;
  std::ostringstream msg;
  msg << "solver failure (" << step.flag_name << ") at t = " << step.t << " s: " << step.message
      << "; state " << state_text(step.state);
  result.message = msg.str();
  result.t_end = step.t;
}

void infeasible_law_start(const std::exception& why, ClosedLoopResult& result) {
  result.status = RunStatus::kInfeasibleStart;
  result.message = std::string("the steady start is out of the controllers' reach: ") + why.what();
}

bool diverged(std::span<const double> x, double t, double speed_limit, ClosedLoopResult& result) {
  // v − v is 0 for a finite v and NaN otherwise: one test for the whole state, no branch per
  // entry.
  double zero = 0.0;
  for (const double value : x) zero += value - value;
  if (zero == 0.0 && std::abs(x[HevModel::kSpeed]) <= speed_limit) return false;
  result.status = RunStatus::kDiverged;
  std::ostringstream msg;
  msg << "the state diverged at t = " << t << " s: " << state_text(x);
  result.message = msg.str();
  result.t_end = t;
  return true;
}

void finish(ClosedLoopResult& result, std::span<const double> xf, const IntegralMetrics& integral,
            const OdeCounters& counters, const ReferenceProfile& reference, int output_index,
            bool speed_loop, double v0) {
  result.integral = integral;
  result.final_error = reference.value(result.t_end) - xf[static_cast<std::size_t>(output_index)];
  result.counters = counters;
  if (!speed_loop) {
    result.step.status = StepMetricsStatus::kNoData;
    result.step.message = "step metrics are defined for the speed loop only";
    return;
  }
  try {
    result.step = step_metrics(result.trajectory, first_step_window(reference, 0.0, v0));
  } catch (const std::invalid_argument& e) {
    result.step.status = StepMetricsStatus::kNoData;
    result.step.message = e.what();
  }
}

}  // namespace hevctl::sim::detail
