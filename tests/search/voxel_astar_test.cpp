#include "uavplan/search/voxel_astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "uavplan/formats/moving_ai.hpp"

namespace uavplan {
namespace {

const std::string data_dir = UAVPLAN_SHARED_DATA_DIR;
constexpr double sqrt2 = 1.4142135623730951;
constexpr double sqrt3 = 1.7320508075688772;

bool adjacent_and_free(const VoxelMap& map, const LatticeCell& a, const LatticeCell& b) {
  const int dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1) return false;
  // Every voxel of the unit box the move spans must be free (no corner cutting).
  for (int ix = 0; ix <= std::abs(dx); ++ix)
    for (int iy = 0; iy <= std::abs(dy); ++iy)
      for (int iz = 0; iz <= std::abs(dz); ++iz)
        if (map.blocked(a.x + ix * dx, a.y + iy * dy, a.z + iz * dz)) return false;
  return true;
}

double path_length(const std::vector<LatticeCell>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int axes = (path[i].x != path[i - 1].x) + (path[i].y != path[i - 1].y) + (path[i].z != path[i - 1].z);
    len += axes == 1 ? 1.0 : axes == 2 ? sqrt2 : sqrt3;
  }
  return len;
}

TEST(VoxelAStar, OpenSpaceLengthIsTheOctileDistance) {
  const VoxelMap map(12, 9, 7);
  VoxelAStar astar(map);
  const LatticeCell a{1, 2, 3}, b{10, 7, 0};
  const VoxelPathResult r = astar.solve(a, b);
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, octile_distance_3d(a, b), 1e-12);
  EXPECT_NEAR(r.length, sqrt3 * 3 + sqrt2 * 2 + 4, 1e-12);
  EXPECT_EQ(r.path.front(), a);
  EXPECT_EQ(r.path.back(), b);
}

TEST(VoxelAStar, FaceDiagonalNeedsBothCardinalNeighboursFree) {
  VoxelMap map(2, 2, 1);
  map.set_blocked(1, 0, 0);
  VoxelAStar astar(map);
  const VoxelPathResult r = astar.solve({0, 0, 0}, {1, 1, 0});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, 2.0, 1e-12);  // around the corner, not sqrt 2 across it
}

TEST(VoxelAStar, BodyDiagonalNeedsAllSixIntermediatesFree) {
  VoxelMap map(2, 2, 2);
  map.set_blocked(1, 1, 0);  // one face-diagonal intermediate; all cardinals are free
  VoxelAStar astar(map);
  const VoxelPathResult r = astar.solve({0, 0, 0}, {1, 1, 1});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, 1.0 + sqrt2, 1e-12);
  for (std::size_t i = 1; i < r.path.size(); ++i) { EXPECT_TRUE(adjacent_and_free(map, r.path[i - 1], r.path[i])); }
}

TEST(VoxelAStar, WalledInGoalIsExhaustedAndBlockedEndsFindNothing) {
  VoxelMap map(9, 9, 9);
  for (int x = 3; x <= 5; ++x)
    for (int y = 3; y <= 5; ++y)
      for (int z = 3; z <= 5; ++z)
        if (x != 4 || y != 4 || z != 4) map.set_blocked(x, y, z);
  VoxelAStar astar(map);
  const VoxelPathResult r = astar.solve({0, 0, 0}, {4, 4, 4});
  EXPECT_EQ(r.status, SearchStatus::Exhausted);
  EXPECT_TRUE(r.path.empty());
  EXPECT_TRUE(std::isinf(r.length));
  EXPECT_EQ(astar.solve({3, 3, 3}, {0, 0, 0}).status, SearchStatus::Exhausted);
  EXPECT_EQ(astar.solve({0, 0, 0}, {9, 0, 0}).status, SearchStatus::Exhausted);
  // The workspace is clean afterwards.
  EXPECT_NEAR(astar.solve({0, 0, 0}, {8, 0, 0}).length, 8.0, 1e-12);
}

