// The map GeoTIFF read back with GDAL: size, geotransform, CRS, and every pixel of every
// band against the map's own queries at the pixel centre (Float32: relative 1e-6).
#include <gtest/gtest.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "export_test_fixtures.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/geo/geotiff_map_export.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* ds) const noexcept { GDALClose(GDALDataset::ToHandle(ds)); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

const GeoOrigin origin{47.397742, 8.545594, 488.0};

MapSpec small_map() {
  MapSpec spec;
  spec.bounds = {0.0, 5050.0, 0.0, 3000.0};  // not a whole number of pixels along x
  spec.resolution_m = 100.0;
  spec.horizontal_unit_m = 1000.0;
  spec.peaks.push_back(Peak{"hill", 2000.0, 1500.0, 800.0, 600.0, 500.0});
  spec.threats.push_back(Threat{"radar", 3500.0, 2000.0, 200.0, 1.0, 1.0, 1.0, 1.0});
  spec.buildings.push_back(
      Building{"tower", {{1000.0, 400.0}, {1300.0, 400.0}, {1300.0, 700.0}, {1000.0, 700.0}}, 900.0});
  NoFlyZone zone;
  zone.name = "zone";
  zone.shape = NoFlyZone::Shape::Circle;
  zone.centre = Vec2(4000.0, 500.0);
  zone.radius_m = 300.0;
  spec.no_fly_zones.push_back(zone);
  return spec;
}

Dataset open_raster(const std::filesystem::path& path) {
  GDALAllRegister();
  return Dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
}

std::vector<float> read_band(GDALDataset& ds, int band) {
  const int w = ds.GetRasterXSize(), h = ds.GetRasterYSize();
  std::vector<float> values(std::size_t(w) * std::size_t(h));
  EXPECT_EQ(ds.GetRasterBand(band)->RasterIO(GF_Read, 0, 0, w, h, values.data(), w, h, GDT_Float32, 0, 0, nullptr),
            CE_None);
  return values;
}

double expected(const EquivalentDigitalMap& map, MapBand band, double x, double y) {
  switch (band) {
    case MapBand::FusedHeight: return map.obstacle_height_m(x, y);
    case MapBand::Terrain: return map.ground_height_m(x, y);
    case MapBand::ThreatHeight: return map.threat_height_m(x, y);
    case MapBand::ThreatProbability: return map.threat_probability(Vec3(x, y, 1000.0));
    case MapBand::NoFlyMask: return map.no_fly_zone_at(Vec3(x, y, 0.0), 0.0) ? 1.0 : 0.0;
    case MapBand::ClearanceFloor: return map.clearance_floor_m(x, y);
  }
  return NAN;
}

TEST(GeoTiffMapExport, ReadsBackAsTheMapsOwnQueries) {
  const EquivalentDigitalMap map(small_map());
  const test::ScratchDirectory dir("geotiff");
  write_geotiff_map(dir / "map.tif", map, origin);
  const Dataset ds = open_raster(dir / "map.tif");
  ASSERT_NE(ds, nullptr);

  const GeoTiffMapLayout layout = geotiff_map_layout(map);
  EXPECT_EQ(layout.columns, 52u);  // ceil(5050 / 100) + 1: covers the far edge
  EXPECT_EQ(layout.rows, 31u);
  ASSERT_EQ(ds->GetRasterXSize(), 52);
  ASSERT_EQ(ds->GetRasterYSize(), 31);
  ASSERT_EQ(ds->GetRasterCount(), map_band_count);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  // North-up; pixel (0, 0) centred on the grid node (x_min, y of the top node row).
  EXPECT_DOUBLE_EQ(gt[0], -50.0);
  EXPECT_DOUBLE_EQ(gt[1], 100.0);
  EXPECT_DOUBLE_EQ(gt[2], 0.0);
  EXPECT_DOUBLE_EQ(gt[3], 3050.0);
  EXPECT_DOUBLE_EQ(gt[4], 0.0);
  EXPECT_DOUBLE_EQ(gt[5], -100.0);

  for (int band = 1; band <= map_band_count; ++band) {
    EXPECT_EQ(ds->GetRasterBand(band)->GetRasterDataType(), GDT_Float32);
    const auto values = read_band(*ds, band);
    for (int row = 0; row < ds->GetRasterYSize(); ++row) {
      for (int col = 0; col < ds->GetRasterXSize(); ++col) {
        // Pixel centre from the file's own geotransform, not from the layout.
        const double x = gt[0] + (col + 0.5) * gt[1];
        const double y = gt[3] + (row + 0.5) * gt[5];
        const double want = expected(map, static_cast<MapBand>(band), x, y);
        const double got = values[std::size_t(row) * std::size_t(ds->GetRasterXSize()) + std::size_t(col)];
        ASSERT_NEAR(got, want, 1e-6 * std::max(1.0, std::abs(want)))
            << "band " << band << " pixel " << col << "," << row;
      }
    }
  }
  // Pixel centres are the grid nodes: the terrain band is the ground grid itself.
  const auto terrain = read_band(*ds, static_cast<int>(MapBand::Terrain));
  const HeightGrid& ground = map.ground_grid();
  EXPECT_NEAR(terrain[std::size_t(30 - 15) * 52 + 20], ground.at(20, 15), 1e-3);
}

