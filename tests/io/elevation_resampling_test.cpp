// The loader's resampling (src/geo/elevation_raster.cpp) against the test's own, written
// straight from the rule with none of the loader's shortcuts (issue 34: the loader takes
// the extremes of a row's spans from column extremes, interpolates the lattice a row at a
// time and rounds without libm; none of that may change a bit). The rule, as
// docs/real-terrain.md ("Two envelopes of the ground") gives it and the loader has applied
// since issue 29: each node's pixel position is interpolated bilinearly from exact
// conversions on a lattice of about 500 m (whole multiples of the cell); a node's span is
// every sample within one pixel of the box of its eight neighbours' pixel positions; the
// planning ground is the span's highest sample (conservative) or the raster's bilinear
// value at the node (bilinear), the low envelope the span's lowest, the high envelope its
// highest. Samples are scanned one by one, row by row, so that of equal samples the first
// is taken, as the loader always took it: -0 and +0 differ in their bits.
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "uavplan/geo/elevation_raster.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace fs = std::filesystem;
using namespace uavplan;

namespace {

const fs::path shared_dem = fs::path(UAVPLAN_SHARED_DATA_DIR) / "dem";

/// The whole of band 1 of a WGS84 raster in metres without voids, scale and offset applied
/// as the loader applies them, and its inverse geotransform (GDAL's, as the loader's).
struct WholeRaster {
  int width = 0, height = 0;
  std::array<double, 6> inverse{};
  std::vector<float> samples;

  explicit WholeRaster(const fs::path& file) {
    GDALAllRegister();
    GDALDataset* ds = GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
    if (ds == nullptr) throw std::runtime_error("cannot open " + file.string());
    width = ds->GetRasterXSize();
    height = ds->GetRasterYSize();
    std::array<double, 6> gt{};
    ds->GetGeoTransform(gt.data());
    if (!GDALInvGeoTransform(gt.data(), inverse.data())) throw std::runtime_error("no inverse geotransform");
    samples.resize(std::size_t(width) * std::size_t(height));
    const CPLErr read = ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, width, height, samples.data(), width, height,
                                                       GDT_Float32, 0, 0, nullptr);
    int has_scale = 0, has_offset = 0;
    const double scale = ds->GetRasterBand(1)->GetScale(&has_scale);
    const double offset = ds->GetRasterBand(1)->GetOffset(&has_offset);
    GDALClose(ds);
    if (read != CE_None) throw std::runtime_error("cannot read " + file.string());
    // Without an offset the loader adds 0, which makes a sample of -0 a +0.
    for (float& v : samples) v = float((has_scale ? scale : 1.0) * v + (has_offset ? offset : 0.0));
  }
  float at(long c, long r) const { return samples[std::size_t(r) * std::size_t(width) + std::size_t(c)]; }
};

/// The reference resampling of one raster onto one grid.
class Reference {
 public:
  Reference(const WholeRaster& raster, const LocalGeodeticFrame& frame, const HeightGrid& grid)
      : raster_(raster), columns_(grid.columns()), rows_(grid.rows()) {
    step_ = std::max<std::size_t>(1, static_cast<std::size_t>(500.0 / grid.spacing_m()));
    lattice_columns_ = (columns_ + 1) / step_ + 2;
    lattice_rows_ = (rows_ + 1) / step_ + 2;
    for (std::size_t b = 0; b < lattice_rows_; ++b) {
      for (std::size_t a = 0; a < lattice_columns_; ++a) {
        const double x = grid.bounds().x_min_m + (double(a * step_) - 1.0) * grid.spacing_m();
        const double y = grid.bounds().y_min_m + (double(b * step_) - 1.0) * grid.spacing_m();
        const GeodeticPoint g = frame.to_geodetic(Vec3(x, y, 0.0));
        const auto& inv = raster.inverse;
        lattice_.push_back({inv[0] + g.longitude_deg * inv[1] + g.latitude_deg * inv[2],
                            inv[3] + g.longitude_deg * inv[4] + g.latitude_deg * inv[5]});
      }
    }
  }

  /// Pixel position of node (i - 1, j - 1).
  std::array<double, 2> pixel(std::size_t i, std::size_t j) const {
    const std::size_t a = std::min(i / step_, lattice_columns_ - 2);
    const std::size_t b = std::min(j / step_, lattice_rows_ - 2);
    const double fu = double(i - a * step_) / double(step_);
    const double fv = double(j - b * step_) / double(step_);
    std::array<double, 2> out{};
    for (int k = 0; k < 2; ++k) {
      const double p00 = lattice_[b * lattice_columns_ + a][k];
      const double p10 = lattice_[b * lattice_columns_ + a + 1][k];
      const double p01 = lattice_[(b + 1) * lattice_columns_ + a][k];
      const double p11 = lattice_[(b + 1) * lattice_columns_ + a + 1][k];
      out[k] = (p00 * (1 - fu) + p10 * fu) * (1 - fv) + (p01 * (1 - fu) + p11 * fu) * fv;
    }
    return out;
  }

