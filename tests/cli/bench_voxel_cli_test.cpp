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
  const CliRun r =
      run("bench-voxel '" + data_dir + "/voxel3d/Simple.3dmap.3dscen' --stride 500 --limit 15");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 15/15"), std::string::npos) << r.output;
}

TEST(BenchVoxelCli, MismatchExitsOneAndMalformedInputExitsTwo) {
  // The file lists lengths to 8 decimals, so a zero tolerance cannot match.
  const CliRun strict = run("bench-voxel '" + data_dir +
                            "/voxel3d/Simple.3dmap.3dscen' --limit 2 --tolerance 0");
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_NE(strict.output.find("mismatch at line 3"), std::string::npos) << strict.output;

  const fs::path bad = fs::temp_directory_path() /
                       ("uavplan_bench_voxel_" + std::to_string(::getpid()) + ".3dscen");
  std::ofstream(bad) << "version 1\nSimple.3dmap\n1 2 3 4 5\n";
  const CliRun malformed =
      run("bench-voxel '" + bad.string() + "' --map '" + data_dir + "/voxel3d/Simple.3dmap'");
  fs::remove(bad);
  EXPECT_EQ(malformed.exit_code, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("line 3"), std::string::npos) << malformed.output;
  EXPECT_EQ(run("bench-voxel '" + data_dir + "/SOURCES.md'").exit_code, 2);
}

}  // namespace
