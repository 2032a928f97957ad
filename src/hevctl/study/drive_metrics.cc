// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/drive_metrics.h"

#include <algorithm>

#include "hevctl/plant/vehicle_model.h"

namespace hevctl::study {

std::optional<DriveMetrics> drive_metrics(const PreparedScenario& scenario, const ScenarioRun& run,
                                          const plant::Parameters& parameters) {
  const sim::ClosedLoopResult& r = run.result;
  const sim::Trajectory& tr = r.trajectory;
  if (scenario.topology() == sim::LoopTopology::kThrottleOnly || r.status != sim::RunStatus::kOk ||
      tr.size() < 2) {
    return std::nullopt;
  }
  DriveMetrics m;
  const sim::SpeedTrace target{tr.t, tr.v_ref};
  sim::SpeedTrace driven{tr.t, tr.v};
  for (double& v : driven.v) {
    m.closed_throttle.min_speed_mps = std::min(m.closed_throttle.min_speed_mps, v);
    v = std::max(v, 0.0);
  }
  m.quality = sim::drive_quality(target, driven, sim::road_load_from_parameters(parameters));

  plant::VehicleOptions vehicle;
  vehicle.engine_map = scenario.scenario().engine_map;
  const plant::VehicleModel model(parameters, vehicle);
  const sim::ReferenceProfile& reference = scenario.profile();
  bool inside = false;
  std::size_t hint = 0;  // the rows' times increase: the hinted lookup, the same values
  for (std::size_t k = 0; k + 1 < tr.size(); ++k) {
    const double v = tr.v_ref[k];
    const double a_min =
        (model.min_engine_force(v) - model.resistance(v, tr.beta[k])) / parameters.m;
    const double a = reference.derivative(tr.t[k], hint);
    const bool beyond = a < a_min;
    if (beyond) {
      m.closed_throttle.unreachable_time_s += tr.t[k + 1] - tr.t[k];
      m.closed_throttle.max_shortfall_mps2 =
          std::max(m.closed_throttle.max_shortfall_mps2, a_min - a);
      if (!inside) ++m.closed_throttle.intervals;
    }
    inside = beyond;
  }
  return m;
}

}  // namespace hevctl::study
