// `uavplan export` and `uavplan map` run as a user would: files appear, GDAL opens them,
// bad input exits 2 with a message, the default origin is announced.
#include <gtest/gtest.h>
#include <gdal_priv.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path data_dir = UAVPLAN_TEST_DATA_DIR;
const fs::path source_dir = UAVPLAN_SOURCE_DIR;

using uavplan::cli_test::CliRun;
using uavplan::cli_test::contains;
using uavplan::cli_test::quoted;
using uavplan::cli_test::run;

/// A run directory as `plan` leaves it: scenario.yaml and trajectory.csv.
fs::path run_directory(const std::string& name, const fs::path& scenario) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan_cli_export_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(scenario, dir / "scenario.yaml");
  fs::copy_file(data_dir / "feasible.csv", dir / "trajectory.csv");
  return dir;
}

TEST(CliExport, AllFormatsIntoTheRunDirectory) {
  const fs::path dir = run_directory("all", source_dir / "scenarios" / "paper-mountain.yaml");
  const CliRun r = run("export " + quoted(dir.string()) + " --format all");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "warning")) << r.output;  // the scene has an origin
  for (const char* name : {"mission.plan", "mission.waypoints", "mission.kml", "mission.geojson", "mission.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
    EXPECT_TRUE(contains(r.output, name)) << r.output;
  }
  std::ifstream plan(dir / "mission.plan");
  const auto json = nlohmann::json::parse(plan);
  EXPECT_EQ(json["fileType"], "Plan");
  EXPECT_EQ(json["mission"]["items"].size(), 3u);  // feasible.csv holds 3 waypoints
  fs::remove_all(dir);
}

TEST(CliExport, OutDirectoryRepeatedFormatsAndDefaultOriginWarning) {
  // flat-box.yaml has no geo_origin: the default one is used, with a warning.
  const fs::path dir = run_directory("out", data_dir / "flat-box.yaml");
  const fs::path out = dir / "exports";
  const CliRun r =
      run("export " + quoted(dir.string()) + " --format kml --format wpl,geojson --out " + quoted(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning")) << r.output;
  EXPECT_TRUE(contains(r.output, "default origin")) << r.output;
  EXPECT_TRUE(fs::is_regular_file(out / "mission.kml"));
  EXPECT_TRUE(fs::is_regular_file(out / "mission.waypoints"));
  EXPECT_TRUE(fs::is_regular_file(out / "mission.geojson"));
  EXPECT_FALSE(fs::exists(out / "mission.plan"));
  fs::remove_all(dir);
}

TEST(CliExport, BadInputExitsTwoWithAMessage) {
  const CliRun missing = run("export /nonexistent/run --format kml");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(contains(missing.output, "/nonexistent/run")) << missing.output;

  const fs::path dir = run_directory("bad", data_dir / "flat-box.yaml");
  const CliRun format = run("export " + quoted(dir.string()) + " --format shapefile");
  EXPECT_EQ(format.exit_code, 2) << format.output;
  EXPECT_TRUE(contains(format.output, "--format")) << format.output;

  fs::remove(dir / "trajectory.csv");
  const CliRun no_waypoints = run("export " + quoted(dir.string()) + " --format kml");
  EXPECT_EQ(no_waypoints.exit_code, 2) << no_waypoints.output;
  EXPECT_TRUE(contains(no_waypoints.output, "waypoints.csv")) << no_waypoints.output;

  fs::remove(dir / "scenario.yaml");
  const CliRun no_scenario = run("export " + quoted(dir.string()) + " --format kml");
  EXPECT_EQ(no_scenario.exit_code, 2) << no_scenario.output;
  EXPECT_TRUE(contains(no_scenario.output, "scenario.yaml")) << no_scenario.output;
  fs::remove_all(dir);
}

TEST(CliExport, UnwritableOutputsExitTwoWithOneLine) {
  // A file where the output directory should be, for export and for map.
  const fs::path dir = run_directory("unwritable", data_dir / "flat-box.yaml");
  const std::string blocked = quoted((dir / "scenario.yaml" / "out").string());
  const CliRun e = run("export " + quoted(dir.string()) + " --format kml --out " + blocked);
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_TRUE(contains(e.output, "--out")) << e.output;
  const CliRun m = run("map " + quoted((data_dir / "flat-box.yaml").string()) + " --out " +
                       quoted((dir / "scenario.yaml" / "map.tif").string()));
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_FALSE(contains(m.output, "ERROR 4")) << m.output;  // GDAL's own line is not printed
  fs::remove_all(dir);
}

TEST(CliExport, PlanWritesMissionFilesWithExportOption) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan_cli_plan_export_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const CliRun r = run("plan " + quoted((data_dir / "flat-box.yaml").string()) + " --out " + quoted(dir.string()) +
                       " --export wpl --export geojson");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "mission.waypoints"));
  EXPECT_TRUE(fs::is_regular_file(dir / "mission.geojson"));
  EXPECT_FALSE(fs::exists(dir / "mission.kml"));
  fs::remove_all(dir);

  // A bad name fails before any planning, naming the option.
  const CliRun bad = run("plan " + quoted((data_dir / "flat-box.yaml").string()) + " --out " + quoted(dir.string()) +
                         " --export shapefile");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(contains(bad.output, "--export")) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
  fs::remove_all(dir);
}

TEST(CliMap, WritesAGeoTiffGdalOpens) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan_cli_map_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path tif = dir / "map.tif";
  const CliRun r = run("map " + quoted((data_dir / "flat-box.yaml").string()) + " --out " + quoted(tif.string()) +
                       " --resolution 200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "default origin")) << r.output;
  GDALAllRegister();
  GDALDataset* ds = GDALDataset::FromHandle(GDALOpen(tif.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), 51);  // 10 km / 200 m + 1
  EXPECT_EQ(ds->GetRasterCount(), 6);
  float centre = 0;  // the 300 m tower at (5000, 5000): column 25, row 25
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 25, 25, 1, 1, &centre, 1, 1, GDT_Float32, 0, 0, nullptr), CE_None);
  EXPECT_NEAR(centre, 300.0, 1e-3);
  // Band 1 is the physical height; band 6 the configuration-space floor, which a tower
  // also sets within the lateral margin outside its walls.
  EXPECT_STREQ(ds->GetRasterBand(6)->GetDescription(), "clearance_floor_m");
  GDALClose(GDALDataset::ToHandle(ds));

  const CliRun bad = run("map " + quoted((data_dir / "flat-box.yaml").string()) + " --out " + quoted(tif.string()) +
                         " --resolution -5");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  const CliRun none = run("map /nonexistent.yaml");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  fs::remove_all(dir);
}

}  // namespace
