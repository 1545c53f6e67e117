// libFuzzer target: the Moving AI 3D readers, parse_voxel_map (.3dmap) and
// parse_voxel_scenarios (.3dscen). Each input is read as both: the wrong one fails on the
// first line, so one corpus serves both. fuzz_input.hpp caps the input at 1 MiB.
//
// A .3dmap lists only the blocked voxels, so its size line alone decides the allocation:
// the reader accepts up to VoxelMap::max_voxels (2^31, 2 GiB of bytes) by design, which a
// 20-byte input can ask for. Maps declaring more than 2^18 voxels (64^3, the largest seed)
// but no more than the limit are skipped here: libFuzzer's memory limit would report that
// design, and allocating and filling the grid (up to 16 MiB below 2^24) was about half of
// the target's time, while the reader runs the same code for any size. Sizes beyond the
// limit still reach the reader, which must refuse them.
// Oracles, for every accepted input: a map of positive sizes, at most max_voxels, one
// byte per voxel; problems with non-negative cells and finite, non-negative lengths.
#include <charconv>
#include <cmath>
#include <cstdint>

#include "oracles.hpp"
#include "uavplan/formats/moving_ai.hpp"

namespace {

constexpr double max_fuzzed_voxels = double(std::uint64_t(1) << 18);

/// The size X*Y*Z the first line declares ("voxel X Y Z", blanks and tabs between), or 0.
double declared_voxels(std::string_view text) {
  text = text.substr(0, text.find('\n'));
  double product = 1.0;
  int numbers = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
    if (i == start) break;
    std::int32_t v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + start, text.data() + i, v);
    if (ec == std::errc() && ptr == text.data() + i) {
      product *= double(v);
      ++numbers;
    }
  }
  return numbers == 3 ? product : 0.0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = uavplan::fuzz::as_text(data, size);
  const double voxels = declared_voxels(text);
  if (voxels <= double(uavplan::VoxelMap::max_voxels) && voxels > max_fuzzed_voxels) return 0;
  using namespace uavplan::fuzz;
  if (const auto map =
          accepted(data, size, [](std::string_view t) { return uavplan::parse_voxel_map(t, "fuzz.3dmap"); }))
    UAVPLAN_ORACLE("3d map: sizes", map->size_x() > 0 && map->size_y() > 0 && map->size_z() > 0 &&
                                        double(map->voxel_count()) <= double(uavplan::VoxelMap::max_voxels) &&
                                        map->voxel_count() == std::size_t(map->size_x()) * std::size_t(map->size_y()) *
                                                                  std::size_t(map->size_z()));
  if (const auto scen =
          accepted(data, size, [](std::string_view t) { return uavplan::parse_voxel_scenarios(t, "fuzz.3dscen"); })) {
    for (const auto& p : scen->problems)
      UAVPLAN_ORACLE("3d scen: problem", p.start.x >= 0 && p.start.y >= 0 && p.start.z >= 0 && p.goal.x >= 0 &&
                                             p.goal.y >= 0 && p.goal.z >= 0 &&
                                             finite_in(p.optimal_length, 0.0, INFINITY) &&
                                             finite_in(p.heuristic_ratio, 0.0, INFINITY));
  }
  return 0;
}
