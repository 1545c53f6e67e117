#pragma once

namespace uavplan {

/// When the planning map dilates its configuration-space floor (LazyDilatedGrid). Either
/// way every query answers bit for bit the same (tests/map/floor_build_test.cpp,
/// tests/cli/lazy_map_cli_test.cpp); only the time and memory of a command differ.
enum class FloorBuild {
  /// whole up to whole_floor_max_nodes, on_demand above: a small map is read almost
  /// everywhere by a search (the paper scenes took 1.3x as long lazily), a large one along
  /// a corridor (docs/performance.md, "A floor dilated where it is read").
  automatic,
  /// Dilated everywhere when the map is built.
  whole,
  /// Dilated a tile at a time where a query first reads.
  on_demand,
};

/// Largest map (nodes per layer) that FloorBuild::automatic dilates whole: the paper scenes
/// and real-gabon (0.15-0.2 million nodes) are far below, the Finnish corridor (4 million
/// nodes at 100 m) above.
inline constexpr double whole_floor_max_nodes = 1048576.0;

}  // namespace uavplan
