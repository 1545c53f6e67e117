#pragma once
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

/// The scenario's map as plans are made and certified on it: inflated by the vehicle's
/// lateral margin plus its tracking tolerance (SPEC §4.1).
inline EquivalentDigitalMap planning_map(const Scenario& scenario) {
  return EquivalentDigitalMap(scenario.map, scenario.vehicle.certified_lateral_margin_m());
}

}  // namespace uavplan
