// Elevation rasters through GDAL (issue 9). Heights are checked against the test's own
// reader of the SRTM tile (big-endian int16, row 0 north, 1/1200 degree spacing, per
// ../shared/data/SOURCES.md) and against rasters the tests write themselves.
#include <GeographicLib/UTMUPS.hpp>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/geo/elevation_raster.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace fs = std::filesystem;
using namespace uavplan;

namespace {

const fs::path shared_dem = fs::path(UAVPLAN_SHARED_DATA_DIR) / "dem";

/// The test's own SRTM reader: sample (row, column) of a 1201 x 1201 tile.
class SrtmTile {
 public:
  SrtmTile(const fs::path& file, double south_deg, double west_deg) : south_(south_deg), west_(west_deg) {
    std::ifstream in(file, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() != 1201u * 1201u * 2u) throw std::runtime_error("unexpected tile size");
    samples_.resize(1201u * 1201u);
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      samples_[k] = static_cast<std::int16_t>((bytes[2 * k] << 8) | bytes[2 * k + 1]);
    }
  }
  double at(int row, int column) const { return samples_[std::size_t(row) * 1201 + std::size_t(column)]; }
  /// The four samples around a position; their maximum bounds the tile's bilinear surface.
  double highest_around(double lat, double lon) const {
    const double r = (south_ + 1.0 - lat) * 1200.0, c = (lon - west_) * 1200.0;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    return std::max({at(r0, c0), at(r0 + 1, c0), at(r0, c0 + 1), at(r0 + 1, c0 + 1)});
  }
  /// ... and their minimum bounds it from below.
  double lowest_around(double lat, double lon) const {
    const double r = (south_ + 1.0 - lat) * 1200.0, c = (lon - west_) * 1200.0;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    return std::min({at(r0, c0), at(r0 + 1, c0), at(r0, c0 + 1), at(r0 + 1, c0 + 1)});
  }
  double bilinear(double lat, double lon) const {
    const double r = (south_ + 1.0 - lat) * 1200.0, c = (lon - west_) * 1200.0;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    const double fr = r - r0, fc = c - c0;
    return (at(r0, c0) * (1 - fc) + at(r0, c0 + 1) * fc) * (1 - fr) +
           (at(r0 + 1, c0) * (1 - fc) + at(r0 + 1, c0 + 1) * fc) * fr;
  }

 private:
  double south_, west_;
  std::vector<std::int16_t> samples_;
};

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("uavplan-dem-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  fs::path path_;
};

struct RasterSpec {
  int width = 0, height = 0;
  std::array<double, 6> geotransform{};
  int epsg = 4326;
  std::optional<double> nodata;
  std::string unit;
};

/// Writes a one-band Float32 GeoTIFF with heights from f(column, row).
template <class F>
void write_geotiff(const fs::path& file, const RasterSpec& spec, F&& f) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDataset* ds = driver->Create(file.c_str(), spec.width, spec.height, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  std::array<double, 6> gt = spec.geotransform;
  ds->SetGeoTransform(gt.data());
  OGRSpatialReference crs;
  crs.importFromEPSG(spec.epsg);
  ds->SetSpatialRef(&crs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (spec.nodata) band->SetNoDataValue(*spec.nodata);
  if (!spec.unit.empty()) band->SetUnitType(spec.unit.c_str());
  std::vector<float> values(std::size_t(spec.width) * std::size_t(spec.height));
  for (int r = 0; r < spec.height; ++r)
    for (int c = 0; c < spec.width; ++c) values[std::size_t(r) * spec.width + c] = float(f(c, r));
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, spec.width, spec.height, values.data(), spec.width, spec.height, GDT_Float32,
                           0, 0, nullptr),
            CE_None);
  GDALClose(ds);
}

ElevationRequest request_for(const fs::path& file, ElevationResampling how = ElevationResampling::Bilinear) {
  ElevationRequest r;
  r.file = file;
  r.resampling = how;
  r.scenario_file = "test.yaml";
  return r;
}

MapBounds square(double half_m) { return {-half_m, half_m, -half_m, half_m}; }

}  // namespace

