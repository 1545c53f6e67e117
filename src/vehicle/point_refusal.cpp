#include "uavplan/vehicle/point_refusal.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "uavplan/core/message_number.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/polygon.hpp"

namespace uavplan {

namespace {

std::string locate(const Vec3& p) {
  return "(" + message_number(p.x()) + ", " + message_number(p.y()) + ", " + message_number(p.z()) + ")";
}

/// What sets the equivalent height at p: a building by name, the threat field or the
/// terrain. Only an EquivalentDigitalMap knows its layers; another source is "the terrain".
std::string what_is_below(const MapQuery& query, const Vec3& p, double obstacle) {
  const double ground = query.ground_height_m(p.x(), p.y());
  const std::string terrain = "the terrain (ground " + message_number(ground) + " m)";
  const auto* map = dynamic_cast<const EquivalentDigitalMap*>(&query);
  if (!map) return terrain;
  const std::optional<double> building = map->building_height_m(p.x(), p.y());
  if (building && *building >= obstacle) {
    std::string name;
    for (const Building& bd : map->spec().buildings) {
      if (bd.height_m == *building && point_in_polygon(horizontal(p), bd.footprint)) name = bd.name;
    }
    return "building '" + name + "' (top " + message_number(*building) + " m)";
  }
  if (map->threat_height_m(p.x(), p.y()) > ground) {
    return "the threat field (equivalent height " + message_number(obstacle) + " m)";
  }
  return terrain;
}

}  // namespace

std::string explain_point_infeasible(const TrajectoryValidator& validator, const Vec3& p) {
  if (validator.point_ok(p)) return {};
  if (!p.allFinite()) return "position " + locate(p) + " has a coordinate that is not finite";
  const MapQuery& map = validator.map();
  const MapBounds& b = map.bounds();
  if (!b.contains(p.x(), p.y())) {
    return "position " + locate(p) + " is outside the map bounds x in [" + message_number(b.x_min_m) + ", " +
           message_number(b.x_max_m) + "], y in [" + message_number(b.y_min_m) + ", " + message_number(b.y_max_m) + "]";
  }
  const VehicleLimits& v = validator.limits();
  const double allowance = validator.band_allowance_m();
  const std::string less_allowance =
      allowance > 0.0 ? " less the tracking tolerance of " + message_number(allowance) + " m" : "";
  if (!validator.flyable_bounds().contains(p.x(), p.y())) {
    return "position " + locate(p) + " is within the tracking tolerance of " + message_number(allowance) +
           " m of the map's edge (a plan keeps that far inside the map bounds)";
  }
  const double ground = map.ground_height_m(p.x(), p.y());
  if (v.ceiling.reference == Ceiling::Reference::AboveDatum && p.z() > v.ceiling.value_m - allowance) {
    return "altitude " + message_number(p.z()) + " m is above the ceiling of " + message_number(v.ceiling.value_m) +
           " m above the datum" + less_allowance;
  }
  // Measured as the validator does, from the low ground (at or below the real ground).
  const double low_ground = map.low_ground_height_m(p.x(), p.y());
  if (v.ceiling.reference == Ceiling::Reference::AboveGround && p.z() - low_ground > v.ceiling.value_m - allowance) {
    std::string envelopes;
    if (ground - low_ground >= 0.05) {
      envelopes = "; the low ground, from which a ceiling above ground is measured, is " + message_metres(low_ground) +
                  " m here (the lowest ground within a grid cell), the planning ground, from which clearance is "
                  "measured, " +
                  message_metres(ground) + " m (docs/real-terrain.md, \"Two envelopes of the ground\")";
    }
    return "altitude " + message_number(p.z() - low_ground) + " m above the low ground is above the ceiling of " +
           message_number(v.ceiling.value_m) + " m above ground" + less_allowance + envelopes;
  }
  const double margin = map.lateral_margin_m();
  if (const NoFlyZone* zone = map.no_fly_zone_at(p, allowance)) {
    if (zone->contains(p)) return "position " + locate(p) + " is inside no-fly zone '" + zone->name + "'";
    return "position " + locate(p) + " is within " + message_number(margin) + " m of no-fly zone '" + zone->name +
           "' (vehicle.min_lateral_clearance_m plus the tracking tolerance)";
  }
  const double need = validator.required_clearance_m();
  const std::string need_text = "; vehicle.min_clearance_m" +
                                std::string(allowance > 0.0 ? " plus the tracking tolerance" : "") + " requires " +
                                message_number(need) + " m";
  const double obstacle = map.obstacle_height_m(p.x(), p.y());
  const double clearance = p.z() - obstacle;
  if (clearance < need) {
    const std::string relation = clearance < 0.0 ? " is below " : " is only " + message_number(clearance) + " m above ";
    return "altitude " + message_number(p.z()) + " m" + relation + what_is_below(map, p, obstacle) + need_text;
  }
  const double floor = map.clearance_floor_m(p.x(), p.y());
  if (p.z() - floor < need) {
    const double distance = map.obstacle_distance_m(p, p.z() - need, margin);
    return "position " + locate(p) + " is " + message_number(distance) + " m horizontally from an obstacle reaching " +
           message_number(floor) +
           " m; the lateral margin (vehicle.min_lateral_clearance_m plus the tracking tolerance) is " +
           message_number(margin) + " m";
  }
  return "position " + locate(p) + " fails the validator's point check";
}

}  // namespace uavplan
