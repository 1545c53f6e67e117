// Country scale (issue 34): `uavplan plan scenarios/real-finland.yaml --export geojson`,
// Helsinki-Vantaa to Oulu over 75 km x 540 km at 30 m cells (45 million nodes, past the old
// node cap: the planning map is built where it is read), then the exported path checked
// with the test's own reader (GDAL for the pixels, not the map code): clearance over the
// highest of the four raw samples round every point, the ceiling, and no point inside a
// restricted area (the test's own point-in-polygon over the GeoJSON's rings). The shipped
// crop and airspace file are always checked; the raw 1-degree tiles and the whole shared
// restrictions file when ../shared/data is there (skipped otherwise).
#include <gdal.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/lon_lat_polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace uavplan::cli_test;

namespace {

/// One int16 raster read whole, its samples addressed through its own geotransform
/// (pixel-is-point on whole-degree edges: sample (r, c) at origin + (c + 1/2, r + 1/2) steps).
class RawRaster {
 public:
  explicit RawRaster(const fs::path& file) {
    GDALAllRegister();
    GDALDatasetH ds = GDALOpen(file.string().c_str(), GA_ReadOnly);
    if (ds == nullptr) return;
    width_ = GDALGetRasterXSize(ds);
    height_ = GDALGetRasterYSize(ds);
    GDALGetGeoTransform(ds, transform_.data());
    samples_.resize(std::size_t(width_) * std::size_t(height_));
    if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, width_, height_, samples_.data(), width_, height_,
                     GDT_Int16, 0, 0) != CE_None)
      samples_.clear();
    GDALClose(ds);
  }
  bool loaded() const { return !samples_.empty(); }
  /// Whether the four samples round (lat, lon) are in this raster.
  bool covers(double lat, double lon) const {
    const auto [r, c] = position(lat, lon);
    return r >= 0.0 && c >= 0.0 && r <= height_ - 1.0 && c <= width_ - 1.0;
  }
  /// The highest of the four samples round (lat, lon); a void counts as +infinity (fails).
  double highest_around(double lat, double lon) const {
    const auto [r, c] = position(lat, lon);
    const int r0 = std::clamp(int(std::floor(r)), 0, height_ - 2), c0 = std::clamp(int(std::floor(c)), 0, width_ - 2);
    double h = -1e9;
    for (int dr = 0; dr <= 1; ++dr)
      for (int dc = 0; dc <= 1; ++dc) {
        const std::int16_t s = samples_[std::size_t(r0 + dr) * std::size_t(width_) + std::size_t(c0 + dc)];
        h = std::max(h, s == -32768 ? 1e9 : double(s));
      }
    return h;
  }

 private:
  std::pair<double, double> position(double lat, double lon) const {
    return {(lat - transform_[3]) / transform_[5] - 0.5, (lon - transform_[0]) / transform_[1] - 0.5};
  }
  int width_ = 0, height_ = 0;
  std::array<double, 6> transform_{};
  std::vector<std::int16_t> samples_;
};

struct PathPoint {
  double lon, lat, altitude;  // altitude AMSL, as the exported file says
};

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// How many path points lie inside the outer ring of any polygon of the file.
std::size_t points_in_zones(const std::vector<PathPoint>& path, const nlohmann::json& zones) {
  std::size_t in = 0;
  for (const auto& f : zones["features"]) {
    const nlohmann::json& ring = f["geometry"]["coordinates"][0];
    for (const PathPoint& p : path) in += uavplan::test_support::inside_lon_lat_ring(ring, p.lat, p.lon);
  }
  return in;
}

constexpr double h_min_m = 40.0, ceiling_m = 400.0;

class RealFinlandCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::temp_directory_path() / ("uavplan-real-finland-" + std::to_string(::getpid())));
    fs::remove_all(*out_);
    run_ = new CliRun(run("plan " + quoted((source() / "scenarios/real-finland.yaml").string()) + " --out " +
                          quoted(out_->string()) + " --export geojson"));
    path_ = new std::vector<PathPoint>;
    if (run_->exit_code != 0 || !fs::exists(*out_ / "mission.geojson")) return;
    const nlohmann::json mission = read_json(*out_ / "mission.geojson");
    for (const auto& f : mission["features"])
      if (f["properties"]["kind"] == "trajectory")
        for (const auto& p : f["geometry"]["coordinates"]) path_->push_back({p[0], p[1], p[2]});
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
    delete run_;
    delete path_;
  }
  static fs::path source() { return UAVPLAN_SOURCE_DIR; }
  static fs::path shared() { return UAVPLAN_SHARED_DATA_DIR; }

  /// The least clearance of the path over `ground(lat, lon)` and the highest ground under it.
  template <class Ground>
  static std::pair<double, double> least_clearance_and_highest_ground(Ground ground) {
    double least = 1e9, highest = -1e9;
    for (const PathPoint& p : *path_) {
      const double g = ground(p.lat, p.lon);
      least = std::min(least, p.altitude - g);
      highest = std::max(highest, g);
    }
    return {least, highest};
  }

  static inline fs::path* out_ = nullptr;
  static inline CliRun* run_ = nullptr;
  static inline std::vector<PathPoint>* path_ = nullptr;
};

}  // namespace

