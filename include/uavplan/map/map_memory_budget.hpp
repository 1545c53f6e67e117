#pragma once

namespace uavplan {

struct MapSpec;

/// What bounds the size of a map (issue 34): the memory of its grids, not a count of
/// nodes. A map whose grids would need more than its spec's memory_budget_bytes is
/// refused before anything is allocated, by the loader with the field that sets it
/// (map.memory_budget_mb) and by the map itself.
inline constexpr double default_map_memory_budget_bytes = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// The most the planning map over `spec` holds in its grids, bytes: 8 bytes a node for the
/// ground, its low envelope and the floor (counted whole, as a query of the whole floor may
/// dilate it all), the threat field and the fused layer when the spec has threats (a map
/// without any leaves the field's zero pages untouched and fuses nothing), a raster's high
/// envelope when it has one of its own, and the block summaries. A run's maps derived in
/// flight share these grids until a pop-up threat changes one.
double map_grid_bytes(const MapSpec& spec);

/// Bytes a node of the plainest map takes (ground, low envelope, floor and their summaries),
/// for callers that hold a grid of nodes without a spec (an exported raster, an array
/// given from Python) and bound it by the same budget.
double plainest_map_bytes_per_node();

}  // namespace uavplan