TEST(ElevationRaster, ReferenceElevationsReadBackAtTheirCoordinates) {
  struct Reference {
    const char* tile;
    double south, west, lat, lon, metres;
    int row, column;
  };
  // ../shared/data/SOURCES.md, "Reference values I read directly from the grid".
  const Reference refs[] = {{"N00E010.hgt", 0, 10, 0.5, 10.5, 651, 600, 600},
                            {"N00E010.hgt", 0, 10, 0.9, 10.2, 319, 120, 240},
                            {"N57E011.hgt", 57, 11, 57.7, 11.9, 13, 360, 1080}};
  for (const Reference& ref : refs) {
    SCOPED_TRACE(ref.tile + std::string(" ") + std::to_string(ref.lat));
    const SrtmTile tile(shared_dem / ref.tile, ref.south, ref.west);
    ASSERT_EQ(tile.at(ref.row, ref.column), ref.metres) << "the test's own reader disagrees with SOURCES.md";
    const LocalGeodeticFrame frame(GeoOrigin{ref.lat, ref.lon, 0.0});
    // A node on the reference point (1800 m = 60 cells of 30 m): bilinear gives the sample.
    const auto on_node = load_elevation(request_for(shared_dem / ref.tile), frame, square(1800), 30.0);
    EXPECT_NEAR(on_node->height_m(0.0, 0.0), ref.metres, 0.5);
    // Off the nodes the map blends its neighbours: within the range of the 3 x 3 samples
    // around the reference (the resampling tolerance).
    double low = 1e9, high = -1e9;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        low = std::min(low, tile.at(ref.row + dr, ref.column + dc));
        high = std::max(high, tile.at(ref.row + dr, ref.column + dc));
      }
    const auto off_node = load_elevation(request_for(shared_dem / ref.tile), frame, square(2000), 70.0);
    EXPECT_GE(off_node->height_m(0.0, 0.0), low - 1e-3);
    EXPECT_LE(off_node->height_m(0.0, 0.0), high + 1e-3);
  }
}

TEST(ElevationRaster, BilinearMatchesTheTilesOwnSurfaceBetweenNodes) {
  const SrtmTile tile(shared_dem / "N00E010.hgt", 0, 10);
  const LocalGeodeticFrame frame(GeoOrigin{0.55, 10.3, 0.0});
  // A grid much finer than the tile: the map's bilinear blend of the tile's bilinear
  // surface stays within the surface's change over one 10 m cell.
  const auto terrain = load_elevation(request_for(shared_dem / "N00E010.hgt"), frame, square(1500), 10.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1400.0, 1400.0);
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double x = u(rng), y = u(rng);
    const GeodeticPoint g = frame.to_geodetic(Vec3(x, y, 0.0));
    worst = std::max(worst, std::abs(terrain->height_m(x, y) - tile.bilinear(g.latitude_deg, g.longitude_deg)));
  }
  EXPECT_LT(worst, 3.0);
  EXPECT_GT(worst, 0.0);  // the test did compare heights that vary
}

TEST(ElevationRaster, ConservativeResamplingIsNeverBelowTheRawSamples) {
  const SrtmTile tile(shared_dem / "N00E010.hgt", 0, 10);
  const LocalGeodeticFrame frame(GeoOrigin{0.42, 10.6, 0.0});
  for (double spacing : {30.0, 90.0, 250.0}) {
    SCOPED_TRACE(spacing);
    const auto terrain = load_elevation(request_for(shared_dem / "N00E010.hgt", ElevationResampling::Conservative),
                                        frame, square(6000), spacing);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-5900.0, 5900.0);
    double worst_excess = 1e9, largest_lift = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double x = u(rng), y = u(rng);
      const GeodeticPoint g = frame.to_geodetic(Vec3(x, y, 0.0));
      const double raw = tile.highest_around(g.latitude_deg, g.longitude_deg);
      worst_excess = std::min(worst_excess, terrain->height_m(x, y) - raw);
      largest_lift = std::max(largest_lift, terrain->height_m(x, y) - raw);
    }
    EXPECT_GE(worst_excess, 0.0) << "the planning ground dips below a raw sample";
    EXPECT_GT(largest_lift, 0.0);
  }
}

