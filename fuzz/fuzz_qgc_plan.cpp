// libFuzzer target: the QGroundControl .plan reader (parse_qgc_plan). It has no size cap
// of its own; fuzz_input.hpp caps the input at 1 MiB.
// Oracles, for every accepted input: cruise and hover speed, planned home, every fence
// vertex, circle centre and radius and every non-null item parameter finite (JSON has no
// NaN or infinity; null parameters read as NaN by design). Round trip through
// format_qgc_plan, which writes an ExportedMission (local frame) and so takes only what an ExportedMission
// holds: the items whose latitude, longitude and altitude (params 4-6) are finite and
// within 1 degree of the first such item (the tangent-plane frame maps back one to one
// only near its origin; |latitude| <= 85, |altitude| <= 10^6 m), at most 64, as
// waypoints (origin at the first, acceptance radius p2 when finite and in [0, 10^6], else
// 5 m), the fence circles near that origin with a radius in (0, 10^6] as no-fly circles,
// and the cruise speed. Read back: one NAV_WAYPOINT (16) in frame 0 per waypoint, doJumpId
// 1, 2, ..., latitude and longitude within 1e-9 degrees and altitude within 1e-6 m (the
// frame's conversion; JSON numbers round-trip exactly), p2, radii and speeds bit for bit,
// planned home at the first waypoint, the circles as exclusion circles. Fence polygons
// are not round-tripped: the exporter writes a zone's ring counter-clockwise and a
// ExportedMission's polygon zone must be a valid simple ring, which a .plan's need not be.
#include <cmath>
#include <vector>

#include "oracles.hpp"
#include "uavplan/formats/exported_mission.hpp"
#include "uavplan/formats/qgc_plan_export.hpp"
#include "uavplan/formats/qgc_plan_reader.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace {

constexpr std::size_t max_round_trip_waypoints = 64;

bool near_origin(double lat, double lon, const uavplan::GeoOrigin& o) {
  using uavplan::fuzz::finite_in;
  using uavplan::fuzz::within;
  return finite_in(lat, -85.0, 85.0) && finite_in(lon, -180.0, 180.0) && within(lat, o.latitude_deg, 1.0) &&
         within(lon, o.longitude_deg, 1.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  const auto plan =
      accepted(data, size, [](std::string_view text) { return uavplan::parse_qgc_plan(text, "fuzz.plan"); });
  if (!plan) return 0;
  UAVPLAN_ORACLE("plan: finite speeds", std::isfinite(plan->cruise_speed_mps) && std::isfinite(plan->hover_speed_mps));
  UAVPLAN_ORACLE("plan: finite home", std::isfinite(plan->planned_home.latitude_deg) &&
                                          std::isfinite(plan->planned_home.longitude_deg) &&
                                          std::isfinite(plan->planned_home.altitude_m));
  for (const auto& item : plan->items)
    for (const double p : item.params) UAVPLAN_ORACLE("plan: parameter finite or null", !std::isinf(p));
  for (const auto& polygon : plan->fence_polygons)
    for (const auto& v : polygon.vertices)
      UAVPLAN_ORACLE("plan: finite fence vertex", std::isfinite(v[0]) && std::isfinite(v[1]));
  for (const auto& c : plan->fence_circles)
    UAVPLAN_ORACLE("plan: finite fence circle",
                   std::isfinite(c.latitude_deg) && std::isfinite(c.longitude_deg) && std::isfinite(c.radius_m));

  uavplan::ExportedMission mission;
  std::vector<uavplan::GeodeticPoint> kept;
  for (const auto& item : plan->items) {
    const double lat = item.params[4], lon = item.params[5], alt = item.params[6];
    if (!finite_in(alt, -1e6, 1e6)) continue;
    if (kept.empty() ? !near_origin(lat, lon, {lat, lon, alt}) : !near_origin(lat, lon, mission.origin)) continue;
    if (kept.empty()) mission.origin = {lat, lon, alt};
    kept.push_back({lat, lon, alt});
    mission.acceptance_radius_m.push_back(finite_in(item.params[1], 0.0, 1e6) ? item.params[1] : 5.0);
    if (kept.size() == max_round_trip_waypoints) break;
  }
  if (kept.empty()) return 0;
  const uavplan::LocalGeodeticFrame frame(mission.origin);
  for (const auto& g : kept) mission.waypoints.points.push_back(frame.to_local(g));
  std::vector<uavplan::QgcGeofenceCircle> circles;
  for (const auto& c : plan->fence_circles) {
    if (!near_origin(c.latitude_deg, c.longitude_deg, mission.origin) || !(c.radius_m > 0.0 && c.radius_m <= 1e6))
      continue;
    uavplan::MissionNoFlyZone zone;
    zone.zone.shape = uavplan::NoFlyZone::Shape::Circle;
    const uavplan::Vec3 centre = frame.to_local({c.latitude_deg, c.longitude_deg, 0.0});
    zone.zone.centre = {centre.x(), centre.y()};
    zone.zone.radius_m = c.radius_m;
    mission.no_fly_zones.push_back(zone);
    circles.push_back(c);
  }
  mission.cruise_speed_mps = finite_in(plan->cruise_speed_mps, 0.0, 1e6) ? plan->cruise_speed_mps : 15.0;

  const std::string text = uavplan::format_qgc_plan(mission);
  const auto back = reread("plan round trip", [&text] { return uavplan::parse_qgc_plan(text, "fuzz-written.plan"); });
  UAVPLAN_ORACLE("plan round trip: items", back.items.size() == kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto& item = back.items[i];
    UAVPLAN_ORACLE("plan round trip: fields",
                   item.command == 16 && item.frame == 0 && item.auto_continue && item.do_jump_id == int(i) + 1);
    UAVPLAN_ORACLE("plan round trip: latitude", within(item.params[4], kept[i].latitude_deg, 1e-9));
    UAVPLAN_ORACLE("plan round trip: longitude", within(item.params[5], kept[i].longitude_deg, 1e-9));
    UAVPLAN_ORACLE("plan round trip: altitude", within(item.params[6], kept[i].altitude_m, 1e-6));
    UAVPLAN_ORACLE("plan round trip: acceptance radius", same_bits(item.params[1], mission.acceptance_radius_m[i]));
  }
  UAVPLAN_ORACLE("plan round trip: home", within(back.planned_home.latitude_deg, kept[0].latitude_deg, 1e-9) &&
                                              within(back.planned_home.longitude_deg, kept[0].longitude_deg, 1e-9) &&
                                              within(back.planned_home.altitude_m, kept[0].altitude_m, 1e-6));
  UAVPLAN_ORACLE("plan round trip: speeds", same_bits(back.cruise_speed_mps, mission.cruise_speed_mps) &&
                                                same_bits(back.hover_speed_mps, mission.cruise_speed_mps));
  UAVPLAN_ORACLE("plan round trip: fence", back.fence_circles.size() == circles.size() && back.fence_polygons.empty());
  for (std::size_t i = 0; i < circles.size(); ++i) {
    const auto& c = back.fence_circles[i];
    UAVPLAN_ORACLE("plan round trip: circle", !c.inclusion && same_bits(c.radius_m, circles[i].radius_m) &&
                                                  within(c.latitude_deg, circles[i].latitude_deg, 1e-9) &&
                                                  within(c.longitude_deg, circles[i].longitude_deg, 1e-9));
  }
  return 0;
}