TEST(VoxelAStar, NodeBudgetStopsAndTheNextRunIsUnaffected) {
  const VoxelMap map(30, 30, 30);
  VoxelAStar astar(map);
  SearchLimits tight;
  tight.max_expansions = 3;
  EXPECT_EQ(astar.solve({0, 0, 0}, {29, 29, 29}, tight).status, SearchStatus::NodeBudget);
  const VoxelPathResult r = astar.solve({0, 0, 0}, {29, 29, 29});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, 29 * sqrt3, 1e-9);
}

TEST(VoxelAStar, TwoDimensionalMapIsEightConnectedWithoutCornerCutting) {
  // 2D maps are Z = 1 voxel maps: the 26 moves reduce to 8.
  VoxelMap map(5, 3, 1);
  map.set_blocked(2, 0, 0);
  map.set_blocked(2, 1, 0);
  VoxelAStar astar(map);
  const VoxelPathResult r = astar.solve({0, 0, 0}, {4, 0, 0});
  ASSERT_TRUE(r.found());
  // Through the gap in row 2; the diagonals next to the wall are refused.
  EXPECT_NEAR(r.length, 4.0 + 2.0 * sqrt2, 1e-12);
}

/// Problems spread over the whole file (the files are sorted by bucket, i.e. by length).
std::vector<std::size_t> spread(std::size_t count, std::size_t take) {
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < take; ++k) idx.push_back((2 * k + 1) * count / (2 * take));
  return idx;
}

void expect_benchmark_lengths(const std::string& map_name, std::size_t take) {
  const VoxelMap map = read_voxel_map(data_dir + "/voxel3d/" + map_name);
  const VoxelScenarioFile scen = read_voxel_scenarios(data_dir + "/voxel3d/" + map_name + ".3dscen");
  ASSERT_EQ(scen.map_name, map_name);
  VoxelAStar astar(map);
  for (const std::size_t i : spread(scen.problems.size(), take)) {
    const VoxelBenchmarkProblem& p = scen.problems[i];
    const VoxelPathResult r = astar.solve(p.start, p.goal);
    ASSERT_TRUE(r.found()) << map_name << " line " << p.line;
    EXPECT_NEAR(r.length, p.optimal_length, 1e-4) << map_name << " line " << p.line;
    EXPECT_NEAR(path_length(r.path), r.length, 1e-9);
    EXPECT_EQ(r.path.front(), p.start);
    EXPECT_EQ(r.path.back(), p.goal);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      ASSERT_TRUE(adjacent_and_free(map, r.path[k - 1], r.path[k])) << map_name << " line " << p.line;
    }
  }
}

TEST(VoxelAStarBenchmark, ReproducesSimpleOptimalLengths) { expect_benchmark_lengths("Simple.3dmap", 12); }
TEST(VoxelAStarBenchmark, ReproducesComplexOptimalLengths) { expect_benchmark_lengths("Complex.3dmap", 10); }
TEST(VoxelAStarBenchmark, ReproducesDA1OptimalLengths) { expect_benchmark_lengths("DA1.3dmap", 6); }

void expect_grid_lengths(const std::string& map_name, std::size_t take) {
  const VoxelMap map = read_grid_map_2d(data_dir + "/grid2d/" + map_name);
  const auto problems = read_grid_scenarios_2d(data_dir + "/grid2d/" + map_name + ".scen");
  VoxelAStar astar(map);
  for (const std::size_t i : spread(problems.size(), take)) {
    const GridBenchmarkProblem& p = problems[i];
    ASSERT_EQ(p.map_width, map.size_x());
    ASSERT_EQ(p.map_height, map.size_y());
    const VoxelPathResult r = astar.solve(p.start, p.goal);
    ASSERT_TRUE(r.found()) << map_name << " line " << p.line;
    // arena.map.scen has 5 decimals.
    EXPECT_NEAR(r.length, p.optimal_length, 1e-4) << map_name << " line " << p.line;
  }
}

TEST(VoxelAStarBenchmark, ReproducesGrid2dOptimalLengths) {
  expect_grid_lengths("arena.map", 20);
  expect_grid_lengths("maze512-32-9.map", 2);
}

}  // namespace
}  // namespace uavplan
