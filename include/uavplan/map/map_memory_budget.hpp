#pragma once
#include <string>

namespace uavplan {

struct MapSpec;

/// What bounds the size of a map (issue 34): the memory of its grids, not a count of
/// nodes. A map whose grids would need more than its spec's memory_budget_bytes is
/// refused before anything is allocated, by the loader with the field that sets it
/// (map.memory_budget_mb) and by the map itself.
inline constexpr double default_map_memory_budget_bytes = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// Whether the planning map over `spec` dilates its floor and fuses its threats where they
/// are read (MapSpec::floor_build; automatic: above whole_floor_max_nodes nodes).
bool floor_built_where_read(const MapSpec& spec);
/// Whether it samples its ground where read too: analytic ground (no raster) on a map
/// built where read (AnalyticGroundFiller).
bool ground_sampled_where_read(const MapSpec& spec);

/// The memory the planning map over `spec` keeps resident when it is built, bytes: 8 bytes
/// a node and the block summaries for each grid built whole (the ground, its low envelope
/// and the floor, the threat field and the fused layer when the spec has threats, a
/// raster's high envelope when it has one of its own), and for a grid filled where read its
/// block summary and tile flags alone (0.27 bytes a node). Not counted: a grid filled where
/// read also reserves 8 bytes a node of address space (calloc's zeros, untouched until
/// read), as does the grid holding a lazily sampled map's shape, so a system that does not
/// overcommit (vm.overcommit_memory=2) must commit those too. A grid filled where read then
/// takes 8 KB a tile it reads (32 x 32 nodes), and nothing evicts them: such a map is
/// bounded by the tiles its queries read, which the budget does not bound
/// (docs/performance.md, "Scaling"). A run's maps derived in flight share the grids built
/// whole until a pop-up threat changes one; of a map built where read they share the ground,
/// but each derived map dilates a floor of its own (its summary and flags again, and the
/// tiles it reads).
/// `ground_sampled_whole`: the ground comes whole from elsewhere (a raster not read yet, a
/// TerrainSource given to the map), whatever the spec says.
double map_grid_bytes(const MapSpec& spec, bool ground_sampled_whole = false);

/// The memory map_grid_bytes counts for the map over `spec` built whole (floor_build: whole),
/// bytes: what a reader of every node (validate, a figure) makes a map built where read fill.
double whole_map_grid_bytes(const MapSpec& spec);
/// Throws InputError naming map.memory_budget_mb when `reader` (a command, a figure) would
/// fill every node of the map over `spec` past its budget: a map built where read whose
/// whole build would exceed it is refused, not run out of memory. `file`: the scenario's,
/// for the message.
void require_whole_map_within_budget(const MapSpec& spec, const std::string& reader, const std::string& file = "");

/// Bytes a node of the plainest map takes (ground, low envelope, floor and their summaries),
/// for callers that hold a grid of nodes without a spec (an exported raster, an array
/// given from Python) and bound it by the same budget.
double plainest_map_bytes_per_node();

}  // namespace uavplan
