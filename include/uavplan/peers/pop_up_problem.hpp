#pragma once
// The local replanning problem a scenario's first pop-up poses, exactly as `uavplan run`
// poses it to its local replanner: the reference is flown in simulation and the first
// LocalProblem the replanning state machine builds is kept, with a copy of the map as it
// was then (the event fused in).
#include <cstdint>
#include <memory>
#include <span>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

class CapturedLocalProblem {
 public:
  CapturedLocalProblem(const LocalProblem& seen, const EquivalentDigitalMap& map_then);
  CapturedLocalProblem(const CapturedLocalProblem&) = delete;
  CapturedLocalProblem& operator=(const CapturedLocalProblem&) = delete;

  /// The problem, on this object's map, validator and cost.
  LocalProblem problem() const;

 private:
  EquivalentDigitalMap map_;
  VehicleLimits vehicle_;
  TrajectoryValidator validator_;
  CostModel cost_;
  Vec3 approach_from_, local_start_, local_goal_, depart_to_;
  double max_length_m_;
  double time_budget_s_;
  std::uint64_t seed_;
  double window_scale_;
};

/// Flies `reference` (waypoints planned on `map`, the scenario's planning map) with the
/// DE replanner under the default simulation options and the seed, and returns the first
/// local problem posed; nullptr when no local replanning happened (no pop-up, or none that
/// touched the plan).
std::unique_ptr<CapturedLocalProblem> capture_first_local_problem(const Scenario& scenario,
                                                                  const EquivalentDigitalMap& map,
                                                                  std::span<const Vec3> reference, std::uint64_t seed);

}  // namespace uavplan
