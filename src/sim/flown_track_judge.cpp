#include "flown_track_judge.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "uavplan/vehicle/flown_dynamics.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

ValidationReport judge_flown_track(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle,
                                   std::span<const PopUpEvent> events, const Trajectory& flown, double max_range_m) {
  const double margin_m = TrajectoryValidator::required_lateral_margin_m(vehicle, PathModel::Polyline);
  // Threats that appear before the first judged sample (a pop-up at t = 0) are fused
  // before the map is inflated by the judge's margin: one dilation of the whole grid, not
  // one for the margin and one more for each threat.
  std::optional<EquivalentDigitalMap> judged_map;
  std::vector<Threat> early_threats;
  std::vector<NoFlyZone> early_zones;
  auto map = [&]() -> EquivalentDigitalMap& {
    if (!judged_map) {
      judged_map.emplace(initial.with_lateral_margin(margin_m, early_threats));
      for (const NoFlyZone& z : early_zones) judged_map->add_no_fly_zone(z);
    }
    return *judged_map;
  };
  const ValidatorOptions polyline{PathModel::Polyline};
  std::vector<const PopUpEvent*> order;
  for (const PopUpEvent& e : events) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(),
                   [](const PopUpEvent* a, const PopUpEvent* b) { return a->appear_time_s < b->appear_time_s; });
  ValidationReport total;
  total.validated = true;
  total.min_clearance_m = std::numeric_limits<double>::infinity();
  total.max_range_m = max_range_m;
  const std::size_t n = flown.points.size();
  auto judge_part = [&](std::size_t begin, std::size_t end) {
    if (end <= begin) return;
    const TrajectoryValidator judge(map(), vehicle, polyline);
    const std::span<const Vec3> part(flown.points.data() + begin, end - begin + 1);
    const ValidationReport r = judge.check_safety(make_polyline_path(part), 0.0);
    for (Violation v : r.violations) {
      v.segment += begin;
      total.violations.push_back(v);
    }
    total.min_clearance_m = std::min(total.min_clearance_m, r.min_clearance_m);
  };
  std::size_t begin = 0;
  for (const PopUpEvent* e : order) {
    // The first sample at or after the appearance is judged with the event.
    std::size_t c = begin;
    while (c < n && flown.extra(c, 0) < e->appear_time_s) ++c;
    if (c >= n) break;
    judge_part(begin, c);
    if (!judged_map) {
      if (e->threat) early_threats.push_back(*e->threat);
      if (e->no_fly_zone) early_zones.push_back(*e->no_fly_zone);
    } else {
      if (e->threat) judged_map->add_threat(*e->threat);
      if (e->no_fly_zone) judged_map->add_no_fly_zone(*e->no_fly_zone);
    }
    begin = c;
  }
  judge_part(begin, n == 0 ? 0 : n - 1);
  // The constraints that are not about the map: the samples' turns and climbs, the range.
  const TrajectoryValidator judge(map(), vehicle, polyline);
  const ValidationReport whole = judge.validate(flown.points, max_range_m);
  for (const Violation& v : whole.violations) {
    switch (v.kind) {
      case ViolationKind::Turn:
      case ViolationKind::Climb:
      case ViolationKind::MaxRange:
      case ViolationKind::TooFewPoints:
      case ViolationKind::NonFinite: total.violations.push_back(v); break;
      default: break;
    }
  }
  total.length_m = whole.length_m;
  // And what no map holds: the track's own dynamics (time, speed, yaw and pitch rates).
  std::vector<double> times(n);
  for (std::size_t i = 0; i < n; ++i) times[i] = flown.extra(i, 0);
  const std::vector<Violation> dynamics = check_flown_dynamics(flown.points, times, vehicle);
  total.violations.insert(total.violations.end(), dynamics.begin(), dynamics.end());
  return total;
}

}  // namespace uavplan