TEST(ElevationRaster, TheLowGroundIsNeverAboveTheRawSamplesWhateverTheResampling) {
  // Issue 29: the low envelope (what above-ground ceilings and zone floors are measured
  // from) at or below the four raw samples around any point, the high envelope at or above
  // them, under either resampling and at grids finer and coarser than the tile.
  const SrtmTile tile(shared_dem / "N00E010.hgt", 0, 10);
  const LocalGeodeticFrame frame(GeoOrigin{0.42, 10.6, 0.0});
  for (ElevationResampling how : {ElevationResampling::Conservative, ElevationResampling::Bilinear}) {
    for (double spacing : {30.0, 90.0, 250.0}) {
      SCOPED_TRACE(std::to_string(spacing) + (how == ElevationResampling::Bilinear ? " bilinear" : " conservative"));
      const auto terrain = load_elevation(request_for(shared_dem / "N00E010.hgt", how), frame, square(6000), spacing);
      EXPECT_EQ(&terrain->high_grid() == &terrain->grid(), how == ElevationResampling::Conservative);
      std::mt19937 rng(29);
      std::uniform_real_distribution<double> u(-5900.0, 5900.0);
      double low_over = -1e9, high_under = -1e9, deepest = 0.0;
      for (int k = 0; k < 3000; ++k) {
        const double x = u(rng), y = u(rng);
        const GeodeticPoint g = frame.to_geodetic(Vec3(x, y, 0.0));
        low_over =
            std::max(low_over, terrain->low_height_m(x, y) - tile.lowest_around(g.latitude_deg, g.longitude_deg));
        high_under = std::max(
            high_under, tile.highest_around(g.latitude_deg, g.longitude_deg) - terrain->high_grid().bilinear(x, y));
        deepest = std::max(deepest, tile.bilinear(g.latitude_deg, g.longitude_deg) - terrain->low_height_m(x, y));
      }
      EXPECT_LE(low_over, 0.0) << "the low ground rises above a raw sample";
      EXPECT_LE(high_under, 0.0) << "the high envelope dips below a raw sample";
      EXPECT_GT(deepest, 0.0);
    }
  }
}

