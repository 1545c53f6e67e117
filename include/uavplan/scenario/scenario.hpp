#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uavplan/core/geo_origin.hpp"
#include "uavplan/core/vec.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/map_spec.hpp"
#include "uavplan/scenario/pop_up_event.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

class EquivalentDigitalMap;

/// One planning problem as a scenario file describes it.
struct Scenario {
  std::string name;
  std::string description;
  /// Where it was read from ("<built-in paper-mountain>" for the built-in scene).
  std::string source;
  MapSpec map;
  VehicleLimits vehicle;
  CostWeights cost;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  std::uint64_t seed = 1;
  std::vector<PopUpEvent> events;
  /// Geodetic position of the local origin; exporters use a documented default without.
  std::optional<GeoOrigin> origin;
  /// Where the scenario's relative file names start (its own directory by default).
  std::filesystem::path file_base_dir;
  /// Files the scenario reads besides itself (elevation raster, airspace files).
  std::vector<std::filesystem::path> external_files;
  /// What the loader did that a user should know of (airspace features skipped, voids
  /// filled); commands print them.
  std::vector<std::string> notes;
  /// The planning map the loader built to check the start and goal. planning_map() hands
  /// it on while the map and the vehicle's margin are still those it was built from, so a
  /// command does not build the same map a second time.
  std::shared_ptr<const EquivalentDigitalMap> checked_map;
};

}  // namespace uavplan
