#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/building.hpp"
#include "uavplan/map/floor_build.hpp"
#include "uavplan/map/grid_terrain.hpp"
#include "uavplan/map/map_memory_budget.hpp"
#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/threat.hpp"
#include "uavplan/map/threat_grid.hpp"

namespace uavplan {

/// Everything known about a flight area before take-off: its extent and grid
/// resolution, and the layers of SPEC §3 that are fused into the equivalent digital map.
struct MapSpec {
  MapBounds bounds;
  double resolution_m = 100.0;
  /// Metres per formula unit in eqs. 8-10 (the paper's map unit; 1000 = km).
  double horizontal_unit_m = 1000.0;
  /// Ground from an elevation raster, already on this spec's grid; when set, it replaces
  /// the analytic layers (base_terrain and peaks must then be empty). Shared because it is
  /// immutable and large.
  std::shared_ptr<const GridTerrain> elevation;
  std::filesystem::path elevation_file;
  std::optional<BaseTerrain> base_terrain;
  std::vector<Peak> peaks;
  std::vector<Threat> threats;
  /// A gridded threat probability (a user's own, from numpy say) combined with the
  /// threats' as one more factor of eq. 11's product; shared because it is immutable and
  /// may be large (compared by identity, like the elevation grid).
  std::shared_ptr<const ThreatGrid> threat_grid;
  std::vector<Building> buildings;
  std::vector<NoFlyZone> no_fly_zones;
  /// The most the map's grids may take, bytes (map_grid_bytes; the scenario's
  /// map.memory_budget_mb).
  double memory_budget_bytes = default_map_memory_budget_bytes;
  /// When the floor is dilated: the same results either way (the scenario's map.floor_build).
  FloorBuild floor_build = FloorBuild::automatic;

  /// Layer by layer; the elevation and threat grids are compared by identity (it is shared and
  /// immutable, and comparing 10^7 samples would cost what it is meant to save).
  friend bool operator==(const MapSpec&, const MapSpec&) = default;
};

}  // namespace uavplan
