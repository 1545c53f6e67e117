#pragma once
#include <span>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/pop_up_event.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"
#include "uavplan/vehicle/violation.hpp"

namespace uavplan {

/// A flown track (samples with their time in the first extra column, "t") judged with the
/// bare limits (SPEC §4.1: no tracking allowance, the polyline through the samples) against
/// the map as it was at each moment: the track is cut at each event's appearance time and
/// each part judged on `initial` with the events that had appeared by then, detected or
/// not. Turns, climbs and the range (eq. 4, max_range_m) over the whole track, and its
/// dynamics (check_flown_dynamics); eq. 3 is left out, samples are not waypoints. `initial` may carry any lateral
/// margin: it is re-inflated with the bare one.
ValidationReport judge_flown_track(const EquivalentDigitalMap& initial, const VehicleLimits& vehicle,
                                   std::span<const PopUpEvent> events, const Trajectory& flown, double max_range_m);

}  // namespace uavplan
