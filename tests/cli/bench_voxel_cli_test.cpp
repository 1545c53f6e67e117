// Runs `uavplan bench-voxel` as a user would, on the Moving AI benchmark files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const std::string data_dir = UAVPLAN_SHARED_DATA_DIR;

using uavplan::cli_test::CliRun;
using uavplan::cli_test::contains;
using uavplan::cli_test::quoted;
using uavplan::cli_test::run;

TEST(BenchVoxelCli, ArenaGridMatchesEveryOptimalLength) {
  const CliRun r = run("bench-voxel '" + data_dir + "/grid2d/arena.map.scen'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 160/160"), std::string::npos) << r.output;
}

TEST(BenchVoxelCli, VoxelSampleMatchesAndTheMapIsFoundNextToTheScenarios) {
  const CliRun r = run("bench-voxel '" + data_dir + "/voxel3d/Simple.3dmap.3dscen' --stride 500 --limit 15");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 15/15"), std::string::npos) << r.output;
}

TEST(BenchVoxelCli, MismatchExitsOneAndMalformedInputExitsTwo) {
  // The file lists lengths to 8 decimals, so a zero tolerance cannot match.
  const CliRun strict = run("bench-voxel '" + data_dir + "/voxel3d/Simple.3dmap.3dscen' --limit 2 --tolerance 0");
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_NE(strict.output.find("mismatch at line 3"), std::string::npos) << strict.output;

  const std::string real_map = data_dir + "/voxel3d/Simple.3dmap";
  ASSERT_TRUE(fs::is_regular_file(real_map)) << real_map;
  const fs::path scratch = fs::temp_directory_path() / ("uavplan_bench_voxel_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  const fs::path good = scratch / "good.3dscen";
  const fs::path bad = scratch / "bad.3dscen";
  // The first problem of Simple.3dmap.3dscen, with its optimal length.
  std::ofstream(good) << "version 1\nSimple.3dmap\n56 76 52 48 85 45 15.31710829 1.054\n";
  std::ofstream(bad) << "version 1\nSimple.3dmap\n1 2 3 4 5\n";

  // The same file against the real map solves; against a missing one it is bad input that
  // names the missing map, not the scenario file; a malformed line names the file and line.
  const CliRun solved = run("bench-voxel " + quoted(good.string()) + " --map " + quoted(real_map));
  EXPECT_EQ(solved.exit_code, 0) << solved.output;
  EXPECT_TRUE(contains(solved.output, "matched 1/1")) << solved.output;
  const std::string no_map = (scratch / "no-such.3dmap").string();
  const CliRun missing = run("bench-voxel " + quoted(good.string()) + " --map " + quoted(no_map));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(contains(missing.output, no_map)) << missing.output;
  EXPECT_TRUE(contains(missing.output, "cannot open file")) << missing.output;
  const CliRun malformed = run("bench-voxel " + quoted(bad.string()) + " --map " + quoted(real_map));
  EXPECT_EQ(malformed.exit_code, 2) << malformed.output;
  EXPECT_TRUE(contains(malformed.output, bad.string())) << malformed.output;
  EXPECT_TRUE(contains(malformed.output, "line 3")) << malformed.output;
  fs::remove_all(scratch);

  // An existing file of the wrong kind is refused for its kind.
  const std::string sources = data_dir + "/SOURCES.md";
  ASSERT_TRUE(fs::is_regular_file(sources)) << sources;
  const CliRun wrong_kind = run("bench-voxel " + quoted(sources));
  EXPECT_EQ(wrong_kind.exit_code, 2) << wrong_kind.output;
  EXPECT_TRUE(contains(wrong_kind.output, sources)) << wrong_kind.output;
  EXPECT_TRUE(contains(wrong_kind.output, "expected a .3dscen or .scen file")) << wrong_kind.output;
}

}  // namespace
