// SPDX-License-Identifier: GPL-3.0-or-later
// The loop's vocabulary and its one entry point, simulate(); the realizations are in
// sampled_loop.cc and continuous_loop.cc, what they share in loop_support.cc, the event
// machinery in loop_modes.h and the dense-output quadrature in dense_quadrature.h.
#include "hevctl/sim/closed_loop.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hevctl/core/format.h"
#include "hevctl/sim/loop_support.h"

namespace hevctl::sim {

std::string_view to_string(StartMode mode) { return core::name_of(kStartModeNames, mode); }

StartMode start_mode_from_string(std::string_view name) {
  return core::parse_name(kStartModeNames, name, "start mode");
}

void validate(const BrakeOptions& brake) {
  auto check = [](double x, const char* name) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      throw std::invalid_argument(std::string("brake ") + name + " " + core::format_value(x) +
                                  ": expected a finite value > 0");
    }
  };
  check(brake.max_deceleration, "max_deceleration");
  check(brake.hold_speed, "hold_speed");
  check(brake.stiction_time, "stiction_time");
  check(brake.demand_span, "demand_span");
}

std::string_view to_string(LoopRealization realization) {
  return core::name_of(kLoopRealizationNames, realization);
}

std::string_view to_string(RunStatus status) { return core::name_of(kRunStatusNames, status); }

std::string_view to_string(LoopTopology topology) {
  return core::name_of(kLoopTopologyNames, topology);
}

LoopTopology topology_of(const control::Controller* speed, const control::Controller* throttle) {
  if (speed != nullptr && throttle != nullptr) return LoopTopology::kCascade;
  if (speed != nullptr) return LoopTopology::kSingle;
  if (throttle != nullptr) return LoopTopology::kThrottleOnly;
  throw std::invalid_argument("a closed loop needs a speed or a throttle controller; got none");
}

ClosedLoopResult simulate(const plant::HevModel& model, const LoopLaws& laws,
                          const ReferenceProfile& reference, const GradeProfile& grade,
                          const ClosedLoopOptions& options) {
  return options.realization == LoopRealization::kContinuous
             ? detail::simulate_continuous(model, laws.speed, laws.throttle, reference, grade,
                                           options)
             : detail::simulate_sampled(model, laws, reference, grade, options);
}

}  // namespace hevctl::sim