TEST(ElevationRaster, OnACliffAndASpikeBothEnvelopesHoldTheRaster) {
  // A raster the test writes: 30 m pixels (0.00027 degrees), a cliff rising 1,500 m over
  // five pixels (84 degrees), a one-pixel spike of 800 m on the lowland (2.7 km west of the
  // middle) and a pit of 300 m on the plateau (3 km east), and noise of 20 m from sample
  // to sample; the planning grids at 90 and 45 m. Measured with the test's own arithmetic on
  // the values it wrote.
  TempDir dir;
  const fs::path file = dir.path() / "cliff.tif";
  const double pixel = 0.00027;
  const int n = 700;
  std::mt19937 noise_rng(5);
  std::uniform_real_distribution<double> noise(-20.0, 20.0);
  std::vector<double> h(std::size_t(n) * n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      double v = 100.0 + 1500.0 * std::clamp((c - 340) / 5.0, 0.0, 1.0) + noise(noise_rng);
      if (c == 260 && r == 351) v += 800.0;
      if (c == 450 && r == 349) v -= 300.0;
      h[std::size_t(r) * n + c] = v;
    }
  }
  RasterSpec spec{n, n, {10.0, pixel, 0.0, 1.0, 0.0, -pixel}, 4326, std::nullopt, ""};
  write_geotiff(file, spec, [&](int c, int r) { return h[std::size_t(r) * n + c]; });
  const auto sample = [&](int c, int r) { return double(float(h[std::size_t(r) * n + c])); };
  const auto around = [&](double lat, double lon, double& lowest, double& highest, double& bilinear) {
    const double r = (1.0 - lat) / pixel - 0.5, c = (lon - 10.0) / pixel - 0.5;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    const double fr = r - r0, fc = c - c0;
    const double s00 = sample(c0, r0), s10 = sample(c0 + 1, r0), s01 = sample(c0, r0 + 1), s11 = sample(c0 + 1, r0 + 1);
    lowest = std::min({s00, s10, s01, s11});
    highest = std::max({s00, s10, s01, s11});
    bilinear = (s00 * (1 - fc) + s10 * fc) * (1 - fr) + (s01 * (1 - fc) + s11 * fc) * fr;
  };
  const double lat0 = 1.0 - 350 * pixel, lon0 = 10.0 + 350 * pixel;  // the middle: the cliff just east
  const LocalGeodeticFrame frame(GeoOrigin{lat0, lon0, 0.0});
  for (ElevationResampling how : {ElevationResampling::Conservative, ElevationResampling::Bilinear}) {
    for (double spacing : {90.0, 45.0}) {
      SCOPED_TRACE(std::to_string(spacing) + (how == ElevationResampling::Bilinear ? " bilinear" : " conservative"));
      const auto terrain = load_elevation(request_for(file, how), frame, square(4500), spacing);
      std::mt19937 rng(8);
      std::uniform_real_distribution<double> u(-4400.0, 4400.0), near(-300.0, 300.0);
      const Vec3 spike = frame.to_local(GeodeticPoint{1.0 - 351.5 * pixel, 10.0 + 260.5 * pixel, 0.0});
      const Vec3 pit = frame.to_local(GeodeticPoint{1.0 - 349.5 * pixel, 10.0 + 450.5 * pixel, 0.0});
      const Vec3 cliff = frame.to_local(GeodeticPoint{lat0, 10.0 + 343.0 * pixel, 0.0});
      double low_over = -1e9, high_under = -1e9, widest = 0.0;
      for (int k = 0; k < 8000; ++k) {
        // A quarter each at random, by the spike, by the pit, across the cliff.
        const Vec3& at = k % 4 == 1 ? spike : k % 4 == 2 ? pit : cliff;
        // Inside the map: beyond it the grids hold their edge nodes.
        const double x = std::clamp(k % 4 == 0 ? u(rng) : at.x() + near(rng), -4499.0, 4499.0);
        const double y = std::clamp(k % 4 == 0 ? u(rng) : at.y() + near(rng), -4499.0, 4499.0);
        const GeodeticPoint g = frame.to_geodetic(Vec3(x, y, 0.0));
        double lowest = 0.0, highest = 0.0, bilinear = 0.0;
        around(g.latitude_deg, g.longitude_deg, lowest, highest, bilinear);
        low_over = std::max(low_over, terrain->low_height_m(x, y) - lowest);
        high_under = std::max(high_under, highest - terrain->high_grid().bilinear(x, y));
        widest = std::max(widest, terrain->high_grid().bilinear(x, y) - terrain->low_height_m(x, y));
      }
      EXPECT_LE(low_over, 1e-3) << "the low ground rises above a raw sample (float rounding allowed)";
      EXPECT_LE(high_under, 1e-3) << "the high envelope dips below a raw sample";
      EXPECT_GT(widest, 1400.0) << "the cliff is within a cell of some point";
      // The spike and the pit are held by their envelope at their own sample.
      EXPECT_GE(terrain->high_grid().bilinear(spike.x(), spike.y()), 900.0 - 20.0);
      EXPECT_LE(terrain->low_height_m(pit.x(), pit.y()), 1300.0 + 20.0);
    }
  }
}

TEST(ElevationRaster, RealGabonsLowGroundAgainstTheRawTile) {
  // The measurement quoted in docs/real-terrain.md ("Two envelopes of the ground"): on the
  // real-gabon scenario's grid (40 km square at 90 m, conservative), how far the low ground
  // sits below the raw tile at every raw sample inside the map, and the planning ground
  // above it. Rerun: build/release/tests/io/uavplan_io_tests --gtest_filter='*RealGabonsLow*'
  const SrtmTile tile(shared_dem / "N00E010.hgt", 0, 10);
  const LocalGeodeticFrame frame(GeoOrigin{0.545, 10.275, 0.0});
  const auto terrain = load_elevation(request_for(shared_dem / "N00E010.hgt", ElevationResampling::Conservative), frame,
                                      square(20000), 90.0);
  struct Stat {
    double max = -1e300, min = 1e300, sum = 0.0;
    std::size_t n = 0;
    void add(double v) { max = std::max(max, v), min = std::min(min, v), sum += v, ++n; }
  } below, above, nodes;
  for (int r = 0; r <= 1200; ++r) {
    for (int c = 0; c <= 1200; ++c) {
      const double lat = 1.0 - r / 1200.0, lon = 10.0 + c / 1200.0;
      if (std::abs(lat - 0.545) > 0.19 || std::abs(lon - 10.275) > 0.19) continue;
      const Vec3 p = frame.to_local(GeodeticPoint{lat, lon, 0.0});
      if (std::abs(p.x()) > 20000.0 || std::abs(p.y()) > 20000.0) continue;
      below.add(tile.at(r, c) - terrain->low_height_m(p.x(), p.y()));
      above.add(terrain->height_m(p.x(), p.y()) - tile.at(r, c));
    }
  }
  const HeightGrid& g = terrain->grid();
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) nodes.add(g.at(i, j) - terrain->low_grid().at(i, j));
  std::printf(
      "real-gabon at 90 m, %zu raw samples: the low ground below them by %.1f m on average, at most %.1f m "
      "(least %.1f m); the planning ground above them by %.1f m on average, at most %.1f m; the envelopes "
      "%.1f m apart at a node on average, at most %.1f m\n",
      below.n, below.sum / double(below.n), below.max, below.min, above.sum / double(above.n), above.max,
      nodes.sum / double(nodes.n), nodes.max);
  EXPECT_GT(below.n, 150000u);
  EXPECT_GE(below.min, 0.0) << "the low ground is above a raw sample";
  EXPECT_GE(above.min, 0.0) << "the planning ground is below a raw sample";
}

