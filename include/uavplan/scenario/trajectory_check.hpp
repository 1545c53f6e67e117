#pragma once
// Judging any list of points against a scenario (SPEC §4): the one code behind
// Mission::check and `uavplan check`, below the facade so that the command line can build
// the judging map itself after letting the loader's go (two large maps are never held
// at once).
#include <memory>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// How to judge a list of points.
struct CheckRequest {
  /// Flyable: waypoints of a plan (fillets, pitch transitions, tracking tolerance).
  /// Polyline: samples of a flown track, judged with the bare limits; eq. 3 left out.
  PathModel model = PathModel::Flyable;
  /// Per sample, its time (Polyline only): speed, time order, yaw and pitch rates are
  /// then checked against the vehicle's (vehicle/flown_dynamics.hpp).
  std::vector<double> times_s{};
  /// The waypoints a flown track followed (Polyline only): samples farther from their
  /// certified path than the tracking tolerance are reported.
  std::vector<Vec3> followed_plan{};
  /// Judge against the map with every pop-up threat and no-fly zone of the scenario fused in.
  bool with_events = false;
};

/// A judged list of points: the validator's verdict (with the checks CheckRequest asked
/// for added) and the cost along the path the verdict is about.
struct CheckResult {
  ValidationReport verdict;
  CostBreakdown cost;
  FlyablePath path;
  double max_range_m = 0.0;
};

/// The map `request` is judged on: the scenario's at the lateral margin its model needs,
/// with every pop-up event fused in when it asks. `reuse`, a map of the same scenario
/// (the planning map), is handed back when it already is that map and otherwise shares
/// its grids with the new one; without it the map is built from the scenario's spec.
std::shared_ptr<const EquivalentDigitalMap> judging_map(const Scenario& scenario, const CheckRequest& request,
                                                        std::shared_ptr<const EquivalentDigitalMap> reuse = nullptr);

/// Judges points with the one validator on `map` (judging_map's for this request): the
/// verdict, the flown dynamics and the tracking the request asks for, and the cost.
/// InputError (field "model" or "times_s") for a request that does not fit the points.
CheckResult check_trajectory(const Scenario& scenario, const EquivalentDigitalMap& map, std::span<const Vec3> points,
                             const CheckRequest& request);

}  // namespace uavplan