TEST(GeoTiffMapExport, BandsShowTheBuildingTheThreatAndTheZone) {
  const EquivalentDigitalMap map(small_map());
  const test::ScratchDirectory dir("geotiff_features");
  write_geotiff_map(dir / "map.tif", map, origin);
  const Dataset ds = open_raster(dir / "map.tif");
  ASSERT_NE(ds, nullptr);
  auto at = [&ds](MapBand band, double x, double y) {
    double gt[6];
    ds->GetGeoTransform(gt);
    const int col = int(std::floor((x - gt[0]) / gt[1]));
    const int row = int(std::floor((y - gt[3]) / gt[5]));
    float v = 0;
    EXPECT_EQ(ds->GetRasterBand(int(band))->RasterIO(GF_Read, col, row, 1, 1, &v, 1, 1, GDT_Float32, 0, 0, nullptr),
              CE_None);
    return double(v);
  };
  EXPECT_NEAR(at(MapBand::FusedHeight, 1100.0, 500.0), 900.0, 1e-3);  // building top
  EXPECT_LT(at(MapBand::Terrain, 1100.0, 500.0), 900.0);
  // alpha / b^n, raised by its cell bound so that the grid holds the field between nodes:
  // h^2/8 alpha n (2c + 2d) / (b^(n+1) unit^2) = 1 m.
  EXPECT_NEAR(at(MapBand::ThreatHeight, 3500.0, 2000.0), 201.0, 1e-3);
  EXPECT_NEAR(at(MapBand::ThreatProbability, 3500.0, 2000.0), 1.0, 1e-6);
  EXPECT_EQ(at(MapBand::NoFlyMask, 4000.0, 500.0), 1.0);
  EXPECT_EQ(at(MapBand::NoFlyMask, 1000.0, 2500.0), 0.0);
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "fused_height_m");
  EXPECT_STREQ(ds->GetRasterBand(2)->GetDescription(), "terrain_height_m");
}

TEST(GeoTiffMapExport, CrsIsTheLocalFrame) {
  const EquivalentDigitalMap map(small_map());
  const test::ScratchDirectory dir("geotiff_crs");
  write_geotiff_map(dir / "map.tif", map, origin);
  const Dataset ds = open_raster(dir / "map.tif");
  ASSERT_NE(ds, nullptr);
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  EXPECT_TRUE(srs->IsProjected());
  EXPECT_DOUBLE_EQ(srs->GetLinearUnits(), 1.0);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_geographic(OGRCreateCoordinateTransformation(srs, &wgs84));
  ASSERT_NE(to_geographic, nullptr);
  const LocalGeodeticFrame frame(origin);
  for (const Vec2& p : {Vec2(0, 0), Vec2(5000, 3000), Vec2(2500, 100)}) {
    double x = p.x(), y = p.y();
    ASSERT_TRUE(to_geographic->Transform(1, &x, &y));
    const GeodeticPoint g = frame.to_geodetic(Vec3(p.x(), p.y(), 0.0));
    EXPECT_NEAR(x, g.longitude_deg, 1e-9);
    EXPECT_NEAR(y, g.latitude_deg, 1e-9);
  }
  EXPECT_STREQ(ds->GetMetadataItem("UAVPLAN_ORIGIN_ALTITUDE_M"), "488");
}

TEST(GeoTiffMapExport, PixelSizeOptionAndRunTimeChanges) {
  EquivalentDigitalMap map(small_map());
  Threat popup{"popup", 1000.0, 2500.0, 300.0, 1.0, 1.0, 1.0, 1.0};
  map.add_threat(popup);
  const test::ScratchDirectory dir("geotiff_options");
  GeoTiffMapOptions options;
  options.pixel_size_m = 250.0;
  write_geotiff_map(dir / "map.tif", map, origin, options);
  const Dataset ds = open_raster(dir / "map.tif");
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), 22);  // ceil(5050 / 250) + 1
  EXPECT_EQ(ds->GetRasterYSize(), 13);
  const auto threat = read_band(*ds, int(MapBand::ThreatHeight));
  // Node (4, 10) from the top is local (1000, 2500): the pop-up threat's centre.
  EXPECT_NEAR(threat[std::size_t(12 - 10) * 22 + 4], map.threat_height_m(1000.0, 2500.0), 1e-3);
  EXPECT_GT(map.threat_height_m(1000.0, 2500.0), 299.0);
}

TEST(GeoTiffMapExport, FailuresLeaveNothingBehind) {
  const EquivalentDigitalMap map(small_map());
  GeoTiffMapOptions bad;
  bad.pixel_size_m = -1.0;
  const test::ScratchDirectory dir("geotiff_fail");
  EXPECT_THROW(write_geotiff_map(dir / "map.tif", map, origin, bad), InputError);
  CPLPushErrorHandler(CPLQuietErrorHandler);  // GDAL reports the failed create itself
  EXPECT_THROW(write_geotiff_map(dir / "missing" / "map.tif", map, origin), std::runtime_error);
  CPLPopErrorHandler();
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(GeoTiffMapExport, AStopRequestWritesNothingAndLeavesAnEarlierMapAlone) {
  const EquivalentDigitalMap map(small_map());
  const test::ScratchDirectory dir("geotiff_stop");
  ASSERT_TRUE(write_geotiff_map(dir / "earlier.tif", map, origin));
  const auto earlier_size = std::filesystem::file_size(dir / "earlier.tif");
  const std::atomic<int> flag{15};
  GeoTiffMapOptions stopped;
  stopped.stop = StopToken(&flag);
  EXPECT_FALSE(write_geotiff_map(dir / "map.tif", map, origin, stopped));
  EXPECT_FALSE(write_geotiff_map(dir / "earlier.tif", map, origin, stopped));
  // Nothing new, no temporary: only the earlier map, as it was.
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"earlier.tif"});
  EXPECT_EQ(std::filesystem::file_size(dir / "earlier.tif"), earlier_size);
  ASSERT_NE(open_raster(dir / "earlier.tif"), nullptr);
}

}  // namespace
}  // namespace uavplan
