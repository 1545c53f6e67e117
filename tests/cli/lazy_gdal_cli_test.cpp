// GDAL is loaded on first use (src/geo/gdal_library.hpp): with the library made unloadable
// through UAVPLAN_GDAL_LIBRARY, every command that needs no raster, KML or GeoTIFF still
// works, and each of the three that do fails with exit code 2 and one line naming the
// file, the field and the library. Each case is paired with the same command with GDAL
// loadable, so that a failure for another reason cannot pass for the one under test.
// (tests/cli/no_gdal_at_start_up.cmake checks that the program does not link libgdal.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace uavplan::cli_test;

namespace {

const std::string missing_library = "/nonexistent/uavplan-test/libgdal-missing.so";

/// Sets UAVPLAN_GDAL_LIBRARY for the programs this test starts, unset again on exit.
class GdalLibraryOverride {
 public:
  explicit GdalLibraryOverride(const std::string& name) { ::setenv("UAVPLAN_GDAL_LIBRARY", name.c_str(), 1); }
  ~GdalLibraryOverride() { ::unsetenv("UAVPLAN_GDAL_LIBRARY"); }
  GdalLibraryOverride(const GdalLibraryOverride&) = delete;
  GdalLibraryOverride& operator=(const GdalLibraryOverride&) = delete;
};

std::string scenario(const std::string& name) {
  return quoted((fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / name).string());
}

/// A scenario without raster whose no-fly zone comes from a KML file, in a fresh directory.
fs::path kml_scenario(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "zone.kml") << R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><Placemark><name>box</name>
<Polygon><outerBoundaryIs><LinearRing><coordinates>
-122.110,47.655 -122.100,47.655 -122.100,47.665 -122.110,47.665 -122.110,47.655
</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></Document></kml>
)";
  std::ofstream(dir / "kml.yaml") << "format_version: 1\n"
                                     "geo_origin: {latitude_deg: 47.66, longitude_deg: -122.105, altitude_m: 0}\n"
                                     "map:\n"
                                     "  bounds: {x_min_m: -3000, x_max_m: 3000, y_min_m: -3000, y_max_m: 3000}\n"
                                     "  resolution_m: 50\n"
                                     "  airspace: [{file: zone.kml}]\n"
                                     "vehicle: {ceiling: {reference: above_datum, value_m: 500}}\n"
                                     "start: {x_m: -2500, y_m: -2500, z_m: 100}\n"
                                     "goal: {x_m: 2500, y_m: 2500, z_m: 100}\n";
  return dir / "kml.yaml";
}

void expect_gdal_refusal(const CliRun& r, const std::string& file, const std::string& field) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.err, file)) << r.err;
  EXPECT_TRUE(contains(r.err, field)) << r.err;
  EXPECT_TRUE(contains(r.err, "GDAL is needed here")) << r.err;
  EXPECT_TRUE(contains(r.err, missing_library)) << r.err;
}

}  // namespace

TEST(LazyGdalCli, ScenariosWithoutGdalInputsNeverLoadIt) {
  const fs::path out = fresh_dir("lazy-gdal-run");
  const GdalLibraryOverride unloadable(missing_library);
  EXPECT_EQ(run("--version").exit_code, 0);
  const CliRun validated = run("validate " + scenario("paper-mountain.yaml"));
  EXPECT_EQ(validated.exit_code, 0) << validated.output;
  const CliRun flown = run("run " + scenario("paper-mountain.yaml") + " --out " + quoted(out.string()));
  EXPECT_EQ(flown.exit_code, 0) << flown.output;
  EXPECT_TRUE(contains(flown.out, "result    SUCCESS")) << flown.out;
  // The urban scene has buildings and zones given in the file: no GDAL either.
  const CliRun urban = run("validate " + scenario("paper-urban.yaml"));
  EXPECT_EQ(urban.exit_code, 0) << urban.output;
  fs::remove_all(out);
}

TEST(LazyGdalCli, AnElevationRasterNeedsGdalAndSaysSoWhenItCannotBeLoaded) {
  ASSERT_EQ(run("validate " + scenario("real-gabon.yaml")).exit_code, 0) << "GDAL loadable: accepted";
  const GdalLibraryOverride unloadable(missing_library);
  expect_gdal_refusal(run("validate " + scenario("real-gabon.yaml")), "real-gabon.yaml", "map.elevation");
}

TEST(LazyGdalCli, AKmlAirspaceFileNeedsGdalAndSaysSoWhenItCannotBeLoaded) {
  const fs::path dir = fresh_dir("lazy-gdal-kml");
  const std::string yaml = quoted(kml_scenario(dir).string());
  const CliRun loaded = run("validate " + yaml);
  ASSERT_EQ(loaded.exit_code, 0) << loaded.output;
  {
    const GdalLibraryOverride unloadable(missing_library);
    expect_gdal_refusal(run("validate " + yaml), "zone.kml", "GDAL is needed here");
  }
  fs::remove_all(dir);
}

TEST(LazyGdalCli, TheGeoTiffMapNeedsGdalAndLeavesNoFileWhenItCannotBeLoaded) {
  const fs::path dir = fresh_dir("lazy-gdal-map");
  fs::create_directories(dir);
  const fs::path tif = dir / "map.tif";
  const std::string command = "map " + scenario("paper-mountain.yaml") + " --out " + quoted(tif.string());
  {
    const GdalLibraryOverride unloadable(missing_library);
    expect_gdal_refusal(run(command), tif.string(), "--out");
    EXPECT_TRUE(fs::is_empty(dir)) << "nothing written, no temporary file left";
  }
  const CliRun written = run(command);
  EXPECT_EQ(written.exit_code, 0) << written.output;
  EXPECT_TRUE(fs::is_regular_file(tif));
  fs::remove_all(dir);
}

TEST(LazyGdalCli, ALibraryThatIsNotGdalIsRefusedByName) {
  // Loads, but has none of GDAL's entry points.
  const GdalLibraryOverride not_gdal("libm.so.6");
  const CliRun r = run("validate " + scenario("real-gabon.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.err, "map.elevation")) << r.err;
  EXPECT_TRUE(contains(r.err, "libm.so.6 lacks CPLPushErrorHandler")) << r.err;
}