TEST_F(RealFinlandCli, PlansHelsinkiVantaaToOuluOverTheShippedCropClearOfTheGroundAndTheZones) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  EXPECT_TRUE(contains(run_->out, "verdict   feasible (0 violations)")) << run_->out;
  EXPECT_TRUE(contains(run_->out, "result    SUCCESS")) << run_->out;
  EXPECT_TRUE(contains(run_->out, "features[1] 'Meilahti' lies outside the flight area: skipped")) << run_->out;
  // 514 km, densified every 10 m, from the airport to the airport.
  ASSERT_GT(path_->size(), 50000u);
  EXPECT_NEAR(path_->front().lat, 60.3172, 1e-6);
  EXPECT_NEAR(path_->front().lon, 24.9633, 1e-6);
  EXPECT_NEAR(path_->back().lat, 64.9301, 1e-6);
  EXPECT_NEAR(path_->back().lon, 25.3546, 1e-6);

  const RawRaster crop(source() / "scenarios/data/finland-corridor-9s.tif");
  ASSERT_TRUE(crop.loaded());
  for (const PathPoint& p : *path_) ASSERT_TRUE(crop.covers(p.lat, p.lon)) << p.lat << " " << p.lon;
  const auto [least, highest_ground] =
      least_clearance_and_highest_ground([&](double lat, double lon) { return crop.highest_around(lat, lon); });
  EXPECT_GE(least, h_min_m) << "h_min of the scenario";
  EXPECT_GT(highest_ground, 150.0) << "the route crosses the Finnish lake plateau, not only the coast";
  double highest_altitude = -1e9;
  for (const PathPoint& p : *path_) highest_altitude = std::max(highest_altitude, p.altitude);
  EXPECT_LE(highest_altitude, ceiling_m) << "the ceiling";
  EXPECT_EQ(points_in_zones(*path_, read_json(source() / "scenarios/data/finland-corridor-restricted.geojson")), 0u);
}

TEST_F(RealFinlandCli, ClearsTheRawTilesOfTheSharedMosaicAndEveryRestrictedAreaOfTheWholeFile) {
  const fs::path tiles = shared() / "dem/finland-9s";
  const fs::path zones = shared() / "nofly/finland_rajoitukset_restricted.geojson";
  if (!fs::exists(tiles / "N60E024.tif") || !fs::exists(zones)) GTEST_SKIP() << "no " << shared();
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  ASSERT_GT(path_->size(), 50000u);
  // The tile of each point: N<floor(lat)>E<floor(lon)>.tif; its edge samples lie on the
  // whole-degree lines, so the four samples round a point are all in it.
  std::map<std::pair<int, int>, std::unique_ptr<RawRaster>> tile;
  const auto ground = [&](double lat, double lon) {
    const std::pair<int, int> key{int(std::floor(lat)), int(std::floor(lon))};
    auto& t = tile[key];
    if (!t) {
      char name[32];
      std::snprintf(name, sizeof name, "N%02dE%03d.tif", key.first, key.second);
      t = std::make_unique<RawRaster>(tiles / name);
    }
    EXPECT_TRUE(t->loaded() && t->covers(lat, lon)) << lat << " " << lon;
    return t->loaded() ? t->highest_around(lat, lon) : 1e9;
  };
  const auto [least, highest_ground] = least_clearance_and_highest_ground(ground);
  EXPECT_GE(least, h_min_m) << "h_min of the scenario, over the raw tiles";
  EXPECT_GT(highest_ground, 150.0);
  EXPECT_GE(tile.size(), 5u) << "the route crosses five degrees of latitude";
  EXPECT_EQ(points_in_zones(*path_, read_json(zones)), 0u) << "points inside a restricted area";
}
