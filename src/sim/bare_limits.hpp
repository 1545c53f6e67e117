#pragma once
// The bare safety limits (no tracking allowance) at a point, and whether an escape exists:
// private to src/sim.
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/sim/point_mass.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan::sim_detail {

/// Does p break a bare safety limit (h_min, the lateral margin, a no-fly zone) on this
/// map? Measured on the physical surfaces, so it needs no second inflated map.
bool breaks_bare_limits(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p);

/// Could the vehicle reach a sustainable safe state from this one: fly level straight on
/// for a while (none, a quarter of a lap, ..., two laps), then circle at the full rate
/// either way for a whole lap, all the while clear of the bare limits? When no such escape
/// exists, the event that just appeared left it no reaction distance (SPEC §4.1:
/// reported as such). A straight flight alone is no escape: it only postpones.
bool escape_exists(const EquivalentDigitalMap& map, const VehicleLimits& v, const VehicleState& state, double dt);

}  // namespace uavplan::sim_detail
