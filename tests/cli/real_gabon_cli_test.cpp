// The shipped real scenario end to end (issue 9): `uavplan run scenarios/real-gabon.yaml
// --plot --export all`, then the exported GeoJSON path checked against the raw SRTM tile
// with the test's own reader (not the map code): clearance, ceiling and the restricted area.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/lon_lat_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace uavplan::cli_test;

namespace {

/// N00E010.hgt: 1201 x 1201 big-endian int16, row 0 at 1 N, column 0 at 10 E, 1/1200 degree.
class RawTile {
 public:
  explicit RawTile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() != 1201u * 1201u * 2u) return;
    heights_.resize(1201u * 1201u);
    for (std::size_t k = 0; k < heights_.size(); ++k) heights_[k] = std::int16_t((b[2 * k] << 8) | b[2 * k + 1]);
  }
  bool loaded() const { return !heights_.empty(); }
  /// The highest of the four samples around (lat, lon): nothing of the tile between them
  /// is higher.
  double highest_around(double lat, double lon) const {
    const double r = (1.0 - lat) * 1200.0, c = (lon - 10.0) * 1200.0;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    double h = -1e9;
    for (int dr = 0; dr <= 1; ++dr)
      for (int dc = 0; dc <= 1; ++dc) h = std::max(h, double(heights_[std::size_t(r0 + dr) * 1201 + (c0 + dc)]));
    return h;
  }

 private:
  std::vector<std::int16_t> heights_;
};

}  // namespace

TEST(RealGabonCli, RunsPlotsExportsAndClearsTheRawTerrainEverywhere) {
  const fs::path source = UAVPLAN_SOURCE_DIR;
  const fs::path out = fs::temp_directory_path() / ("uavplan-real-gabon-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const CliRun r = run("run " + quoted((source / "scenarios/real-gabon.yaml").string()) + " --out " +
                       quoted(out.string()) + " --plot --export all");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.out, "result    SUCCESS")) << r.out;
  EXPECT_TRUE(contains(r.out, "note      airspace 'gabon-airspace.geojson' features[1]")) << r.out;
  EXPECT_TRUE(contains(r.out, "pop-up radar")) << r.out;
  for (const char* f : {"figures/top.png", "figures/perspective.png", "figures/profile.png", "mission.plan",
                        "mission.waypoints", "mission.kml", "mission.geojson", "mission.csv"}) {
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  }

  const RawTile tile(fs::path(UAVPLAN_SHARED_DATA_DIR) / "dem/N00E010.hgt");
  ASSERT_TRUE(tile.loaded());
  std::ifstream zones_in(source / "scenarios/data/gabon-airspace.geojson");
  const nlohmann::json zones = nlohmann::json::parse(zones_in);
  const nlohmann::json& restricted = zones["features"][0]["geometry"]["coordinates"][0];
  std::ifstream in(out / "mission.geojson");
  const nlohmann::json mission = nlohmann::json::parse(in);
  const nlohmann::json* path = nullptr;
  for (const auto& f : mission["features"])
    if (f["properties"]["kind"] == "trajectory") path = &f["geometry"]["coordinates"];
  ASSERT_NE(path, nullptr);
  ASSERT_GT(path->size(), 1000u);  // densified every 10 m over about 28 km

  double least_clearance = 1e9, highest_ground = -1e9, highest_altitude = -1e9;
  std::size_t in_zone = 0;
  for (const auto& p : *path) {
    const double lon = p[0], lat = p[1], altitude = p[2];  // AMSL, as the file says
    const double ground = tile.highest_around(lat, lon);
    least_clearance = std::min(least_clearance, altitude - ground);
    highest_ground = std::max(highest_ground, ground);
    highest_altitude = std::max(highest_altitude, altitude);
    in_zone += uavplan::test_support::inside_lon_lat_ring(restricted, lat, lon);
  }
  EXPECT_GE(least_clearance, 40.0) << "h_min of the scenario";
  EXPECT_LE(highest_altitude, 650.0) << "the ceiling";
  EXPECT_GT(highest_ground, 300.0) << "the route should climb into the valleys, not stay on the lowland";
  EXPECT_EQ(in_zone, 0u) << "points inside the restricted area";
  fs::remove_all(out);
}
