#include "uavplan/geo/elevation_raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/large_pages.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/tile_filler.hpp"
#include "gdal_library.hpp"

namespace uavplan {

namespace {

using io_detail::GdalApi;
using io_detail::GdalDataset;

// The local -> pixel mapping is computed exactly every this many metres and interpolated
// in between: it is smooth (its second derivative is of order 1 / Earth radius), so the
// interpolation is off by about (500 m)^2 / (8 x 6371 km) = 5 mm, far below a pixel.
constexpr double exact_pixel_step_m = 500.0;

/// A spatial reference we own (created or cloned), released when it goes out of scope.
class SpatialReference {
 public:
  SpatialReference(const GdalApi& gdal, OGRSpatialReferenceH handle) : gdal_(gdal), handle_(handle) {}
  ~SpatialReference() {
    if (handle_ != nullptr) gdal_.OSRRelease(handle_);
  }
  SpatialReference(const SpatialReference&) = delete;
  SpatialReference& operator=(const SpatialReference&) = delete;
  OGRSpatialReferenceH get() const noexcept { return handle_; }

 private:
  const GdalApi& gdal_;
  OGRSpatialReferenceH handle_;
};

/// GDAL reports through a global handler; the error is put into our own message instead.
class QuietGdal {
 public:
  explicit QuietGdal(const GdalApi& gdal) : gdal_(gdal) {
    gdal_.CPLPushErrorHandler(gdal_.CPLQuietErrorHandler);
    gdal_.CPLErrorReset();
  }
  ~QuietGdal() { gdal_.CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;

 private:
  const GdalApi& gdal_;
};

/// GDAL's last error message as ": message", or nothing.
std::string last_gdal_error(const GdalApi& gdal) {
  const char* msg = gdal.CPLGetLastErrorMsg();
  return msg && *msg ? std::string(": ") + msg : std::string();
}

/// As OGRSpatialReference::IsEmpty, which the C API lacks: only an empty reference has no
/// WKT2 form (WKT2, unlike WKT1, expresses every CRS that PROJ holds).
bool is_empty(const GdalApi& gdal, OGRSpatialReferenceH crs) {
  const char* const options[] = {"FORMAT=WKT2_2019", nullptr};
  char* wkt = nullptr;
  const bool empty = gdal.OSRExportToWktEx(crs, &wkt, options) != OGRERR_NONE || wkt == nullptr || *wkt == '\0';
  gdal.VSIFree(wkt);
  return empty;
}

void register_drivers(const GdalApi& gdal) {
  static std::once_flag once;
  std::call_once(once, [&gdal] { gdal.GDALAllRegister(); });
}

std::string number(double v, int precision = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

class Refusal {
 public:
  explicit Refusal(const ElevationRequest& r) : r_(r) {}
  [[noreturn]] void operator()(const std::string& reason) const {
    throw InputError(r_.scenario_file, r_.field + ".file", "'" + r_.file.string() + "': " + reason);
  }

 private:
  const ElevationRequest& r_;
};

double metres_per_unit(const std::string& unit, const Refusal& refuse) {
  std::string u;
  for (char c : unit) u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (u.empty() || u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") return 1.0;
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot") return 0.3048;
  if (u == "us survey foot" || u == "us-ft" || u == "ftus") return 1200.0 / 3937.0;
  refuse("band 1 has the vertical unit '" + unit + "'; metres or feet are understood");
}

/// Local frame position -> continuous pixel coordinates of the raster (pixel corners at
/// integers, so sample (c, r) is at (c + 0.5, r + 0.5)).
class PixelMapping {
 public:
  PixelMapping(const GdalApi& gdal, GDALDatasetH ds, const LocalGeodeticFrame& frame, const Refusal& refuse)
      : gdal_(gdal), frame_(frame), to_raster_(nullptr, {&gdal}), to_wgs84_(nullptr, {&gdal}) {
    std::array<double, 6> gt{};
    if (gdal.GDALGetGeoTransform(ds, gt.data()) != CE_None) {
      refuse("has no geotransform (georeferencing); give a GeoTIFF, .hgt or VRT with one");
    }
    std::copy(gt.begin(), gt.end(), forward_.begin());
    if (!gdal.GDALInvGeoTransform(gt.data(), inverse_.data())) refuse("its geotransform cannot be inverted");
    const OGRSpatialReferenceH crs = gdal.GDALGetSpatialRef(ds);
    if (!crs || is_empty(gdal, crs)) refuse("has no coordinate reference system");
    // A copy, as the dataset's own reference must keep its axis order.
    const SpatialReference raster_crs(gdal, gdal.OSRClone(crs));
    gdal.OSRSetAxisMappingStrategy(raster_crs.get(), OAMS_TRADITIONAL_GIS_ORDER);
    const SpatialReference wgs84(gdal, gdal.OSRNewSpatialReference(nullptr));
    gdal.OSRSetWellKnownGeogCS(wgs84.get(), "WGS84");
    gdal.OSRSetAxisMappingStrategy(wgs84.get(), OAMS_TRADITIONAL_GIS_ORDER);
    if (!gdal.OSRIsSame(raster_crs.get(), wgs84.get())) {
      // The transformations keep copies of both references.
      to_raster_.reset(gdal.OCTNewCoordinateTransformation(wgs84.get(), raster_crs.get()));
      to_wgs84_.reset(gdal.OCTNewCoordinateTransformation(raster_crs.get(), wgs84.get()));
      if (!to_raster_ || !to_wgs84_) refuse("no transformation from WGS84 to its CRS" + last_gdal_error(gdal));
    }
  }

  /// Pixel coordinates of a local (x, y); false when the CRS transformation fails.
  bool pixel(double x_m, double y_m, double& px, double& py) const {
    const GeodeticPoint g = frame_.to_geodetic(Vec3(x_m, y_m, 0.0));
    double u = g.longitude_deg, v = g.latitude_deg;
    if (to_raster_ && !gdal_.OCTTransform(to_raster_.get(), 1, &u, &v, nullptr)) return false;
    px = inverse_[0] + u * inverse_[1] + v * inverse_[2];
    py = inverse_[3] + u * inverse_[4] + v * inverse_[5];
    return std::isfinite(px) && std::isfinite(py);
  }

  /// WGS84 latitude and longitude of a sample, for messages.
  std::pair<double, double> lat_lon_of_sample(double column, double row) const {
    double u = forward_[0] + (column + 0.5) * forward_[1] + (row + 0.5) * forward_[2];
    double v = forward_[3] + (column + 0.5) * forward_[4] + (row + 0.5) * forward_[5];
    if (to_wgs84_) gdal_.OCTTransform(to_wgs84_.get(), 1, &u, &v, nullptr);
    return {v, u};
  }

 private:
  struct TransformDeleter {
    const GdalApi* gdal;
    void operator()(OGRCoordinateTransformationH t) const noexcept { gdal->OCTDestroyCoordinateTransformation(t); }
  };
  using Transform = std::unique_ptr<std::remove_pointer_t<OGRCoordinateTransformationH>, TransformDeleter>;
  const GdalApi& gdal_;
  const LocalGeodeticFrame& frame_;
  std::array<double, 6> forward_{};
  std::array<double, 6> inverse_{};
  Transform to_raster_;
  Transform to_wgs84_;
};

/// Pixel coordinates of every node (i, j) of the planning grid, i in [-1, columns] and j
/// in [-1, rows] (one node beyond each edge, the reach of the edge nodes' cells),
/// interpolated from exact values on a coarser lattice.
class NodePixels {
 public:
  NodePixels(const GdalApi& gdal, const PixelMapping& mapping, const HeightGrid& grid, const Refusal& refuse) {
    step_ = std::max<std::size_t>(1, static_cast<std::size_t>(exact_pixel_step_m / grid.spacing_m()));
    lattice_columns_ = (grid.columns() + 1) / step_ + 2;
    lattice_rows_ = (grid.rows() + 1) / step_ + 2;
    lattice_.resize(lattice_columns_ * lattice_rows_);
    for (std::size_t b = 0; b < lattice_rows_; ++b) {
      for (std::size_t a = 0; a < lattice_columns_; ++a) {
        const double x = grid.bounds().x_min_m + (double(a * step_) - 1.0) * grid.spacing_m();
        const double y = grid.bounds().y_min_m + (double(b * step_) - 1.0) * grid.spacing_m();
        auto& p = lattice_[b * lattice_columns_ + a];
        if (!mapping.pixel(x, y, p[0], p[1])) {
          refuse("the flight area cannot be transformed into the raster's CRS" + last_gdal_error(gdal));
        }
      }
    }
    column_weights_ = weights(grid.columns() + 2, lattice_columns_);
    row_weights_ = weights(grid.rows() + 2, lattice_rows_);
  }

  /// Pixel coordinates of node (i - 1, j - 1): indices are shifted by one so that the
  /// node beyond the west and south edges is index 0.
  std::array<double, 2> at(std::size_t i, std::size_t j) const noexcept {
    return blend_rows(column_blends(i, row_weights_[j].cell), row_weights_[j].fraction);
  }

  // at(i, j) in two steps, for a writer of whole node rows: the blends along x of the two
  // lattice rows around node row j (the same for every node row between those two), then
  // their blend along y. The same operations on the same values as at(), so the same bits.

  /// Node row j's lattice row b (it lies between lattice rows b and b + 1) and its weight.
  std::size_t lattice_row(std::size_t j) const noexcept { return row_weights_[j].cell; }
  double row_fraction(std::size_t j) const noexcept { return row_weights_[j].fraction; }
  /// Along x at column i: x and y on lattice row b, then x and y on lattice row b + 1.
  std::array<double, 4> column_blends(std::size_t i, std::size_t b) const noexcept {
    const auto [a, fu] = column_weights_[i];
    const auto& p00 = lattice_[b * lattice_columns_ + a];
    const auto& p10 = lattice_[b * lattice_columns_ + a + 1];
    const auto& p01 = lattice_[(b + 1) * lattice_columns_ + a];
    const auto& p11 = lattice_[(b + 1) * lattice_columns_ + a + 1];
    return {p00[0] * (1 - fu) + p10[0] * fu, p00[1] * (1 - fu) + p10[1] * fu, p01[0] * (1 - fu) + p11[0] * fu,
            p01[1] * (1 - fu) + p11[1] * fu};
  }
  static std::array<double, 2> blend_rows(const std::array<double, 4>& c, double fv) noexcept {
    return {c[0] * (1 - fv) + c[2] * fv, c[1] * (1 - fv) + c[3] * fv};
  }

  /// Smallest and largest pixel coordinates over every node (the lattice bounds them).
  void extent(double& px0, double& px1, double& py0, double& py1) const noexcept {
    px0 = py0 = std::numeric_limits<double>::infinity();
    px1 = py1 = -std::numeric_limits<double>::infinity();
    for (const auto& p : lattice_) {
      px0 = std::min(px0, p[0]);
      px1 = std::max(px1, p[0]);
      py0 = std::min(py0, p[1]);
      py1 = std::max(py1, p[1]);
    }
  }

 private:
  std::size_t step_ = 1;
  std::size_t lattice_columns_ = 0;
  std::size_t lattice_rows_ = 0;
  std::vector<std::array<double, 2>, LargePageAllocator<std::array<double, 2>>> lattice_;  // written whole
  /// Where a shifted node index falls on the lattice: after lattice point `cell`, at
  /// `fraction` of the step to the next. Per column and per row, taken once.
  struct Weight {
    std::size_t cell = 0;
    double fraction = 0.0;
  };
  std::vector<Weight> column_weights_;
  std::vector<Weight> row_weights_;

  std::vector<Weight> weights(std::size_t nodes, std::size_t lattice_points) const {
    std::vector<Weight> out(nodes);
    for (std::size_t n = 0; n < nodes; ++n) {
      out[n].cell = std::min(n / step_, lattice_points - 2);
      out[n].fraction = double(n - out[n].cell * step_) / double(step_);
    }
    return out;
  }
};

/// The raster samples around the flight area, as metres; a void (nodata) sample is NaN.
struct Window {
  long column0 = 0, row0 = 0;
  long columns = 0, rows = 0;
  // Written whole by the read, and only then: large pages and no zeros first.
  std::vector<float, LargePageAllocator<float>> heights;

  float at(long c, long r) const noexcept { return heights[std::size_t(r * columns + c)]; }
  const float* row(long r) const noexcept { return &heights[std::size_t(r * columns)]; }
};

Window read_samples(const GdalApi& gdal, GDALDatasetH ds, long c0, long r0, long c1, long r1, const Refusal& refuse);

Window read_window(const GdalApi& gdal, GDALDatasetH ds, const NodePixels& nodes, const PixelMapping& mapping,
                   const Refusal& refuse) {
  double px0, px1, py0, py1;
  nodes.extent(px0, px1, py0, py1);
  // Sample indices: sample c sits at pixel coordinate c + 0.5; two samples more on every
  // side cover the conservative rule's one-pixel reach.
  const long c0 = static_cast<long>(std::floor(px0 - 0.5)) - 2;
  const long c1 = static_cast<long>(std::ceil(px1 - 0.5)) + 2;
  const long r0 = static_cast<long>(std::floor(py0 - 0.5)) - 2;
  const long r1 = static_cast<long>(std::ceil(py1 - 0.5)) + 2;
  const long width = gdal.GDALGetRasterXSize(ds), height = gdal.GDALGetRasterYSize(ds);
  if (c0 < 0 || r0 < 0 || c1 >= width || r1 >= height) {
    const auto [lat_a, lon_a] = mapping.lat_lon_of_sample(0, double(height - 1));
    const auto [lat_b, lon_b] = mapping.lat_lon_of_sample(double(width - 1), 0);
    std::string side = c0 < 0 ? "west" : c1 >= width ? "east" : r0 < 0 ? "north" : "south";
    refuse("the flight area (map.bounds, plus one grid cell) reaches beyond the raster's " + side +
           " edge; the raster's samples cover latitude " + number(std::min(lat_a, lat_b)) + " to " +
           number(std::max(lat_a, lat_b)) + " and longitude " + number(std::min(lon_a, lon_b)) + " to " +
           number(std::max(lon_a, lon_b)) + " (a VRT mosaic of neighbouring tiles covers more)");
  }
  const double samples = double(c1 - c0 + 1) * double(r1 - r0 + 1);
  if (samples > max_elevation_window_samples) {
    refuse("the flight area covers " + number(samples, 0) + " raster samples, more than the limit of " +
           number(max_elevation_window_samples, 0) + "; use a coarser raster (gdalwarp -tr) or a smaller area");
  }
  return read_samples(gdal, ds, c0, r0, c1, r1, refuse);
}

/// Samples c0..c1 x r0..r1 (inside the raster) as metres, voids marked.
Window read_samples(const GdalApi& gdal, GDALDatasetH ds, long c0, long r0, long c1, long r1, const Refusal& refuse) {
  Window w;
  w.column0 = c0;
  w.row0 = r0;
  w.columns = c1 - c0 + 1;
  w.rows = r1 - r0 + 1;
  w.heights.resize(std::size_t(w.columns) * std::size_t(w.rows));
  const GDALRasterBandH band = gdal.GDALGetRasterBand(ds, 1);
  if (gdal.GDALRasterIO(band, GF_Read, int(c0), int(r0), int(w.columns), int(w.rows), w.heights.data(), int(w.columns),
                        int(w.rows), GDT_Float32, 0, 0) != CE_None) {
    refuse("cannot read its samples" + last_gdal_error(gdal));
  }
  int has_nodata = 0;
  const double nodata = gdal.GDALGetRasterNoDataValue(band, &has_nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = gdal.GDALGetRasterScale(band, &has_scale);
  const double offset = gdal.GDALGetRasterOffset(band, &has_offset);
  const char* unit_type = gdal.GDALGetRasterUnitType(band);
  const double unit = metres_per_unit(unit_type ? unit_type : "", refuse);
  for (float& v : w.heights) {
    if (!std::isfinite(v) || (has_nodata && double(v) == double(float(nodata)))) {
      v = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    v = float(((has_scale ? scale : 1.0) * v + (has_offset ? offset : 0.0)) * unit);
  }
  return w;
}

bool is_void(float height) noexcept { return std::isnan(height); }

/// Fills every 8-connected void region with the highest valid sample touching it.
void fill_voids(Window& w, const Refusal& refuse) {
  std::vector<long> stack, region;
  std::vector<unsigned char> seen(w.heights.size(), 0);
  for (std::size_t start = 0; start < w.heights.size(); ++start) {
    if (!is_void(w.heights[start]) || seen[start]) continue;
    float rim = -std::numeric_limits<float>::infinity();
    region.clear();
    stack.assign(1, long(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const long k = stack.back();
      stack.pop_back();
      region.push_back(k);
      const long c = k % w.columns, r = k / w.columns;
      for (long dr = -1; dr <= 1; ++dr) {
        for (long dc = -1; dc <= 1; ++dc) {
          const long cc = c + dc, rr = r + dr;
          if (cc < 0 || rr < 0 || cc >= w.columns || rr >= w.rows) continue;
          const long n = rr * w.columns + cc;
          if (!is_void(w.heights[std::size_t(n)])) {
            rim = std::max(rim, w.heights[std::size_t(n)]);
          } else if (!seen[std::size_t(n)]) {
            seen[std::size_t(n)] = 1;
            stack.push_back(n);
          }
        }
      }
    }
    if (!std::isfinite(rim)) refuse("every sample around the flight area is a void (nodata)");
    // Written after the region is complete: a filled sample must not count as a rim.
    for (long k : region) w.heights[std::size_t(k)] = rim;
  }
}

void refuse_voids(const Window& w, const PixelMapping& mapping, const Refusal& refuse) {
  std::size_t count = 0, first = 0;
  for (std::size_t k = 0; k < w.heights.size(); ++k) {
    if (is_void(w.heights[k]) && count++ == 0) first = k;
  }
  if (count == 0) return;
  const long c = w.column0 + long(first) % w.columns, r = w.row0 + long(first) / w.columns;
  const auto [lat, lon] = mapping.lat_lon_of_sample(double(c), double(r));
  refuse(std::to_string(count) + " void (nodata) samples lie under the flight area, the first at latitude " +
         number(lat) + ", longitude " + number(lon) + " (column " + std::to_string(c) + ", row " + std::to_string(r) +
         "); fill them (map.elevation.voids: fill_from_rim) or choose another area");
}

double bilinear_sample(const Window& w, double px, double py) noexcept {
  const double sx = std::clamp(px - 0.5 - double(w.column0), 0.0, double(w.columns - 1));
  const double sy = std::clamp(py - 0.5 - double(w.row0), 0.0, double(w.rows - 1));
  const long c = std::min(static_cast<long>(sx), w.columns - 2);
  const long r = std::min(static_cast<long>(sy), w.rows - 2);
  const double fu = sx - double(c), fv = sy - double(r);
  return (w.at(c, r) * (1 - fu) + w.at(c + 1, r) * fu) * (1 - fv) +
         (w.at(c, r + 1) * (1 - fu) + w.at(c + 1, r + 1) * fu) * fv;
}

/// The window's samples within one pixel of a pixel-space box: columns c0..c1, rows r0..r1.
struct SampleSpan {
  long c0 = 0, c1 = -1, r0 = 0, r1 = -1;
  friend bool operator==(const SampleSpan&, const SampleSpan&) = default;
};

// std::floor and std::ceil as integers for the pixel coordinates' range (|v| < 2^52),
// without a call into libm per node: truncation, then one step where it went the wrong way.
long floor_long(double v) noexcept {
  const long t = static_cast<long>(v);
  return double(t) > v ? t - 1 : t;
}
long ceil_long(double v) noexcept {
  const long t = static_cast<long>(v);
  return double(t) < v ? t + 1 : t;
}

// Inlined: a call per node of the ground was a tenth of the resampling's time.
inline __attribute__((always_inline)) SampleSpan sample_span(const Window& w, double px0, double px1, double py0,
                                                             double py1) noexcept {
  return {std::max(0L, floor_long(px0 - 1.5) - w.column0), std::min(w.columns - 1, ceil_long(px1 + 0.5) - w.column0),
          std::max(0L, floor_long(py0 - 1.5) - w.row0), std::min(w.rows - 1, ceil_long(py1 + 0.5) - w.row0)};
}

/// Lowest and highest sample of a span.
void sample_range(const Window& w, const SampleSpan& s, double& lowest, double& highest) noexcept {
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (long r = s.r0; r <= s.r1; ++r) {
    const float* row = &w.heights[std::size_t(r * w.columns)];
    for (long c = s.c0; c <= s.c1; ++c) {
      low = std::min(low, row[c]);
      high = std::max(high, row[c]);
    }
  }
  lowest = low;
  highest = high;
}

/// The lowest and highest sample of each span of a node row, a run of spans over the same
/// sample rows at a time: the extremes of each sample column over those rows are taken once
/// for the run, and a span's are the extremes of its columns' (a node row of a grid finer
/// than the raster reads the same samples for many nodes). The same samples as
/// sample_range's scan, so the same lowest and highest value; which of equal samples is
/// taken may differ, which only the sign of a zero shows (-0 == +0): a span whose extreme is
/// zero is scanned as sample_range scans it, so every bit is the scan's.
class RowSpanExtremes {
 public:
  /// Into out[k] the lowest and highest sample of spans[k].
  void take(const Window& w, const std::vector<SampleSpan>& spans, std::vector<std::array<double, 2>>& out) {
    out.resize(spans.size());
    for (std::size_t begin = 0; begin < spans.size();) {
      const std::size_t end = run_end(spans, begin);
      take_run(w, spans, begin, end, out);
      begin = end;
    }
  }

 private:
  std::vector<float> column_low_, column_high_;
  long first_column_ = 0;

  /// One past the last span from `begin` on over the same sample rows.
  static std::size_t run_end(const std::vector<SampleSpan>& spans, std::size_t begin) noexcept {
    std::size_t end = begin + 1;
    while (end < spans.size() && spans[end].r0 == spans[begin].r0 && spans[end].r1 == spans[begin].r1) ++end;
    return end;
  }

  void take_run(const Window& w, const std::vector<SampleSpan>& spans, std::size_t begin, std::size_t end,
                std::vector<std::array<double, 2>>& out) {
    long c0 = spans[begin].c0, c1 = spans[begin].c1;
    for (std::size_t k = begin + 1; k < end; ++k) {
      c0 = std::min(c0, spans[k].c0);
      c1 = std::max(c1, spans[k].c1);
    }
    take_columns(w, spans[begin].r0, spans[begin].r1, c0, c1);
    for (std::size_t k = begin; k < end; ++k) {
      if (k > begin && spans[k] == spans[k - 1]) {
        out[k] = out[k - 1];
        continue;
      }
      float low = std::numeric_limits<float>::infinity(), high = -low;
      for (long c = spans[k].c0 - first_column_; c <= spans[k].c1 - first_column_; ++c) {
        low = std::min(low, column_low_[std::size_t(c)]);
        high = std::max(high, column_high_[std::size_t(c)]);
      }
      if (low == 0.0f || high == 0.0f) {
        sample_range(w, spans[k], out[k][0], out[k][1]);
      } else {
        out[k] = {low, high};
      }
    }
  }

  /// The extremes of columns c0..c1 over rows r0..r1, row by row (contiguous samples).
  void take_columns(const Window& w, long r0, long r1, long c0, long c1) {
    first_column_ = c0;
    const std::size_t n = c1 >= c0 ? std::size_t(c1 - c0 + 1) : 0;
    column_low_.assign(n, std::numeric_limits<float>::infinity());
    column_high_.assign(n, -std::numeric_limits<float>::infinity());
    for (long r = r0; r <= r1; ++r) {
      const float* row = w.row(r) + c0;
      for (std::size_t k = 0; k < n; ++k) {
        column_low_[k] = std::min(column_low_[k], row[k]);
        column_high_[k] = std::max(column_high_[k], row[k]);
      }
    }
  }
};

/// The pixel coordinates of the planning grid's nodes a node row at a time, and the span of
/// samples each node of the row reaches.
class NodeRowSpans {
 public:
  NodeRowSpans(const NodePixels& nodes, std::size_t columns) : nodes_(nodes), width_(columns + 2), column_(width_) {
    fill_row(0);
    fill_row(1);
  }

  /// Moves on to node row j (called for j = 0, 1, 2, ... in turn): into `spans` the span of
  /// each of its nodes.
  void next(std::size_t j, const Window& w, std::vector<SampleSpan>& spans) {
    fill_row(j + 2);
    const auto& r0 = ring_[j % 3];
    const auto& r1 = ring_[(j + 1) % 3];
    const auto& r2 = ring_[(j + 2) % 3];
    // Per shifted column, the extremes of the pixel coordinates over the three node rows
    // (lowest x, highest x, lowest y, highest y): a node's square is three such columns.
    // Minima and maxima, so the same in any order as over the nine nodes one by one.
    for (std::size_t i = 0; i < width_; ++i) {
      column_[i] = {std::min({r0[i][0], r1[i][0], r2[i][0]}), std::max({r0[i][0], r1[i][0], r2[i][0]}),
                    std::min({r0[i][1], r1[i][1], r2[i][1]}), std::max({r0[i][1], r1[i][1], r2[i][1]})};
    }
    spans.resize(width_ - 2);
    for (std::size_t i = 0; i + 2 < width_; ++i) {
      // The node's bilinear weight reaches its eight neighbours: bound that square. Any
      // point of the node's cells is inside it, and the raster's bilinear value there
      // blends four samples within a pixel of the point, so within this reach: the
      // highest bounds it from above (conservative), the lowest from below (low).
      const auto& a = column_[i];
      const auto& b = column_[i + 1];
      const auto& c = column_[i + 2];
      spans[i] = sample_span(w, std::min({a[0], b[0], c[0]}), std::max({a[1], b[1], c[1]}),
                             std::min({a[2], b[2], c[2]}), std::max({a[3], b[3], c[3]}));
    }
  }

  /// Pixel coordinates of node (i, j) of the row last moved to.
  const std::array<double, 2>& node(std::size_t i, std::size_t j) const noexcept { return ring_[(j + 1) % 3][i + 1]; }

 private:
  const NodePixels& nodes_;
  std::size_t width_;
  // Pixel coordinates of node rows j - 1, j, j + 1 (shifted indices j, j + 1, j + 2), kept
  // in a ring so that each node row is interpolated once.
  std::array<std::vector<std::array<double, 2>>, 3> ring_;
  std::vector<std::array<double, 4>> column_;
  // NodePixels::column_blends of every column for lattice row blended_row_.
  std::vector<std::array<double, 4>> blends_;
  std::size_t blended_row_ = std::numeric_limits<std::size_t>::max();

  void fill_row(std::size_t shifted_j) {
    const std::size_t b = nodes_.lattice_row(shifted_j);
    if (b != blended_row_) {
      blends_.resize(width_);
      for (std::size_t i = 0; i < width_; ++i) blends_[i] = nodes_.column_blends(i, b);
      blended_row_ = b;
    }
    const double fv = nodes_.row_fraction(shifted_j);
    auto& row = ring_[shifted_j % 3];
    row.resize(width_);
    for (std::size_t i = 0; i < width_; ++i) row[i] = NodePixels::blend_rows(blends_[i], fv);
  }
};

/// The raster on the grid (real-terrain.md, "Two envelopes of the ground"): into `grid`
/// the planning ground (the resampling's), into `low` and `high` each node's lowest and
/// highest sample within one grid cell of it plus one pixel, whatever the resampling (high
/// only under the bilinear resampling: the conservative one's planning ground is it).
void resample(HeightGrid& grid, HeightGrid* low, std::optional<HeightGrid>& high, const Window& w,
              const NodePixels& nodes, ElevationResampling how, double datum_m) {
  NodeRowSpans rows(nodes, grid.columns());
  RowSpanExtremes extremes;
  std::vector<SampleSpan> spans;
  std::vector<std::array<double, 2>> range;  // per node of the row: lowest, highest sample
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    rows.next(j, w, spans);
    extremes.take(w, spans, range);
    for (std::size_t i = 0; i < grid.columns(); ++i) {
      const double lowest = range[i][0], highest = range[i][1];
      const auto& p = rows.node(i, j);
      const double h = how == ElevationResampling::Bilinear ? bilinear_sample(w, p[0], p[1]) : highest;
      grid.at(i, j) = h - datum_m;
      if (low) low->at(i, j) = lowest - datum_m;
      if (high) high->at(i, j) = highest - datum_m;
    }
  }
}

/// The low envelope of resample() a tile at a time, where a query first reads it: each
/// node the lowest sample of the same span, taken from the same pixel coordinates of the
/// node and its eight neighbours (a minimum and a maximum, so in any order the same), so
/// the same values as resample() writes.
class RasterLowFiller final : public TileFiller {
 public:
  RasterLowFiller(Window w, NodePixels nodes, double datum_m)
      : w_(std::move(w)), nodes_(std::move(nodes)), datum_m_(datum_m) {}

  void fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const override {
    SampleSpan last{std::numeric_limits<long>::max(), 0, 0, 0};
    double lowest = 0.0, highest = 0.0;
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        double px0 = std::numeric_limits<double>::infinity(), px1 = -px0, py0 = px0, py1 = -px0;
        for (std::size_t dj = 0; dj < 3; ++dj) {
          for (std::size_t di = 0; di < 3; ++di) {
            const auto p = nodes_.at(i + di, j + dj);  // shifted indices, as resample's rows
            px0 = std::min(px0, p[0]);
            px1 = std::max(px1, p[0]);
            py0 = std::min(py0, p[1]);
            py1 = std::max(py1, p[1]);
          }
        }
        const SampleSpan span = sample_span(w_, px0, px1, py0, py1);
        if (!(span == last)) {
          sample_range(w_, span, lowest, highest);
          last = span;
        }
        out.set_keeping_summary(i, j, lowest - datum_m_);
      }
    }
  }

 private:
  Window w_;
  NodePixels nodes_;
  double datum_m_;
};

const char* resampling_name(ElevationResampling how) {
  return how == ElevationResampling::Bilinear ? "bilinear" : "conservative";
}

/// GDAL's table, its drivers registered.
const GdalApi& registered_gdal(const ElevationRequest& request) {
  const GdalApi& gdal = io_detail::gdal_api(request.scenario_file, request.field);
  register_drivers(gdal);
  return gdal;
}

/// The raster a request names, opened for reading, with its pixel mapping; GDAL's own
/// messages are held back meanwhile (they go into ours).
struct OpenRaster {
  OpenRaster(const ElevationRequest& request, const LocalGeodeticFrame& frame)
      : refuse(request),
        gdal(registered_gdal(request)),
        quiet(gdal),
        ds(gdal, open(request)),
        mapping(gdal, ds.get(), frame, refuse) {}

  const Refusal refuse;
  const GdalApi& gdal;
  const QuietGdal quiet;
  const GdalDataset ds;
  const PixelMapping mapping;

 private:
  /// The dataset, or a refusal; called once refuse, gdal and quiet are set.
  GDALDatasetH open(const ElevationRequest& request) const {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(request.file, ec)) refuse("missing or not a regular file");
    const GDALDatasetH h =
        gdal.GDALOpenEx(request.file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
    if (!h) refuse("GDAL cannot open it as a raster" + last_gdal_error(gdal));
    if (gdal.GDALGetRasterCount(h) < 1) {
      gdal.GDALClose(h);
      refuse("has no raster band");
    }
    return h;
  }
};

}  // namespace

std::shared_ptr<const GridTerrain> load_elevation(const ElevationRequest& request, const LocalGeodeticFrame& frame,
                                                  const MapBounds& bounds, double spacing_m) {
  const OpenRaster raster(request, frame);
  const Refusal& refuse = raster.refuse;
  const GdalApi& gdal = raster.gdal;
  HeightGrid grid(bounds, spacing_m);
  grid.prefer_large_pages();  // resample() writes every node
  NodePixels nodes(gdal, raster.mapping, grid, refuse);
  Window window = read_window(gdal, raster.ds.get(), nodes, raster.mapping, refuse);
  if (request.voids == ElevationVoids::FillFromRim) {
    fill_voids(window, refuse);
  } else {
    refuse_voids(window, raster.mapping, refuse);
  }
  std::optional<HeightGrid> high;
  if (request.resampling != ElevationResampling::Conservative) {
    high.emplace(bounds, spacing_m);
    high->prefer_large_pages();
  }
  const double datum_m = frame.origin().altitude_m;
  const std::string description = request.file.filename().string() + " (" +
                                  gdal.GDALGetDescription(gdal.GDALGetDatasetDriver(raster.ds.get())) + ", " +
                                  resampling_name(request.resampling) + " resampling)";
  if (request.low_on_demand) {
    resample(grid, nullptr, high, window, nodes, request.resampling, datum_m);
    auto low = std::make_shared<const RasterLowFiller>(std::move(window), std::move(nodes), datum_m);
    return std::make_shared<const GridTerrain>(std::move(grid), std::move(low), std::move(high), description);
  }
  HeightGrid low(bounds, spacing_m);
  low.prefer_large_pages();
  resample(grid, &low, high, window, nodes, request.resampling, datum_m);
  return std::make_shared<const GridTerrain>(std::move(grid), std::move(low), std::move(high), description);
}

std::vector<double> raster_heights_at(const ElevationRequest& request, const LocalGeodeticFrame& frame,
                                      std::span<const Vec2> points) {
  const OpenRaster raster(request, frame);
  const long width = raster.gdal.GDALGetRasterXSize(raster.ds.get());
  const long height = raster.gdal.GDALGetRasterYSize(raster.ds.get());
  std::vector<double> out;
  out.reserve(points.size());
  for (const Vec2& p : points) {
    double px = 0.0, py = 0.0;
    const bool mapped = raster.mapping.pixel(p.x(), p.y(), px, py);
    const long c = mapped ? static_cast<long>(std::floor(px - 0.5)) : -1;
    const long r = mapped ? static_cast<long>(std::floor(py - 0.5)) : -1;
    if (c < 0 || r < 0 || c + 1 >= width || r + 1 >= height) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const Window w = read_samples(raster.gdal, raster.ds.get(), c, r, c + 1, r + 1, raster.refuse);
    const bool void_sample = std::any_of(w.heights.begin(), w.heights.end(), is_void);
    out.push_back(void_sample ? std::numeric_limits<double>::quiet_NaN()
                              : bilinear_sample(w, px, py) - frame.origin().altitude_m);
  }
  return out;
}

}  // namespace uavplan
