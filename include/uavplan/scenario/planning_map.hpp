#pragma once
#include <memory>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

/// The scenario's map as plans are made and certified on it: inflated by the vehicle's
/// lateral margin plus its tracking tolerance (SPEC §4.1). The loader's map
/// (Scenario::checked_map) when it still matches the scenario's map spec and margin,
/// else a new one; shared, because it is immutable and building it is most of the
/// cost of a small command.
inline std::shared_ptr<const EquivalentDigitalMap> shared_planning_map(const Scenario& scenario) {
  const double margin = scenario.vehicle.certified_lateral_margin_m();
  const auto& cached = scenario.checked_map;
  if (cached && cached->revision() == 0 && cached->lateral_margin_m() == margin && cached->spec() == scenario.map) {
    return cached;
  }
  return std::make_shared<const EquivalentDigitalMap>(scenario.map, margin);
}

/// The same as a value, for a caller that fuses changes into its own copy.
inline EquivalentDigitalMap planning_map(const Scenario& scenario) { return *shared_planning_map(scenario); }

}  // namespace uavplan