  /// Lowest and highest sample of node (i, j)'s span, the first of equal ones.
  std::array<float, 2> span_extremes(std::size_t i, std::size_t j) const {
    double px0 = std::numeric_limits<double>::infinity(), px1 = -px0, py0 = px0, py1 = -px0;
    for (std::size_t dj = 0; dj < 3; ++dj) {
      for (std::size_t di = 0; di < 3; ++di) {
        const auto p = pixel(i + di, j + dj);
        px0 = std::min(px0, p[0]);
        px1 = std::max(px1, p[0]);
        py0 = std::min(py0, p[1]);
        py1 = std::max(py1, p[1]);
      }
    }
    float low = std::numeric_limits<float>::infinity(), high = -low;
    for (long r = long(std::floor(py0 - 1.5)); r <= long(std::ceil(py1 + 0.5)); ++r) {
      for (long c = long(std::floor(px0 - 1.5)); c <= long(std::ceil(px1 + 0.5)); ++c) {
        if (raster_.at(c, r) < low) low = raster_.at(c, r);
        if (raster_.at(c, r) > high) high = raster_.at(c, r);
      }
    }
    return {low, high};
  }

  /// The raster's bilinear value at node (i, j).
  double bilinear(std::size_t i, std::size_t j) const {
    const auto p = pixel(i + 1, j + 1);
    const double sx = p[0] - 0.5, sy = p[1] - 0.5;
    const long c = long(sx), r = long(sy);
    const double fu = sx - double(c), fv = sy - double(r);
    return (raster_.at(c, r) * (1 - fu) + raster_.at(c + 1, r) * fu) * (1 - fv) +
           (raster_.at(c, r + 1) * (1 - fu) + raster_.at(c + 1, r + 1) * fu) * fv;
  }