TEST(ElevationRaster, ALowGroundFilledWhereReadIsTheOneFilledWhole) {
  // Issue 34: the low envelope is resampled a tile at a time where it is first read; every
  // node and every block bound of it must be the whole resampling's, under both rules.
  const LocalGeodeticFrame frame(GeoOrigin{0.545, 10.275, 0.0});
  for (const ElevationResampling how : {ElevationResampling::Conservative, ElevationResampling::Bilinear}) {
    ElevationRequest whole_request = request_for(shared_dem / "N00E010.hgt", how);
    whole_request.low_on_demand = false;
    const auto whole = load_elevation(whole_request, frame, square(6000), 70.0);
    const auto lazy = load_elevation(request_for(shared_dem / "N00E010.hgt", how), frame, square(6000), 70.0);
    ASSERT_EQ(whole->lazy_low_grid(), nullptr);
    ASSERT_NE(lazy->lazy_low_grid(), nullptr);
    // Points first (tiles filled one by one), then the whole grid.
    std::mt19937_64 rng(34);
    std::uniform_real_distribution<double> u(-6100.0, 6100.0);
    for (int k = 0; k < 500; ++k) {
      const double x = u(rng), y = u(rng);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(lazy->low_height_m(x, y)),
                std::bit_cast<std::uint64_t>(whole->low_height_m(x, y)))
          << x << ", " << y;
    }
    const HeightGrid& a = whole->low_grid();
    const HeightGrid& b = lazy->low_grid();
    ASSERT_EQ(a.columns(), b.columns());
    ASSERT_EQ(a.rows(), b.rows());
    for (std::size_t j = 0; j < a.rows(); ++j)
      for (std::size_t i = 0; i < a.columns(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.at(i, j)), std::bit_cast<std::uint64_t>(b.at(i, j))) << i << ", " << j;
    for (int k = 0; k < 200; ++k) {
      const double x = u(rng), y = u(rng);
      const MapBounds box{x, x + 300.0, y, y + 200.0};
      ASSERT_EQ(a.summary_max_in(box), b.summary_max_in(box));
    }
  }
}

TEST(ElevationRaster, AnotherProjectionIsTransformed) {
  // A UTM zone 32N raster (EPSG:32632) whose height is a plane in easting and northing:
  // the map must give that plane at every node's own UTM coordinates.
  TempDir dir;
  const fs::path file = dir.path() / "utm.tif";
  const double e0 = 500000.0, n0 = 80000.0, pixel = 50.0;
  const auto plane = [](double e, double n) { return 200.0 + 0.004 * (e - 520000.0) - 0.003 * (n - 60000.0); };
  RasterSpec spec{800, 800, {e0, pixel, 0.0, n0, 0.0, -pixel}, 32632, std::nullopt, "metre"};
  write_geotiff(file, spec, [&](int c, int r) { return plane(e0 + (c + 0.5) * pixel, n0 - (r + 0.5) * pixel); });
  const LocalGeodeticFrame frame(GeoOrigin{0.55, 9.2, 0.0});  // inside the raster, zone 32
  const auto terrain = load_elevation(request_for(file), frame, square(5000), 100.0);
  const HeightGrid& grid = terrain->grid();
  double worst = 0.0;
  for (std::size_t j = 0; j < grid.rows(); j += 7) {
    for (std::size_t i = 0; i < grid.columns(); i += 7) {
      const GeodeticPoint g = frame.to_geodetic(Vec3(grid.node_x_m(i), grid.node_y_m(j), 0.0));
      int zone = 0;
      bool north = true;
      double e = 0.0, n = 0.0;
      GeographicLib::UTMUPS::Forward(g.latitude_deg, g.longitude_deg, zone, north, e, n, 32);
      worst = std::max(worst, std::abs(grid.at(i, j) - plane(e, n)));
    }
  }
  EXPECT_LT(worst, 0.01);
}

