#include "uavplan/formats/moving_ai.hpp"

#include <gtest/gtest.h>

#include <string>

#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

const std::string data_dir = UAVPLAN_SHARED_DATA_DIR;

/// The InputError's field (the line) for a malformed text, or "" when nothing was thrown.
template <class Parse>
std::string error_field(Parse parse) {
  try {
    parse();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t");
    EXPECT_FALSE(e.reason().empty());
    return e.field();
  }
  return "";
}

TEST(MovingAiVoxelMap, ReadsSimpleBenchmarkMap) {
  const VoxelMap map = read_voxel_map(data_dir + "/voxel3d/Simple.3dmap");
  EXPECT_EQ(map.size_x(), 105);
  EXPECT_EQ(map.size_y(), 132);
  EXPECT_EQ(map.size_z(), 105);
  EXPECT_EQ(map.blocked_count(), 512u);
  EXPECT_TRUE(map.blocked(-1, 0, 0));
  EXPECT_TRUE(map.blocked(0, 132, 0));
  EXPECT_FALSE(map.blocked(0, 0, 0));
}

TEST(MovingAiVoxelMap, AcceptsCrlfAndMissingFinalNewline) {
  const VoxelMap map = parse_voxel_map("voxel 3 4 5\r\n1 2 3\r\n0 0 0", "t");
  EXPECT_EQ(map.size_x(), 3);
  EXPECT_EQ(map.size_z(), 5);
  EXPECT_EQ(map.blocked_count(), 2u);
  EXPECT_TRUE(map.blocked(1, 2, 3));
  EXPECT_TRUE(map.blocked(0, 0, 0));
  EXPECT_FALSE(map.blocked(2, 3, 4));
}

