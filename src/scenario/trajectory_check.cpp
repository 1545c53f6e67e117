#include "uavplan/scenario/trajectory_check.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "uavplan/core/input_error.hpp"
#include "uavplan/vehicle/flown_dynamics.hpp"

namespace uavplan {

std::shared_ptr<const EquivalentDigitalMap> judging_map(const Scenario& scenario, const CheckRequest& request,
                                                        std::shared_ptr<const EquivalentDigitalMap> reuse) {
  const double margin = TrajectoryValidator::required_lateral_margin_m(scenario.vehicle, request.model);
  if (reuse && !request.with_events && reuse->lateral_margin_m() == margin) return reuse;
  auto own = reuse ? std::make_shared<EquivalentDigitalMap>(reuse->with_lateral_margin(margin))
                   : std::make_shared<EquivalentDigitalMap>(scenario.map, margin);
  if (request.with_events) {
    for (const PopUpEvent& e : scenario.events) {
      if (e.threat) own->add_threat(*e.threat);
      if (e.no_fly_zone) own->add_no_fly_zone(*e.no_fly_zone);
    }
  }
  return own;
}

CheckResult check_trajectory(const Scenario& scenario, const EquivalentDigitalMap& map, std::span<const Vec3> points,
                             const CheckRequest& request) {
  if (request.model == PathModel::Flyable && (!request.times_s.empty() || !request.followed_plan.empty())) {
    throw InputError("", "model", "sample times and a followed plan are for flown tracks (the polyline model)");
  }
  if (!request.times_s.empty() && request.times_s.size() != points.size()) {
    throw InputError(
        "", "times_s",
        "has " + std::to_string(request.times_s.size()) + " values for " + std::to_string(points.size()) + " points");
  }
  const VehicleLimits& vehicle = scenario.vehicle;
  const TrajectoryValidator validator(map, vehicle, {request.model});
  CheckResult result;
  result.max_range_m = vehicle.resolved_max_range_m(scenario.start, scenario.goal);
  result.path = validator.path_of(points);
  result.verdict = validator.validate(result.path, result.max_range_m);
  if (request.model == PathModel::Polyline) {
    // Samples of a flown track are not waypoints: eq. 3 does not apply to them.
    auto& found = result.verdict.violations;
    std::erase_if(found, [](const Violation& v) { return v.kind == ViolationKind::MinLegLength; });
    if (!request.times_s.empty()) {
      const std::vector<Violation> dynamics = check_flown_dynamics(points, request.times_s, vehicle);
      found.insert(found.end(), dynamics.begin(), dynamics.end());
    }
    if (!request.followed_plan.empty()) {
      // The plan's certified path is its waypoints joined at the vehicle's radii: no map.
      const FlyablePath certified = make_flyable_path(request.followed_plan, vehicle.turn_radii());
      const std::vector<Violation> off = check_tracking(points, certified, vehicle);
      found.insert(found.end(), off.begin(), off.end());
    }
  }
  result.cost = CostModel(map, scenario.cost).evaluate(result.path);
  return result;
}

}  // namespace uavplan