TEST(ElevationRaster, FeetAndTheOriginAltitudeAreApplied) {
  TempDir dir;
  const fs::path file = dir.path() / "feet.tif";
  RasterSpec spec{200, 200, {10.0, 0.001, 0.0, 1.0, 0.0, -0.001}, 4326, std::nullopt, "ft"};
  write_geotiff(file, spec, [](int, int) { return 1000.0; });
  const LocalGeodeticFrame frame(GeoOrigin{0.9, 10.1, 100.0});
  const auto terrain = load_elevation(request_for(file), frame, square(2000), 100.0);
  EXPECT_NEAR(terrain->height_m(0.0, 0.0), 304.8 - 100.0, 1e-3);
}

TEST(ElevationRaster, VoidsAreRefusedWithTheirPlaceOrFilledFromTheirRim) {
  TempDir dir;
  const fs::path file = dir.path() / "voids.tif";
  // 0.001-degree pixels from (10 E, 1 N); a 3 x 3 void at columns 100-102, rows 100-102
  // (about 0.8995 N, 10.1005 E) inside a ring of 500 m, elsewhere 100 m.
  RasterSpec spec{200, 200, {10.0, 0.001, 0.0, 1.0, 0.0, -0.001}, 4326, -32768.0, ""};
  write_geotiff(file, spec, [](int c, int r) {
    if (c >= 100 && c <= 102 && r >= 100 && r <= 102) return -32768.0;
    if (c >= 99 && c <= 103 && r >= 99 && r <= 103) return 500.0;
    return 100.0;
  });
  const LocalGeodeticFrame frame(GeoOrigin{0.8985, 10.1015, 0.0});
  try {
    load_elevation(request_for(file), frame, square(3000), 50.0);
    FAIL() << "a raster with voids under the area was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.field(), "map.elevation.file");
    EXPECT_NE(e.reason().find("voids.tif"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("9 void (nodata) samples"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("latitude 0.8995"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("longitude 10.1005"), std::string::npos) << e.what();
  }
  ElevationRequest fill = request_for(file);
  fill.voids = ElevationVoids::FillFromRim;
  const auto terrain = load_elevation(fill, frame, square(3000), 50.0);
  const Vec3 centre = frame.to_local(GeodeticPoint{0.8985 + 0.001, 10.1015 - 0.001, 0.0});
  EXPECT_NEAR(terrain->height_m(centre.x(), centre.y()), 500.0, 1e-3);
  EXPECT_NEAR(terrain->height_m(2500.0, 2500.0), 100.0, 1e-3);
}

TEST(ElevationRaster, AVrtMosaicOfTwoTilesReadsAsTheWholeTile) {
  // The tile cut in two GeoTIFFs (west and east of 10.5 E) and joined again by a VRT: an
  // area across the seam must read exactly as from the tile itself.
  GDALAllRegister();
  TempDir dir;
  const std::string hgt = (shared_dem / "N00E010.hgt").string();
  const auto cut = [&](const fs::path& out, const char* x0, const char* width) {
    const char* argv[] = {"-srcwin", x0, "0", width, "1201", nullptr};
    GDALTranslateOptions* options = GDALTranslateOptionsNew(const_cast<char**>(argv), nullptr);
    GDALDatasetH src = GDALOpen(hgt.c_str(), GA_ReadOnly);
    ASSERT_NE(src, nullptr);
    GDALDatasetH dst = GDALTranslate(out.c_str(), src, options, nullptr);
    ASSERT_NE(dst, nullptr);
    GDALClose(dst);
    GDALClose(src);
    GDALTranslateOptionsFree(options);
  };
  cut(dir.path() / "west.tif", "0", "600");
  cut(dir.path() / "east.tif", "600", "601");
  const std::string parts[] = {(dir.path() / "west.tif").string(), (dir.path() / "east.tif").string()};
  const char* names[] = {parts[0].c_str(), parts[1].c_str()};
  const fs::path vrt = dir.path() / "mosaic.vrt";
  GDALDatasetH mosaic = GDALBuildVRT(vrt.c_str(), 2, nullptr, names, nullptr, nullptr);
  ASSERT_NE(mosaic, nullptr);
  GDALClose(mosaic);

  const LocalGeodeticFrame frame(GeoOrigin{0.6, 10.5, 0.0});
  for (ElevationResampling how : {ElevationResampling::Bilinear, ElevationResampling::Conservative}) {
    const auto from_tile = load_elevation(request_for(shared_dem / "N00E010.hgt", how), frame, square(4000), 90.0);
    const auto from_vrt = load_elevation(request_for(vrt, how), frame, square(4000), 90.0);
    const HeightGrid& a = from_tile->grid();
    const HeightGrid& b = from_vrt->grid();
    ASSERT_EQ(a.columns(), b.columns());
    ASSERT_EQ(a.rows(), b.rows());
    double worst = 0.0;
    for (std::size_t j = 0; j < a.rows(); ++j)
      for (std::size_t i = 0; i < a.columns(); ++i) worst = std::max(worst, std::abs(a.at(i, j) - b.at(i, j)));
    EXPECT_EQ(worst, 0.0);
  }
}

TEST(ElevationRaster, RefusesWhatItCannotUseNamingTheFileAndReason) {
  const LocalGeodeticFrame frame(GeoOrigin{0.5, 10.5, 0.0});
  const auto reason_of = [&](const ElevationRequest& r, const MapBounds& b) -> std::string {
    try {
      load_elevation(r, frame, b, 100.0);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "map.elevation.file");
      EXPECT_NE(e.reason().find(r.file.filename().string()), std::string::npos) << e.what();
      return e.reason();
    }
    ADD_FAILURE() << "accepted " << r.file;
    return {};
  };
  EXPECT_NE(reason_of(request_for("/nonexistent/dem.tif"), square(1000)).find("missing"), std::string::npos);
  EXPECT_NE(reason_of(request_for(shared_dem / "N00E010.hgt"), square(60000)).find("beyond the raster"),
            std::string::npos);
  TempDir dir;
  const fs::path junk = dir.path() / "junk.tif";
  std::ofstream(junk) << "not a raster";
  EXPECT_NE(reason_of(request_for(junk), square(1000)).find("GDAL cannot open it"), std::string::npos);
  const fs::path no_crs = dir.path() / "nocrs.tif";
  {
    GDALAllRegister();
    GDALDataset* ds =
        GetGDALDriverManager()->GetDriverByName("GTiff")->Create(no_crs.c_str(), 10, 10, 1, GDT_Float32, nullptr);
    ASSERT_NE(ds, nullptr);
    GDALClose(ds);
  }
  const std::string why = reason_of(request_for(no_crs), square(1000));
  EXPECT_TRUE(why.find("geotransform") != std::string::npos || why.find("coordinate reference") != std::string::npos)
      << why;
}

TEST(GeodeticFrame, Wgs84ToLocalAndBackIsBelowAMillimetre) {
  const LocalGeodeticFrame frame(GeoOrigin{0.545, 10.275, 0.0});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-0.5, 0.5);
  double worst_m = 0.0;
  for (int k = 0; k < 500; ++k) {
    const GeodeticPoint g{0.545 + d(rng), 10.275 + d(rng), 300.0 + 100 * d(rng)};
    const GeodeticPoint back = frame.to_geodetic(frame.to_local(g));
    const double north_m = (back.latitude_deg - g.latitude_deg) * 110574.0;
    const double east_m = (back.longitude_deg - g.longitude_deg) * 111320.0;
    worst_m = std::max({worst_m, std::hypot(north_m, east_m), std::abs(back.altitude_m - g.altitude_m)});
  }
  EXPECT_LT(worst_m, 1e-3);
}