TEST(MovingAiVoxelMap, RejectsMalformedInputNamingTheLine) {
  EXPECT_EQ(error_field([] { parse_voxel_map("", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxl 3 3 3\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 0 3\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 x 3\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 3 3\n1 1\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 3 3\n1 1 1\n1 3 1\n", "t"); }), "line 3");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 3 3\n1 -1 1\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 3 3\n1 1 1.5\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 3 3 3\n\n1 1 1\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([] { parse_voxel_map("voxel 5000 5000 5000\n", "t"); }), "line 1");
}

TEST(MovingAiVoxelScenarios, ReadsBenchmarkScenarioFile) {
  const VoxelScenarioFile s = read_voxel_scenarios(data_dir + "/voxel3d/Simple.3dmap.3dscen");
  EXPECT_EQ(s.map_name, "Simple.3dmap");
  ASSERT_EQ(s.problems.size(), 10000u);
  const VoxelBenchmarkProblem& p = s.problems.front();
  EXPECT_EQ(p.start, (LatticeCell{56, 76, 52}));
  EXPECT_EQ(p.goal, (LatticeCell{48, 85, 45}));
  EXPECT_DOUBLE_EQ(p.optimal_length, 15.31710829);
  EXPECT_DOUBLE_EQ(p.heuristic_ratio, 1.054);
  EXPECT_EQ(p.line, 3u);
}

TEST(MovingAiVoxelScenarios, RejectsMalformedInputNamingTheLine) {
  const std::string head = "version 1\nm.3dmap\n";
  EXPECT_EQ(error_field([] { parse_voxel_scenarios("version 2\nm\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_scenarios("versio 1\nm\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_voxel_scenarios("version 1\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "1 2 3 4 5 6 7.5\n", "t"); }), "line 3");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "1 2 3 4 5 6 7.5 1 9\n", "t"); }), "line 3");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "1 2 3 4 5 6 7.5 1\n1 2 3 4 5 a 1 1", "t"); }), "line 4");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "1 2 3 4 5 6 nan 1\n", "t"); }), "line 3");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "1 2 3 4 5 6 -2 1\n", "t"); }), "line 3");
  EXPECT_EQ(error_field([&] { parse_voxel_scenarios(head + "-1 2 3 4 5 6 2 1\n", "t"); }), "line 3");
}

TEST(MovingAiVoxelScenarios, AcceptsCrlfAndTrailingBlankLines) {
  const VoxelScenarioFile s = parse_voxel_scenarios("version 1\r\nm.3dmap\r\n1 2 3 4 5 6 7.5 1.25\r\n\r\n", "t");
  ASSERT_EQ(s.problems.size(), 1u);
  EXPECT_EQ(s.map_name, "m.3dmap");
  EXPECT_EQ(s.problems[0].goal, (LatticeCell{4, 5, 6}));
  EXPECT_DOUBLE_EQ(s.problems[0].optimal_length, 7.5);
}

TEST(MovingAiVoxelScenarios, ChecksProblemsAgainstTheMap) {
  VoxelMap map(4, 4, 4);
  map.set_blocked(1, 1, 1);
  const VoxelScenarioFile outside = parse_voxel_scenarios("version 1\nm\n0 0 0 3 3 3 1 1\n0 0 0 4 0 0 1 1\n", "t");
  EXPECT_EQ(error_field([&] { check_problems_fit_map(outside, map, "t"); }), "line 4");
  const VoxelScenarioFile blocked = parse_voxel_scenarios("version 1\nm\n1 1 1 3 3 3 1 1\n", "t");
  EXPECT_EQ(error_field([&] { check_problems_fit_map(blocked, map, "t"); }), "line 3");
}

TEST(MovingAiGrid2d, ReadsArenaMapAndScenarios) {
  const VoxelMap map = read_grid_map_2d(data_dir + "/grid2d/arena.map");
  EXPECT_EQ(map.size_x(), 49);
  EXPECT_EQ(map.size_y(), 49);
  EXPECT_EQ(map.size_z(), 1);
  EXPECT_TRUE(map.blocked(0, 0, 0));  // the top row is trees
  const auto problems = read_grid_scenarios_2d(data_dir + "/grid2d/arena.map.scen");
  ASSERT_EQ(problems.size(), 160u);
  EXPECT_EQ(problems[0].map_path, "maps/dao/arena.map");
  EXPECT_EQ(problems[0].start, (LatticeCell{1, 11, 0}));
  EXPECT_EQ(problems[0].goal, (LatticeCell{1, 12, 0}));
  EXPECT_DOUBLE_EQ(problems[0].optimal_length, 1.0);
}

TEST(MovingAiGrid2d, ParsesTerrainCharactersAndRejectsBadMaps) {
  const VoxelMap map = parse_grid_map_2d("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@G\r\nTSW", "t");
  EXPECT_FALSE(map.blocked(0, 0, 0));
  EXPECT_TRUE(map.blocked(1, 0, 0));
  EXPECT_FALSE(map.blocked(2, 0, 0));
  EXPECT_TRUE(map.blocked(0, 1, 0));
  EXPECT_FALSE(map.blocked(1, 1, 0));
  EXPECT_TRUE(map.blocked(2, 1, 0));
  const std::string head = "type octile\nheight 2\nwidth 3\nmap\n";
  EXPECT_EQ(error_field([] { parse_grid_map_2d("type tile\n", "t"); }), "line 1");
  EXPECT_EQ(error_field([] { parse_grid_map_2d("type octile\nwidth 3\n", "t"); }), "line 2");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(head + "...\n..\n", "t"); }), "line 6");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(head + "...\n", "t"); }), "line 6");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(head + "...\n.x.\n", "t"); }), "line 6");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(head + "...\n...\n...\n", "t"); }), "line 7");
  EXPECT_EQ(error_field([] { parse_grid_scenarios_2d("version 1\n0\tm\t3\t3\t0\t0\t1\n", "t"); }), "line 2");
}

// Found by fuzzing (docs/robustness.md): a 44-byte header asked for 46,000 x 46,000 cells
// and the reader allocated the 2 GiB grid before it found that no row follows. The rows
// are now checked before the map is allocated; the errors name the same lines as before.
TEST(MovingAiGrid2d, RefusesMissingRowsBeforeAllocatingTheMap) {
  const std::string huge = "type octile\nheight 46000\nwidth 46000\nmap\n";
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(huge, "t"); }), "line 5");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(huge + std::string(46000, '.') + "\n", "t"); }), "line 6");
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(huge + "..x\n", "t"); }), "line 5");
  // A broken last row is refused with its line, and a good map is filled as before.
  const std::string head = "type octile\nheight 2\nwidth 2\nmap\n";
  EXPECT_EQ(error_field([&] { parse_grid_map_2d(head + "..\n.?\n", "t"); }), "line 6");
  const VoxelMap map = parse_grid_map_2d(head + "@.\n.W\n", "t");
  EXPECT_EQ(map.blocked_count(), 2u);
  EXPECT_TRUE(map.blocked(0, 0, 0));
  EXPECT_TRUE(map.blocked(1, 1, 0));
}

TEST(MovingAiFiles, MissingFileIsAnInputError) {
  EXPECT_THROW(read_voxel_map(data_dir + "/voxel3d/no-such.3dmap"), InputError);
}

}  // namespace
}  // namespace uavplan
