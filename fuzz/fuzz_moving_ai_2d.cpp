// libFuzzer target: the Moving AI 2D readers, parse_grid_map_2d (.map) and
// parse_grid_scenarios_2d (.scen). Each input is read as both: the wrong one fails on the
// first line, so one corpus serves both. fuzz_input.hpp caps the input at 1 MiB.
// Oracles, for every accepted input: a map of positive sizes, depth 1, one byte per cell;
// problems with non-negative sizes and cells and a finite, non-negative optimal length.
#include <cmath>

#include "oracles.hpp"
#include "uavplan/formats/moving_ai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  if (const auto map =
          accepted(data, size, [](std::string_view t) { return uavplan::parse_grid_map_2d(t, "fuzz.map"); }))
    UAVPLAN_ORACLE("2d map: sizes", map->size_x() > 0 && map->size_y() > 0 && map->size_z() == 1 &&
                                        map->voxel_count() == std::size_t(map->size_x()) * std::size_t(map->size_y()));
  if (const auto problems =
          accepted(data, size, [](std::string_view t) { return uavplan::parse_grid_scenarios_2d(t, "fuzz.scen"); })) {
    for (const auto& p : *problems)
      UAVPLAN_ORACLE("2d scen: problem", p.bucket >= 0 && p.map_width >= 0 && p.map_height >= 0 && p.start.x >= 0 &&
                                             p.start.y >= 0 && p.start.z == 0 && p.goal.x >= 0 && p.goal.y >= 0 &&
                                             p.goal.z == 0 && finite_in(p.optimal_length, 0.0, INFINITY));
  }
  return 0;
}