 private:
  const WholeRaster& raster_;
  std::size_t columns_, rows_;
  std::size_t step_ = 1, lattice_columns_ = 0, lattice_rows_ = 0;
  std::vector<std::array<double, 2>> lattice_;
};

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// Every node of the loader's planning ground and both envelopes against the reference, bit
/// for bit, under both resamplings and with the low envelope resampled whole and where read.
void expect_the_reference(const fs::path& file, const GeoOrigin& origin, const MapBounds& bounds, double spacing_m) {
  const WholeRaster raster(file);
  const LocalGeodeticFrame frame(origin);
  std::size_t checked = 0;
  for (const ElevationResampling how : {ElevationResampling::Conservative, ElevationResampling::Bilinear}) {
    for (const bool low_on_demand : {false, true}) {
      SCOPED_TRACE(std::string(how == ElevationResampling::Bilinear ? "bilinear" : "conservative") +
                   (low_on_demand ? ", low where read" : ", low whole"));
      ElevationRequest request;
      request.file = file;
      request.resampling = how;
      request.low_on_demand = low_on_demand;
      request.scenario_file = "test.yaml";
      const auto terrain = load_elevation(request, frame, bounds, spacing_m);
      const HeightGrid& grid = terrain->grid();
      const HeightGrid& low = terrain->low_grid();
      const HeightGrid& high = terrain->high_grid();
      const Reference reference(raster, frame, grid);
      const double datum = origin.altitude_m;
      for (std::size_t j = 0; j < grid.rows(); ++j) {
        for (std::size_t i = 0; i < grid.columns(); ++i) {
          const auto [lowest, highest] = reference.span_extremes(i, j);
          const double ground = how == ElevationResampling::Bilinear ? reference.bilinear(i, j) : double(highest);
          ASSERT_EQ(bits(grid.at(i, j)), bits(ground - datum)) << "ground at node " << i << ", " << j;
          ASSERT_EQ(bits(low.at(i, j)), bits(double(lowest) - datum)) << "low envelope at node " << i << ", " << j;
          ASSERT_EQ(bits(high.at(i, j)), bits(double(highest) - datum)) << "high envelope at node " << i << ", " << j;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 0u);
}

/// How many nodes of the planning ground are -0 and how many +0.
std::array<std::size_t, 2> signed_zeros(const HeightGrid& grid) {
  std::array<std::size_t, 2> n{};
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    for (std::size_t i = 0; i < grid.columns(); ++i) {
      if (grid.at(i, j) == 0.0) ++n[std::signbit(grid.at(i, j)) ? 0 : 1];
    }
  }
  return n;
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("uavplan-resampling-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A 0.2 degree square at 1 arc-second of WGS84 (720 x 720 samples) from f(column, row) in
/// `dir`/samples.tif, and `dir`/raster.vrt over it giving an offset of -0: the one way a
/// sample of -0 reaches the loader's heights (it adds 0 without an offset, and -0 + 0 = +0;
/// a GeoTIFF does not keep an offset of -0). Returns the VRT.
template <class F>
fs::path write_raster(const fs::path& dir, F&& f) {
  GDALAllRegister();
  const int n = 720;
  const fs::path tif = dir / "samples.tif";
  GDALDataset* ds =
      GetGDALDriverManager()->GetDriverByName("GTiff")->Create(tif.c_str(), n, n, 1, GDT_Float32, nullptr);
  if (ds == nullptr) throw std::runtime_error("cannot create " + tif.string());
  double gt[6] = {10.4, 1.0 / 3600.0, 0.0, 0.7, 0.0, -1.0 / 3600.0};
  ds->SetGeoTransform(gt);
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  ds->SetSpatialRef(&wgs84);
  std::vector<float> values(std::size_t(n) * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) values[std::size_t(r) * n + std::size_t(c)] = f(c, r);
  const CPLErr written =
      ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, n, n, values.data(), n, n, GDT_Float32, 0, 0, nullptr);
  GDALClose(ds);
  if (written != CE_None) throw std::runtime_error("cannot write " + tif.string());
  const fs::path vrt = dir / "raster.vrt";
  std::ofstream(vrt)
      << "<VRTDataset rasterXSize=\"720\" rasterYSize=\"720\">\n"
         "  <SRS>EPSG:4326</SRS>\n"
         "  <GeoTransform>10.4, 2.77777777777777778e-04, 0, 0.7, 0, -2.77777777777777778e-04</GeoTransform>\n"
         "  <VRTRasterBand dataType=\"Float32\" band=\"1\">\n"
         "    <Offset>-0</Offset>\n"
         "    <SimpleSource><SourceFilename relativeToVRT=\"1\">samples.tif</SourceFilename>"
         "<SourceBand>1</SourceBand></SimpleSource>\n"
         "  </VRTRasterBand>\n"
         "</VRTDataset>\n";
  return vrt;
}

}  // namespace

TEST(ElevationResampling, TheSrtmTileResamplesAsTheReferenceUnderAnOddWindow) {
  // 1 arc-second pixels (31 m): cells of 70 m over bounds of no whole number of cells, the
  // window and the grid odd in both directions.
  expect_the_reference(shared_dem / "N00E010.hgt", GeoOrigin{0.4521, 10.3917, 12.5},
                       MapBounds{-4321.0, 3877.0, -2903.0, 3559.0}, 70.0);
}

TEST(ElevationResampling, AFinnishTileWithTheSeaResamplesAsTheReferenceAt100mAnd30m) {
  // 9 arc-second pixels (278 m x 139 m), coarser than both grids; the sea is 0 m, so many
  // spans' extremes are zero.
  const fs::path tile = shared_dem / "finland-9s" / "N60E024.tif";
  if (!fs::exists(tile)) GTEST_SKIP() << tile << " is not there (../shared/data)";
  for (const double spacing : {100.0, 30.0}) {
    SCOPED_TRACE(spacing);
    expect_the_reference(tile, GeoOrigin{60.21, 24.63, 0.0}, MapBounds{-9817.0, 10093.0, -8011.0, 7003.0}, spacing);
  }
}

TEST(ElevationResampling, ARasterOfTiesAndSignedZerosResamplesAsTheReference) {
  // Plateaus of equal samples, both zeros in patches (-0 and +0 side by side), negative
  // heights and a spike: what a faster way of taking extremes could get wrong.
  TempDir dir;
  const fs::path raster = write_raster(dir.path(), [](int c, int r) {
    if ((c / 7 + r / 5) % 4 == 0) return (c + r) % 2 == 0 ? -0.0f : 0.0f;
    if (c == 301 && r == 377) return 2500.0f;
    return float(std::round(40.0 * std::sin(c * 0.05) * std::cos(r * 0.07)));  // rounds to ties, -0 among them
  });
  const MapBounds bounds{-7013.0, 6955.0, -6511.0, 7181.0};
  for (const double spacing : {45.0, 113.0}) {
    SCOPED_TRACE(spacing);
    expect_the_reference(raster, GeoOrigin{0.6, 10.5, 0.0}, bounds, spacing);
    // The comparison did meet both zeros on the planning ground.
    ElevationRequest request;
    request.file = raster;
    request.resampling = ElevationResampling::Conservative;
    const auto zeros =
        signed_zeros(load_elevation(request, LocalGeodeticFrame(GeoOrigin{0.6, 10.5, 0.0}), bounds, spacing)->grid());
    EXPECT_GT(zeros[0], 0u) << "no node is -0";
    EXPECT_GT(zeros[1], 0u) << "no node is +0";
  }
}
