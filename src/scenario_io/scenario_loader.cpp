#include "uavplan/scenario_io/scenario_loader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <new>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "uavplan/core/message_number.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/core/utf8_validation.hpp"
#include "uavplan/geo/airspace_file.hpp"
#include "uavplan/geo/elevation_raster.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/footprint_ground.hpp"
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/polygon.hpp"
#include "uavplan/vehicle/point_refusal.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

namespace {

// Caps that keep a hostile or mistyped file from exhausting memory or time. They are far
// above any real mission (a city district has a few thousand buildings).
constexpr std::size_t max_list_items = 10'000;  // peaks, threats, zones, events
constexpr std::size_t max_buildings = 200'000;
constexpr std::size_t max_polygon_vertices = 10'000;
constexpr double max_abs_coordinate_m = 1.0e8;  // 100,000 km: beyond any local frame
// Heights far beyond any terrain, but small enough that sums over every layer stay finite:
// an infinite height would turn into NaN in the bilinear blend and pass clearance checks.
constexpr double max_abs_height_m = 1.0e5;
constexpr std::uintmax_t max_file_bytes = 64u << 20;
constexpr int supported_format_version = 1;

constexpr double deg_to_rad = std::numbers::pi / 180.0;

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

/// Strict typed access to a YAML tree: every failure names the file, the dotted field
/// path and the reason.
class Reader {
 public:
  Reader(std::string file, std::filesystem::path base_dir, const ScenarioLimits& limits)
      : file_(std::move(file)), base_dir_(std::move(base_dir)), limits_(limits) {}

  const ScenarioLimits& limits() const noexcept { return limits_; }

  /// Geographic fields are converted through the frame at this origin (geo_origin).
  void set_origin(const GeoOrigin& origin) { frame_.emplace(origin); }
  const LocalGeodeticFrame* frame() const noexcept { return frame_ ? &*frame_ : nullptr; }
  /// Relative file names in the scenario start here (its directory, or file_base_dir).
  void set_base_dir(std::filesystem::path dir) { base_dir_ = std::move(dir); }

  /// A file the scenario names, resolved against the base directory.
  std::filesystem::path file_path(const YAML::Node& map, const std::string& path, const char* key) const {
    const std::string name = text(required(map, path, key), join(path, key));
    if (name.empty()) fail(join(path, key), "must name a file");
    const std::filesystem::path file(name);
    return file.is_absolute() ? file : base_dir_ / file;
  }

  /// A horizontal position given either as local metres (x_key, y_key) or as WGS84
  /// latitude_deg / longitude_deg.
  Vec2 place(const YAML::Node& n, const std::string& path, const char* x_key = "x_m", const char* y_key = "y_m") const {
    const bool geographic = has(n, "latitude_deg") || has(n, "longitude_deg");
    if (geographic && (has(n, x_key) || has(n, y_key))) {
      fail(path, std::string("give either ") + x_key + ", " + y_key + " or latitude_deg, longitude_deg, not both");
    }
    if (!geographic) return {coordinate(n, path, x_key), coordinate(n, path, y_key)};
    return local_of(latitude(n, path, "latitude_deg"), longitude(n, path, "longitude_deg"), path);
  }

  double latitude(const YAML::Node& n, const std::string& path, const char* key) const {
    const double v = number(n, path, key);
    if (std::abs(v) > 90.0) fail(join(path, key), "must be in [-90, 90] degrees, got " + message_number(v));
    return v;
  }

  double longitude(const YAML::Node& n, const std::string& path, const char* key) const {
    const double v = number(n, path, key);
    if (std::abs(v) > 180.0) fail(join(path, key), "must be in [-180, 180] degrees, got " + message_number(v));
    return v;
  }

  /// Local (x, y) of a WGS84 position.
  Vec2 local_of(double latitude_deg, double longitude_deg, const std::string& path) const {
    if (!frame_) fail(path, "a geographic position needs geo_origin (the local frame's origin)");
    const Vec3 local = frame_->to_local(GeodeticPoint{latitude_deg, longitude_deg, frame_->origin().altitude_m});
    return {check_coordinate(local.x(), path), check_coordinate(local.y(), path)};
  }

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, path, reason);
  }

  /// The node must be a mapping whose keys are all in `allowed`, without duplicates.
  void expect_map(const YAML::Node& n, const std::string& path, std::initializer_list<std::string_view> allowed) const {
    if (!n.IsMap()) fail(path, "expected a mapping, got " + describe(n));
    std::set<std::string> seen;
    for (const auto& entry : n) {
      if (!entry.first.IsScalar()) fail(path, "keys must be plain names");
      const std::string& key = entry.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(join(path, key), "unknown field (allowed here: " + list + ")");
      }
      if (!seen.insert(key).second) fail(join(path, key), "field given twice");
    }
  }

  static bool has(const YAML::Node& map, const char* key) { return bool(map[key]); }

  YAML::Node required(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node n = map[key];
    if (!n) fail(join(path, key), "missing required field");
    return n;
  }

  std::vector<YAML::Node> list(const YAML::Node& n, const std::string& path, std::size_t max_items) const {
    if (!n.IsSequence()) fail(path, "expected a list, got " + describe(n));
    if (n.size() > max_items) {
      fail(path, "has " + std::to_string(n.size()) + " items, more than the limit of " + std::to_string(max_items));
    }
    return {n.begin(), n.end()};
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a number, got " + describe(n));
    // A quoted scalar ("100") is text in YAML; numbers must be written plain.
    if (n.Tag() == "!") fail(path, "expected a number, got the quoted text " + describe(n));
    std::string_view s = n.Scalar();
    const std::string_view original = s;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (is_special_float(s)) fail(path, "must be a finite number, got '" + std::string(original) + "'");
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ptr != s.data() + s.size()) {
      fail(path, "expected a number, got '" + std::string(original) + "'");
    }
    if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
      fail(path, "must be a finite number, got '" + std::string(original) + "'");
    }
    if (ec != std::errc()) fail(path, "expected a number, got '" + std::string(original) + "'");
    return v;
  }

  double number(const YAML::Node& map, const std::string& path, const char* key) const {
    return number(required(map, path, key), join(path, key));
  }

  double number_or(const YAML::Node& map, const std::string& path, const char* key, double fallback) const {
    return has(map, key) ? number(map[key], join(path, key)) : fallback;
  }

  double positive(const YAML::Node& map, const std::string& path, const char* key) const {
    return check_positive(number(map, path, key), join(path, key));
  }

  double positive_or(const YAML::Node& map, const std::string& path, const char* key, double fallback) const {
    return has(map, key) ? check_positive(number(map[key], join(path, key)), join(path, key)) : fallback;
  }

  double check_positive(double v, const std::string& path) const {
    if (!(v > 0.0)) fail(path, "must be greater than 0, got " + message_number(v));
    return v;
  }

  double check_non_negative(double v, const std::string& path) const {
    if (v < 0.0) fail(path, "must not be negative, got " + message_number(v));
    return v;
  }

  double coordinate(const YAML::Node& map, const std::string& path, const char* key) const {
    return check_coordinate(number(map, path, key), join(path, key));
  }

  double check_coordinate(double v, const std::string& path) const {
    if (std::abs(v) > max_abs_coordinate_m) {
      fail(path, "magnitude " + message_number(v) + " m is beyond the limit of " +
                     message_number(max_abs_coordinate_m) + " m");
    }
    return v;
  }

  double check_height(double v, const std::string& path) const {
    if (std::abs(v) > max_abs_height_m) {
      fail(path,
           "magnitude " + message_number(v) + " m is beyond the limit of " + message_number(max_abs_height_m) + " m");
    }
    return v;
  }

  /// Angle in degrees in (0, max_deg], returned in radians.
  double angle_deg(const YAML::Node& map, const std::string& path, const char* key, double fallback_rad,
                   double max_deg) const {
    if (!has(map, key)) return fallback_rad;
    const double deg = number(map[key], join(path, key));
    if (!(deg > 0.0) || deg > max_deg) {
      fail(join(path, key), "must be in (0, " + message_number(max_deg) + "] degrees, got " + message_number(deg));
    }
    return deg * deg_to_rad;
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a text value, got " + describe(n));
    return n.Scalar();
  }

  std::string text_or(const YAML::Node& map, const std::string& path, const char* key, std::string fallback) const {
    return has(map, key) ? text(map[key], join(path, key)) : std::move(fallback);
  }

  std::uint64_t unsigned_integer(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || n.Tag() == "!") { fail(path, "expected a non-negative integer, got " + describe(n)); }
    const std::string& s = n.Scalar();
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
      fail(path, "expected a non-negative integer (at most 2^64 - 1), got '" + s + "'");
    }
    return v;
  }

  Vec2 point2(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != 2) { fail(path, "expected a vertex [x_m, y_m], got " + describe(n)); }
    return {check_coordinate(number(n[0], path + "[0]"), path + "[0]"),
            check_coordinate(number(n[1], path + "[1]"), path + "[1]")};
  }

  std::vector<Vec2> polygon(const YAML::Node& n, const std::string& path) const {
    std::vector<Vec2> ring;
    for (const YAML::Node& v : list(n, path, max_polygon_vertices)) {
      ring.push_back(point2(v, indexed(path, ring.size())));
    }
    return checked_ring(std::move(ring), path);
  }

  std::vector<Vec2> checked_ring(std::vector<Vec2> ring, const std::string& path) const {
    // A repeated closing vertex is allowed (the point test accepts closed rings).
    std::size_t distinct = ring.size();
    if (distinct > 1 && ring.front() == ring.back()) --distinct;
    if (distinct < 3) { fail(path, "a polygon needs at least 3 vertices, got " + std::to_string(distinct)); }
    if (ring_is_collinear(ring)) fail(path, "polygon has zero area (its vertices are collinear)");
    // The one rule for every ring of a zone or footprint (map/polygon.hpp): the even-odd
    // test would read the inside of a self-crossing ring as outside.
    if (const auto crossing = first_self_crossing(ring)) {
      fail(path, "the ring crosses or overlaps itself: edge " + describe_edge(ring, crossing->first_edge) +
                     " meets edge " + describe_edge(ring, crossing->second_edge) + " at " +
                     describe_point(crossing->point) +
                     " m, so the even-odd rule would count parts of its inside as outside; list each "
                     "vertex once, in order around the ring");
    }
    return ring;
  }

  /// Edge i of a ring as the user wrote it: its number and its two ends.
  static std::string describe_edge(const std::vector<Vec2>& ring, std::size_t i) {
    // Without the closing copy of vertex 0, as first_self_crossing numbers the edges.
    const std::size_t n = ring.size() > 1 && ring.front() == ring.back() ? ring.size() - 1 : ring.size();
    return std::to_string(i) + " " + describe_point(ring[i]) + "-" + describe_point(ring[(i + 1) % n]);
  }

  static std::string describe_point(const Vec2& p) {
    return "(" + message_number(p.x()) + ", " + message_number(p.y()) + ")";
  }

  /// A polygon given as [latitude_deg, longitude_deg] vertices, in local metres.
  std::vector<Vec2> polygon_lat_lon(const YAML::Node& n, const std::string& path) const {
    std::vector<Vec2> ring;
    for (const YAML::Node& v : list(n, path, max_polygon_vertices)) {
      const std::string vpath = indexed(path, ring.size());
      if (!v.IsSequence() || v.size() != 2)
        fail(vpath, "expected a vertex [latitude_deg, longitude_deg], got " + describe(v));
      const double lat = number(v[0], vpath + "[0]");
      const double lon = number(v[1], vpath + "[1]");
      if (std::abs(lat) > 90.0)
        fail(vpath + "[0]", "latitude must be in [-90, 90] degrees, got " + message_number(lat));
      if (std::abs(lon) > 180.0)
        fail(vpath + "[1]", "longitude must be in [-180, 180] degrees, got " + message_number(lon));
      ring.push_back(local_of(lat, lon, vpath));
    }
    return checked_ring(std::move(ring), path);
  }

  const std::string& file() const noexcept { return file_; }

 private:
  static bool is_special_float(std::string_view s) {
    if (!s.empty() && s.front() == '-') s.remove_prefix(1);
    for (std::string_view special :
         {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "nan", "NaN", "inf", "Inf", "infinity", "Infinity"}) {
      if (s == special) return true;
    }
    return false;
  }

  std::string file_;
  std::filesystem::path base_dir_;
  ScenarioLimits limits_;
  std::optional<LocalGeodeticFrame> frame_;
};

// ---------------------------------------------------------------------------------------
// Map layers

MapBounds read_bounds(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"x_min_m", "x_max_m", "y_min_m", "y_max_m"});
  MapBounds b{r.coordinate(n, path, "x_min_m"), r.coordinate(n, path, "x_max_m"), r.coordinate(n, path, "y_min_m"),
              r.coordinate(n, path, "y_max_m")};
  if (!(b.x_max_m > b.x_min_m)) {
    r.fail(join(path, "x_max_m"), "must be greater than x_min_m (" + message_number(b.x_min_m) + ")");
  }
  if (!(b.y_max_m > b.y_min_m)) {
    r.fail(join(path, "y_max_m"), "must be greater than y_min_m (" + message_number(b.y_min_m) + ")");
  }
  return b;
}

BaseTerrain read_base_terrain(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"a", "b", "c", "d", "e", "f", "g", "scale_m", "offset"});
  BaseTerrain t;
  t.a = r.number(n, path, "a");
  t.b = r.number(n, path, "b");
  t.c = r.number(n, path, "c");
  t.d = r.number(n, path, "d");
  t.e = r.number(n, path, "e");
  t.f = r.number(n, path, "f");
  t.g = r.number(n, path, "g");
  t.scale_m = r.number_or(n, path, "scale_m", 1.0);
  t.offset = r.number_or(n, path, "offset", 0.0);
  // |sin|, |cos| <= 1 bound eq. 8, so this is the highest the base terrain can reach.
  const double reach =
      std::abs(t.scale_m) * (1.0 + std::abs(t.b) + std::abs(t.c) + std::abs(t.e) + std::abs(t.f) + std::abs(t.offset));
  if (!(reach <= max_abs_height_m)) {
    r.fail(join(path, "scale_m"), "the base terrain could reach " + message_number(reach) + " m, beyond the limit of " +
                                      message_number(max_abs_height_m) + " m");
  }
  return t;
}

Peak read_peak(const Reader& r, const YAML::Node& n, const std::string& path, std::size_t i) {
  r.expect_map(n, path, {"name", "x_m", "y_m", "height_m", "x_decay_m", "y_decay_m"});
  Peak p;
  p.name = r.text_or(n, path, "name", "peak " + std::to_string(i));
  p.x_m = r.coordinate(n, path, "x_m");
  p.y_m = r.coordinate(n, path, "y_m");
  p.height_m = r.check_height(r.check_non_negative(r.number(n, path, "height_m"), join(path, "height_m")),
                              join(path, "height_m"));
  p.x_decay_m = r.positive(n, path, "x_decay_m");
  p.y_decay_m = r.positive(n, path, "y_decay_m");
  return p;
}

Threat read_threat(const Reader& r, const YAML::Node& n, const std::string& path, const std::string& default_name) {
  r.expect_map(n, path, {"name", "x_m", "y_m", "latitude_deg", "longitude_deg", "alpha", "b", "c", "d", "n"});
  Threat t;
  t.name = r.text_or(n, path, "name", default_name);
  const Vec2 centre = r.place(n, path);
  t.x_m = centre.x();
  t.y_m = centre.y();
  t.alpha = r.positive(n, path, "alpha");
  t.b = r.positive(n, path, "b");
  t.c = r.positive(n, path, "c");
  t.d = r.positive(n, path, "d");
  t.n = r.positive(n, path, "n");
  const double peak = t.alpha / std::pow(t.b, t.n);  // the field at the centre (eq. 10)
  if (!(peak <= max_abs_height_m)) {
    r.fail(join(path, "alpha"), "the threat field would reach alpha / b^n = " + message_number(peak) +
                                    " m at its centre, beyond the limit of " + message_number(max_abs_height_m) + " m");
  }
  return t;
}

/// What a building's height_m is measured from.
enum class HeightReference { AboveDatum, AboveGround };

HeightReference read_height_reference(const Reader& r, const YAML::Node& n, const std::string& path, const char* key,
                                      HeightReference fallback) {
  if (!Reader::has(n, key)) return fallback;
  const std::string ref = r.text(n[key], join(path, key));
  if (ref == "above_datum") return HeightReference::AboveDatum;
  if (ref == "above_ground") return HeightReference::AboveGround;
  r.fail(join(path, key), "must be above_datum or above_ground, got '" + ref + "'");
}

FloorBuild read_floor_build(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (!Reader::has(n, "floor_build")) return FloorBuild::automatic;
  const std::string how = r.text(n["floor_build"], join(path, "floor_build"));
  if (how == "automatic") return FloorBuild::automatic;
  if (how == "whole") return FloorBuild::whole;
  if (how == "on_demand") return FloorBuild::on_demand;
  r.fail(join(path, "floor_build"), "must be automatic, whole or on_demand, got '" + how + "'");
}

/// Physical memory of this machine, bytes; 0 when the system does not say.
double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

/// The map's size is bounded by the memory of its grids (map_memory_budget.hpp): refused
/// at the resolution, with the budget's own field named.
void check_memory_budget(const Reader& r, const MapSpec& spec, const std::string& path,
                         bool ground_sampled_whole = false) {
  const double bytes = map_grid_bytes(spec, ground_sampled_whole);
  if (bytes <= spec.memory_budget_bytes) return;
  const auto mb = [](double b) { return message_number(std::round(b / 1048576.0 * 10.0) / 10.0); };
  r.fail(join(path, "resolution_m"), "the map's grids would take about " + mb(bytes) + " MB, more than the limit of " +
                                         mb(spec.memory_budget_bytes) + " MB (" + join(path, "memory_budget_mb") +
                                         "); use a coarser resolution or a smaller area, or raise " +
                                         join(path, "memory_budget_mb") + " if the machine has the memory");
}

/// The ground of the scenario as read so far (the buildings come after every ground
/// layer): the elevation raster, else eqs. 8-9, sampled under footprints on the map's grid.
class ScenarioGround {
 public:
  explicit ScenarioGround(const MapSpec& spec)
      : spec_(spec), analytic_(spec.base_terrain, spec.peaks, spec.horizontal_unit_m) {}

  FootprintGround highest_under(const std::vector<Vec2>& footprint) const {
    const TerrainSource& source = spec_.elevation ? static_cast<const TerrainSource&>(*spec_.elevation) : analytic_;
    return highest_ground_under(footprint, source, spec_.bounds, spec_.resolution_m);
  }

 private:
  const MapSpec& spec_;
  AnalyticTerrain analytic_;
};

/// A building given above the datum whose roof does not rise above the ground under it:
/// most likely a height meant above the ground (issue 36, item 4).
struct BuriedRoof {
  std::string field;
  std::string name;
  double roof_m;
  FootprintGround ground;
};

Building read_building(const Reader& r, const YAML::Node& n, const std::string& path, std::size_t i,
                       const ScenarioGround& ground, HeightReference default_reference,
                       std::vector<BuriedRoof>& buried) {
  r.expect_map(n, path, {"name", "footprint", "x_m", "y_m", "width_m", "depth_m", "height_m", "height_reference"});
  Building b;
  b.name = r.text_or(n, path, "name", "building " + std::to_string(i));
  b.height_m = r.check_height(r.number(n, path, "height_m"), join(path, "height_m"));
  const HeightReference reference = read_height_reference(r, n, path, "height_reference", default_reference);
  const bool box =
      Reader::has(n, "x_m") || Reader::has(n, "y_m") || Reader::has(n, "width_m") || Reader::has(n, "depth_m");
  if (Reader::has(n, "footprint")) {
    if (box) r.fail(path, "give either footprint or the box fields x_m, y_m, width_m, depth_m, not both");
    b.footprint = r.polygon(n["footprint"], join(path, "footprint"));
  } else {
    if (!box) r.fail(join(path, "footprint"), "missing: give footprint or x_m, y_m, width_m, depth_m");
    const double x = r.coordinate(n, path, "x_m");
    const double y = r.coordinate(n, path, "y_m");
    const double hw = r.positive(n, path, "width_m") / 2.0;
    const double hd = r.positive(n, path, "depth_m") / 2.0;
    b.footprint = {{x - hw, y - hd}, {x + hw, y - hd}, {x + hw, y + hd}, {x - hw, y + hd}};
  }
  const FootprintGround under = ground.highest_under(b.footprint);
  if (reference == HeightReference::AboveGround) {
    // Above the highest ground under it, so that no part of the roof is below the height
    // asked for; the lower side of a building on a slope stands taller.
    r.check_positive(b.height_m, join(path, "height_m"));
    b.height_m = r.check_height(under.height_m + b.height_m, join(path, "height_m"));
  } else if (b.height_m <= under.height_m) {
    buried.push_back({path, b.name, b.height_m, under});
  }
  return b;
}

/// A length for a message: to the decimetre, which is all a roof or the ground needs.

/// Notes naming the buried roofs: the first ten, then how many more.
void note_buried_roofs(const std::vector<BuriedRoof>& buried, std::vector<std::string>& notes) {
  constexpr std::size_t named = 10;
  for (std::size_t k = 0; k < std::min(buried.size(), named); ++k) {
    const BuriedRoof& b = buried[k];
    notes.push_back("building '" + b.name + "' (" + b.field + "): its roof, " + message_metres(b.roof_m) +
                    " m above the datum, is at or below the ground under its footprint, which reaches " +
                    message_metres(b.ground.height_m) + " m at (" + message_metres(b.ground.where.x()) + ", " +
                    message_metres(b.ground.where.y()) +
                    ") m: building heights are measured above the datum (height_reference: above_ground "
                    "measures them from the highest ground under the footprint)");
  }
  if (buried.size() > named) {
    notes.push_back(std::to_string(buried.size() - named) + " more buildings (" + std::to_string(buried.size()) +
                    " in all) have their roof at or below the ground under them");
  }
}

NoFlyZone read_no_fly_zone(const Reader& r, const YAML::Node& n, const std::string& path,
                           const std::string& default_name) {
  r.expect_map(n, path, {"name", "circle", "polygon", "polygon_lat_lon", "floor_m", "ceiling_m"});
  NoFlyZone z;
  z.name = r.text_or(n, path, "name", default_name);
  const bool circle = Reader::has(n, "circle");
  const bool polygon = Reader::has(n, "polygon");
  const bool polygon_lat_lon = Reader::has(n, "polygon_lat_lon");
  if (int(circle) + int(polygon) + int(polygon_lat_lon) != 1) {
    r.fail(path, "give exactly one of circle, polygon or polygon_lat_lon");
  }
  if (circle) {
    const std::string cpath = join(path, "circle");
    const YAML::Node c = n["circle"];
    r.expect_map(c, cpath, {"x_m", "y_m", "latitude_deg", "longitude_deg", "radius_m"});
    z.shape = NoFlyZone::Shape::Circle;
    z.centre = r.place(c, cpath);
    z.radius_m = r.positive(c, cpath, "radius_m");
  } else if (polygon) {
    z.shape = NoFlyZone::Shape::Polygon;
    z.polygon = r.polygon(n["polygon"], join(path, "polygon"));
  } else {
    z.shape = NoFlyZone::Shape::Polygon;
    z.polygon = r.polygon_lat_lon(n["polygon_lat_lon"], join(path, "polygon_lat_lon"));
  }
  z.floor_m = r.number_or(n, path, "floor_m", z.floor_m);
  z.ceiling_m = r.number_or(n, path, "ceiling_m", z.ceiling_m);
  if (!(z.floor_m < z.ceiling_m)) {
    r.fail(join(path, "floor_m"), "must be below ceiling_m (" + message_number(z.ceiling_m) + ")");
  }
  return z;
}

ElevationRequest read_elevation_request(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"file", "resampling", "voids"});
  ElevationRequest e;
  e.scenario_file = r.file();
  e.field = path;
  e.file = r.file_path(n, path, "file");
  const std::string how = r.text_or(n, path, "resampling", "conservative");
  if (how == "conservative") {
    e.resampling = ElevationResampling::Conservative;
  } else if (how == "bilinear") {
    e.resampling = ElevationResampling::Bilinear;
  } else {
    r.fail(join(path, "resampling"), "must be conservative or bilinear, got '" + how + "'");
  }
  const std::string voids = r.text_or(n, path, "voids", "refuse");
  if (voids == "refuse") {
    e.voids = ElevationVoids::Refuse;
  } else if (voids == "fill_from_rim") {
    e.voids = ElevationVoids::FillFromRim;
  } else {
    r.fail(join(path, "voids"), "must be refuse or fill_from_rim, got '" + voids + "'");
  }
  return e;
}

void read_elevation(const Reader& r, const YAML::Node& n, const std::string& path, MapSpec& spec) {
  if (!r.frame()) r.fail(path, "an elevation raster needs geo_origin, which places the map on the Earth");
  if (spec.base_terrain || !spec.peaks.empty()) {
    r.fail(path, "give either an elevation raster or base_terrain / peaks, not both");
  }
  const ElevationRequest request = read_elevation_request(r, n, path);
  try {
    spec.elevation = load_elevation(request, *r.frame(), spec.bounds, spec.resolution_m);
    spec.elevation_file = request.file;
  } catch (const std::bad_alloc&) { r.fail(path, "not enough memory to read the elevation raster"); }
}

/// The two envelopes of the scenario's ground on the map's grid (docs/real-terrain.md, "Two
/// envelopes of the ground"): the raster's own grids, or the analytic layers' node bounds
/// (built here once, the same as the map's bit for bit). A raster on another grid than the
/// map's (the loader makes none) is resampled as the map would resample it.
class GroundEnvelopes {
 public:
  explicit GroundEnvelopes(const MapSpec& spec) {
    const HeightGrid probe(spec.bounds, spec.resolution_m);
    if (spec.elevation && spec.elevation->grid().spacing_m() == probe.spacing_m() &&
        spec.elevation->grid().columns() == probe.columns() && spec.elevation->grid().rows() == probe.rows() &&
        spec.elevation->grid().bounds().x_min_m == probe.bounds().x_min_m &&
        spec.elevation->grid().bounds().y_min_m == probe.bounds().y_min_m) {
      // The high envelope is the planning grid itself under the conservative resampling,
      // a grid of the raster's own under the bilinear one.
      high_ = std::shared_ptr<const HeightGrid>(spec.elevation, &spec.elevation->high_grid());
      // Filled everywhere if it is filled where read: zones above ground are few and wide.
      low_ = std::shared_ptr<const HeightGrid>(spec.elevation, &spec.elevation->low_grid());
      return;
    }
    if (!spec.elevation) {
      // Sampled a zone's window at a time when range() reads it (the nodes the whole
      // sampling gives, bit for bit): a map of 10^9 nodes is not sampled whole twice here.
      analytic_.emplace(spec.base_terrain, spec.peaks, spec.horizontal_unit_m);
      shape_ = std::make_shared<HeightGrid>(spec.bounds, spec.resolution_m);
      return;
    }
    HeightGrid high = probe, low = probe;
    spec.elevation->sample_nodes(high);
    spec.elevation->sample_low_nodes(low);
    high_ = std::make_shared<const HeightGrid>(std::move(high));
    low_ = std::make_shared<const HeightGrid>(std::move(low));
  }

  /// The lowest low-ground node and the highest high-envelope node of the cells that meet
  /// the box (clamped to the map): no point of the box has real ground below the first or
  /// above the second (over a raster, no sample round any of its points).
  std::pair<double, double> range(const MapBounds& box) const {
    const MapBounds& b = (shape_ ? *shape_ : *high_).bounds();
    const MapBounds clamped{std::max(box.x_min_m, b.x_min_m), std::min(box.x_max_m, b.x_max_m),
                            std::max(box.y_min_m, b.y_min_m), std::min(box.y_max_m, b.y_max_m)};
    if (!shape_) return {low_->min_node_in(clamped), high_->max_node_in(clamped)};
    AnalyticTerrain::NodeWindow w{};
    shape_->node_range(clamped, w.i0, w.i1, w.j0, w.j1);
    // One grid of the map's shape holds each envelope's window in turn: only its pages
    // are touched.
    analytic_->sample_low_nodes_in(w, *shape_);
    const double low = shape_->min_node_in(clamped);
    analytic_->sample_nodes_in(w, *shape_);
    return {low, shape_->max_node_in(clamped)};
  }

 private:
  std::shared_ptr<const HeightGrid> high_, low_;  ///< a raster's, whole
  std::optional<AnalyticTerrain> analytic_;       ///< or the analytic ground, sampled where read
  std::shared_ptr<HeightGrid> shape_;
};

/// The zones of an airspace file that reach the flight area, in the local frame. A lower
/// limit above ground becomes a floor above the lowest ground under the zone, of the low
/// envelope (at or below every raster sample there), and an upper one a ceiling above the
/// highest, of the high envelope (at or above them): the flat band holds the zone's own at
/// every point under it, so the zone only grows.
std::vector<NoFlyZone> read_airspace_zones(const Reader& r, const YAML::Node& n, const std::string& path,
                                           const MapSpec& spec, std::vector<std::string>& notes,
                                           std::vector<std::filesystem::path>& files) {
  r.expect_map(n, path, {"file"});
  if (!r.frame()) r.fail(path, "an airspace file needs geo_origin, which places the map on the Earth");
  const std::filesystem::path file = r.file_path(n, path, "file");
  files.push_back(file);
  const double datum = r.frame()->origin().altitude_m;
  std::vector<NoFlyZone> zones;
  std::optional<GroundEnvelopes> envelopes;  // once a zone has a limit above ground
  for (const AirspaceFeature& f : read_airspace_file(file)) {
    NoFlyZone z;
    z.name = f.name;
    z.shape = NoFlyZone::Shape::Polygon;
    for (const auto& v : f.ring_lat_lon_deg) z.polygon.push_back(r.local_of(v[0], v[1], join(path, "file")));
    const std::string where = "'" + file.filename().string() + "' " + f.field + " '" + f.name + "'";
    if (!z.footprint_bounds().overlaps(spec.bounds)) {
      notes.push_back("airspace " + where + " lies outside the flight area: skipped");
      continue;
    }
    const bool agl = (f.lower && f.lower->reference == AirspaceLimit::Reference::Agl) ||
                     (f.upper && f.upper->reference == AirspaceLimit::Reference::Agl);
    if (agl && !envelopes) envelopes.emplace(spec);
    const auto [low, high] = agl ? envelopes->range(z.footprint_bounds()) : std::pair{0.0, 0.0};
    const auto datum_height = [&](const AirspaceLimit& l, double ground) {
      return l.reference == AirspaceLimit::Reference::Agl ? ground + l.value_m : l.value_m - datum;
    };
    if (f.lower) z.floor_m = datum_height(*f.lower, low);
    if (f.upper) z.ceiling_m = datum_height(*f.upper, high);
    if (!(z.floor_m < z.ceiling_m)) {
      notes.push_back("airspace " + where + " has no height left above the ground: skipped");
      continue;
    }
    if (f.holes_ignored > 0) {
      notes.push_back("airspace " + where + ": " + std::to_string(f.holes_ignored) +
                      " inner ring(s) ignored, the zone is treated as solid");
    }
    zones.push_back(std::move(z));
  }
  return zones;
}

MapSpec read_map(const Reader& r, const YAML::Node& n, const std::string& path, std::vector<std::string>& notes,
                 std::vector<std::filesystem::path>& files) {
  r.expect_map(
      n, path,
      {"bounds", "resolution_m", "horizontal_unit_m", "elevation", "base_terrain", "peaks", "threats", "buildings",
       "building_height_reference", "no_fly_zones", "airspace", "memory_budget_mb", "floor_build"});
  MapSpec spec;
  spec.bounds = read_bounds(r, r.required(n, path, "bounds"), join(path, "bounds"));
  spec.resolution_m = r.positive(n, path, "resolution_m");
  if (spec.resolution_m > std::min(spec.bounds.width_m(), spec.bounds.depth_m())) {
    r.fail(join(path, "resolution_m"), "is larger than the map itself (" + message_number(spec.bounds.width_m()) +
                                           " m x " + message_number(spec.bounds.depth_m()) + " m)");
  }
  const double nodes = HeightGrid::node_count(spec.bounds, spec.resolution_m);
  if (!(nodes <= r.limits().max_grid_nodes)) {
    r.fail(join(path, "resolution_m"),
           "the map grid would have " + message_number(nodes) + " nodes, more than the limit of " +
               message_number(r.limits().max_grid_nodes) + "; use a coarser resolution or a smaller area");
  }
  if (Reader::has(n, "memory_budget_mb")) {
    spec.memory_budget_bytes = r.positive(n, path, "memory_budget_mb") * 1048576.0;
    // A budget beyond the machine's memory bounds nothing: the map would be allocated and
    // then swapped or killed, not refused with a reason.
    const double physical = physical_memory_bytes();
    if (physical > 0.0 && spec.memory_budget_bytes > physical) {
      r.fail(join(path, "memory_budget_mb"), "is " + message_number(spec.memory_budget_bytes / 1048576.0) +
                                                 " MB, more than this machine's " +
                                                 message_number(std::floor(physical / 1048576.0)) + " MB of memory");
    }
  }
  spec.floor_build = read_floor_build(r, n, path);
  // Before the raster is read (whose ground is resampled whole); once more with the
  // threats when all is read.
  check_memory_budget(r, spec, path, Reader::has(n, "elevation"));
  spec.horizontal_unit_m = r.positive_or(n, path, "horizontal_unit_m", spec.horizontal_unit_m);
  if (Reader::has(n, "base_terrain")) {
    spec.base_terrain = read_base_terrain(r, n["base_terrain"], join(path, "base_terrain"));
  }
  if (Reader::has(n, "peaks")) {
    const std::string p = join(path, "peaks");
    for (const YAML::Node& item : r.list(n["peaks"], p, max_list_items)) {
      const std::size_t i = spec.peaks.size();
      spec.peaks.push_back(read_peak(r, item, indexed(p, i), i));
    }
  }
  if (Reader::has(n, "elevation")) read_elevation(r, n["elevation"], join(path, "elevation"), spec);
  if (Reader::has(n, "threats")) {
    const std::string p = join(path, "threats");
    for (const YAML::Node& item : r.list(n["threats"], p, max_list_items)) {
      const std::size_t i = spec.threats.size();
      spec.threats.push_back(read_threat(r, item, indexed(p, i), "threat " + std::to_string(i)));
    }
  }
  const HeightReference building_reference =
      read_height_reference(r, n, path, "building_height_reference", HeightReference::AboveDatum);
  if (Reader::has(n, "buildings")) {
    const std::string p = join(path, "buildings");
    const ScenarioGround ground(spec);
    std::vector<BuriedRoof> buried;
    for (const YAML::Node& item : r.list(n["buildings"], p, max_buildings)) {
      const std::size_t i = spec.buildings.size();
      spec.buildings.push_back(read_building(r, item, indexed(p, i), i, ground, building_reference, buried));
    }
    note_buried_roofs(buried, notes);
  }
  if (Reader::has(n, "no_fly_zones")) {
    const std::string p = join(path, "no_fly_zones");
    for (const YAML::Node& item : r.list(n["no_fly_zones"], p, max_list_items)) {
      const std::size_t i = spec.no_fly_zones.size();
      spec.no_fly_zones.push_back(read_no_fly_zone(r, item, indexed(p, i), "no-fly zone " + std::to_string(i)));
    }
  }
  if (Reader::has(n, "airspace")) {
    const std::string p = join(path, "airspace");
    const std::vector<YAML::Node> items = r.list(n["airspace"], p, max_list_items);
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (NoFlyZone& z : read_airspace_zones(r, items[i], indexed(p, i), spec, notes, files)) {
        if (spec.no_fly_zones.size() >= max_list_items * 10) r.fail(p, "too many airspace zones (limit 100000)");
        spec.no_fly_zones.push_back(std::move(z));
      }
    }
  }
  check_memory_budget(r, spec, path);
  return spec;
}

// ---------------------------------------------------------------------------------------
// Vehicle, cost, events, positions

Ceiling read_ceiling(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"reference", "value_m"});
  Ceiling c;
  const std::string ref = r.text(r.required(n, path, "reference"), join(path, "reference"));
  if (ref == "above_datum") {
    c.reference = Ceiling::Reference::AboveDatum;
  } else if (ref == "above_ground") {
    c.reference = Ceiling::Reference::AboveGround;
  } else {
    r.fail(join(path, "reference"), "must be above_datum or above_ground, got '" + ref + "'");
  }
  c.value_m = r.number(n, path, "value_m");
  if (c.reference == Ceiling::Reference::AboveGround) r.check_positive(c.value_m, join(path, "value_m"));
  return c;
}

VehicleLimits read_vehicle(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path,
               {"speed_mps", "min_leg_length_m", "max_range_m", "max_range_factor", "min_clearance_m", "max_turn_deg",
                "max_climb_deg", "ceiling", "sensor_range_m", "max_yaw_rate_deg_s", "max_pitch_rate_deg_s",
                "min_lateral_clearance_m", "tracking_tolerance_m", "planning_rate_fraction"});
  VehicleLimits v;
  v.speed_mps = r.positive_or(n, path, "speed_mps", v.speed_mps);
  v.min_leg_length_m = r.positive_or(n, path, "min_leg_length_m", v.min_leg_length_m);
  if (Reader::has(n, "max_range_m") && Reader::has(n, "max_range_factor")) {
    r.fail(join(path, "max_range_m"), "give either max_range_m or max_range_factor, not both");
  }
  if (Reader::has(n, "max_range_m")) v.max_range_m = r.positive(n, path, "max_range_m");
  v.max_range_factor = r.number_or(n, path, "max_range_factor", v.max_range_factor);
  if (!(v.max_range_factor >= 1.0)) {
    r.fail(join(path, "max_range_factor"),
           "must be at least 1 (no path is shorter than the straight line), got " + message_number(v.max_range_factor));
  }
  if (Reader::has(n, "min_clearance_m")) {
    v.min_clearance_m = r.check_non_negative(r.number(n["min_clearance_m"], join(path, "min_clearance_m")),
                                             join(path, "min_clearance_m"));
  }
  const auto bounded_length = [&](const char* field, double fallback, double max_m) {
    if (!Reader::has(n, field)) return fallback;
    const double value = r.check_non_negative(r.number(n[field], join(path, field)), join(path, field));
    if (value > max_m) {
      r.fail(join(path, field), "must be at most " + message_number(max_m) + " m, got " + message_number(value));
    }
    return value;
  };
  v.min_lateral_clearance_m = bounded_length("min_lateral_clearance_m", v.min_lateral_clearance_m, 1000.0);
  v.tracking_tolerance_m = bounded_length("tracking_tolerance_m", v.tracking_tolerance_m, 100.0);
  v.planning_rate_fraction = r.number_or(n, path, "planning_rate_fraction", v.planning_rate_fraction);
  if (!(v.planning_rate_fraction > 0.0 && v.planning_rate_fraction <= 1.0)) {
    r.fail(join(path, "planning_rate_fraction"), "must be in (0, 1], got " + message_number(v.planning_rate_fraction));
  }
  v.max_turn_rad = r.angle_deg(n, path, "max_turn_deg", v.max_turn_rad, 180.0);
  v.max_climb_rad = r.angle_deg(n, path, "max_climb_deg", v.max_climb_rad, 90.0);
  if (Reader::has(n, "ceiling")) v.ceiling = read_ceiling(r, n["ceiling"], join(path, "ceiling"));
  v.sensor_range_m = r.positive_or(n, path, "sensor_range_m", v.sensor_range_m);
  if (Reader::has(n, "max_yaw_rate_deg_s")) {
    v.max_yaw_rate_radps = r.positive(n, path, "max_yaw_rate_deg_s") * deg_to_rad;
  }
  if (Reader::has(n, "max_pitch_rate_deg_s")) {
    v.max_pitch_rate_radps = r.positive(n, path, "max_pitch_rate_deg_s") * deg_to_rad;
  }
  return v;
}

CostWeights read_cost(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"w_length", "w_exposure"});
  CostWeights w;
  // w_length > 0 keeps w1 x distance an informative admissible heuristic for A*.
  w.length = r.positive_or(n, path, "w_length", w.length);
  if (Reader::has(n, "w_exposure")) {
    w.exposure = r.check_non_negative(r.number(n["w_exposure"], join(path, "w_exposure")), join(path, "w_exposure"));
  }
  return w;
}

/// Local metres (x_m, y_m, z_m above the datum) or WGS84 (latitude_deg, longitude_deg,
/// altitude_m with altitude_reference amsl or agl).
struct PositionSpec {
  Vec3 point = Vec3::Zero();
  bool above_ground = false;  ///< point.z() is a height above the ground, still to add
};

PositionSpec read_position(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"x_m", "y_m", "z_m", "latitude_deg", "longitude_deg", "altitude_m", "altitude_reference"});
  PositionSpec out;
  const Vec2 xy = r.place(n, path);
  if (!Reader::has(n, "latitude_deg")) {
    if (Reader::has(n, "altitude_m") || Reader::has(n, "altitude_reference")) {
      r.fail(path, "altitude_m and altitude_reference go with latitude_deg, longitude_deg; use z_m with x_m, y_m");
    }
    out.point = {xy.x(), xy.y(), r.coordinate(n, path, "z_m")};
    return out;
  }
  if (Reader::has(n, "z_m")) r.fail(join(path, "z_m"), "a geographic position gives altitude_m, not z_m");
  const double altitude = r.check_height(r.number(n, path, "altitude_m"), join(path, "altitude_m"));
  const std::string reference = r.text_or(n, path, "altitude_reference", "amsl");
  if (reference == "amsl") {
    out.point = {xy.x(), xy.y(), altitude - r.frame()->origin().altitude_m};
  } else if (reference == "agl") {
    out.point = {xy.x(), xy.y(), altitude};
    out.above_ground = true;
  } else {
    r.fail(join(path, "altitude_reference"), "must be amsl or agl, got '" + reference + "'");
  }
  return out;
}

/// Resolves a height above ground against the scenario's own ground layer: the formula
/// (eqs. 8-9), exact; over a raster the planning ground, the resampling's, so that the
/// point is at least as high above the raster's samples around it as asked (with the
/// conservative resampling). Where that is not the raster's own surface at the point (by
/// half a metre or more), a note says how high above it the point is: a height above
/// ground asked for a start or goal is a request about the real ground, and the planning
/// ground is raised above it by up to the relief within a cell.
Vec3 resolve_position(const Reader& r, const YAML::Node& root, const PositionSpec& p, const std::string& field,
                      const MapSpec& map, std::vector<std::string>& notes) {
  if (!p.above_ground) return p.point;
  if (!map.elevation) {
    const AnalyticTerrain terrain(map.base_terrain, map.peaks, map.horizontal_unit_m);
    return {p.point.x(), p.point.y(), terrain.height_m(p.point.x(), p.point.y()) + p.point.z()};
  }
  const double ground = map.elevation->height_m(p.point.x(), p.point.y());
  const Vec3 out{p.point.x(), p.point.y(), ground + p.point.z()};
  const ElevationRequest request = read_elevation_request(r, root["map"]["elevation"], "map.elevation");
  const Vec2 where(p.point.x(), p.point.y());
  const double raw = raster_heights_at(request, *r.frame(), std::span<const Vec2>(&where, 1)).front();
  if (std::abs(ground - raw) >= 0.5) {  // false for NaN (a void there): nothing to say
    const char* how = request.resampling == ElevationResampling::Conservative
                          ? "the conservative resampling raises it to the highest raster sample within a grid cell"
                          : "the bilinear resampling blends the raster at the grid's nodes";
    notes.push_back(field + ": " + message_metres(p.point.z()) + " m above the planning ground (" +
                    message_metres(ground) + " m above the datum here; " + how + ") puts it " +
                    message_metres(out.z() - raw) + " m above the raster's own ground there (" + message_metres(raw) +
                    " m, its bilinear surface); give altitude_reference: amsl for an exact altitude");
  }
  return out;
}

GeoOrigin read_geo_origin(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.expect_map(n, path, {"latitude_deg", "longitude_deg", "altitude_m"});
  GeoOrigin o;
  o.latitude_deg = r.number(n, path, "latitude_deg");
  if (std::abs(o.latitude_deg) > 90.0) r.fail(join(path, "latitude_deg"), "must be in [-90, 90]");
  o.longitude_deg = r.number(n, path, "longitude_deg");
  if (std::abs(o.longitude_deg) > 180.0) { r.fail(join(path, "longitude_deg"), "must be in [-180, 180]"); }
  o.altitude_m = r.number_or(n, path, "altitude_m", 0.0);
  if (std::abs(o.altitude_m) > 1.0e5) r.fail(join(path, "altitude_m"), "must be within 100 km of sea level");
  return o;
}

PopUpEvent read_event_timing(const Reader& r, const YAML::Node& n, const std::string& path, std::size_t i) {
  PopUpEvent e;
  e.name = r.text_or(n, path, "name", "event " + std::to_string(i));
  e.appear_time_s = r.check_non_negative(r.number_or(n, path, "appear_time_s", 0.0), join(path, "appear_time_s"));
  const std::string detection = r.text_or(n, path, "detection", "sensor");
  if (detection == "sensor") {
    e.detection = PopUpEvent::Detection::Sensor;
  } else if (detection == "broadcast") {
    e.detection = PopUpEvent::Detection::Broadcast;
  } else {
    r.fail(join(path, "detection"), "must be sensor or broadcast, got '" + detection + "'");
  }
  return e;
}

PopUpEvent read_event(const Reader& r, const YAML::Node& n, const std::string& path, std::size_t i,
                      const MapBounds& bounds) {
  PopUpEvent e = read_event_timing(r, n, path, i);
  const bool threat = Reader::has(n, "threat");
  const bool zone = Reader::has(n, "no_fly_zone");
  if (threat == zone) r.fail(path, "give exactly one of threat or no_fly_zone");
  if (threat) {
    e.threat = read_threat(r, n["threat"], join(path, "threat"), e.name);
  } else {
    e.no_fly_zone = read_no_fly_zone(r, n["no_fly_zone"], join(path, "no_fly_zone"), e.name);
  }
  const Vec2 anchor = e.anchor();
  if (threat && !bounds.contains(anchor.x(), anchor.y())) {
    r.fail(join(path, "threat"), "its centre (" + message_number(anchor.x()) + ", " + message_number(anchor.y()) +
                                     ") is outside the map bounds");
  }
  // A zone may cross the map's edge (airspace does), as long as some of it is on the map.
  if (!threat) {
    double x0 = anchor.x(), x1 = anchor.x(), y0 = anchor.y(), y1 = anchor.y();
    const NoFlyZone& z = *e.no_fly_zone;
    if (z.shape == NoFlyZone::Shape::Circle) { x0 -= z.radius_m, x1 += z.radius_m, y0 -= z.radius_m, y1 += z.radius_m; }
    for (const Vec2& v : z.polygon) {
      x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x()), y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
    }
    if (x1 < bounds.x_min_m || x0 > bounds.x_max_m || y1 < bounds.y_min_m || y0 > bounds.y_max_m) {
      r.fail(join(path, "no_fly_zone"), "lies wholly outside the map bounds (its centre (" +
                                            message_number(anchor.x()) + ", " + message_number(anchor.y()) + "))");
    }
  }
  return e;
}

// ---------------------------------------------------------------------------------------
// Consistency of start and goal with the built map, judged by the validator's own rules.

// Builds the planning map once, to check the start and goal on it; the scenario keeps it
// for the command (planning_map.hpp).
void check_consistency(const Reader& r, Scenario& s) {
  std::shared_ptr<const EquivalentDigitalMap> map;
  try {
    map = std::make_shared<const EquivalentDigitalMap>(s.map, s.vehicle.certified_lateral_margin_m());
  } catch (const std::bad_alloc&) {
    r.fail("map", "not enough memory to build the map grid");
  } catch (const std::invalid_argument& e) { r.fail("map", e.what()); }
  const TrajectoryValidator validator(*map, s.vehicle);
  if (const std::string why = explain_point_infeasible(validator, s.start); !why.empty()) r.fail("start", why);
  if (const std::string why = explain_point_infeasible(validator, s.goal); !why.empty()) r.fail("goal", why);
  const double distance = (s.goal - s.start).norm();
  if (!(distance > 0.0)) r.fail("goal", "coincides with the start");
  if (s.vehicle.max_range_m && *s.vehicle.max_range_m < distance) {
    r.fail("vehicle.max_range_m",
           "is shorter than the straight-line distance from start to goal (" + message_number(distance) + " m)");
  }
  s.checked_map = std::move(map);
}

/// Everything but the consistency check, which needs the map and not the YAML tree.
Scenario read_scenario(Reader& r, const YAML::Node& root, const std::string& source,
                       const std::filesystem::path& base_dir) {
  if (!root.IsDefined() || root.IsNull()) r.fail("", "the scenario is empty");
  r.expect_map(root, "",
               {"format_version", "name", "description", "seed", "geo_origin", "file_base_dir", "map", "vehicle",
                "cost", "start", "goal", "events"});
  if (Reader::has(root, "format_version")) {
    const std::uint64_t version = r.unsigned_integer(root["format_version"], "format_version");
    if (version != supported_format_version) {
      r.fail("format_version", "unsupported version " + std::to_string(version) + " (this program reads version " +
                                   std::to_string(supported_format_version) + ")");
    }
  }
  Scenario s;
  s.source = source;
  s.name = r.text_or(root, "", "name", "");
  s.description = r.text_or(root, "", "description", "");
  // Control characters (a NUL, a bell) cannot be written back into a scenario file as read.
  for (const auto& [field, text] : {std::pair{"name", &s.name}, std::pair{"description", &s.description}}) {
    for (const char c : *text) {
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
        r.fail(field, "must not hold control characters");
      }
    }
  }
  if (Reader::has(root, "seed")) s.seed = r.unsigned_integer(root["seed"], "seed");
  if (Reader::has(root, "geo_origin")) {
    s.origin = read_geo_origin(r, root["geo_origin"], "geo_origin");
    r.set_origin(*s.origin);
  }
  s.file_base_dir = base_dir;
  if (Reader::has(root, "file_base_dir")) {
    s.file_base_dir = r.text(root["file_base_dir"], "file_base_dir");
    if (!s.file_base_dir.is_absolute()) s.file_base_dir = base_dir / s.file_base_dir;
    r.set_base_dir(s.file_base_dir);
  }
  s.map = read_map(r, r.required(root, "", "map"), "map", s.notes, s.external_files);
  if (s.map.elevation) s.external_files.push_back(s.map.elevation_file);
  if (Reader::has(root, "vehicle")) s.vehicle = read_vehicle(r, root["vehicle"], "vehicle");
  if (Reader::has(root, "cost")) s.cost = read_cost(r, root["cost"], "cost");
  s.start =
      resolve_position(r, root, read_position(r, r.required(root, "", "start"), "start"), "start", s.map, s.notes);
  s.goal = resolve_position(r, root, read_position(r, r.required(root, "", "goal"), "goal"), "goal", s.map, s.notes);
  if (Reader::has(root, "events")) {
    for (const YAML::Node& item : r.list(root["events"], "events", max_list_items)) {
      const std::string path = indexed("events", s.events.size());
      if (!Reader::has(item, "airspace_file")) {
        s.events.push_back(read_event(r, item, path, s.events.size(), s.map.bounds));
        continue;
      }
      // A zone file published in flight: one event per zone, all at the same moment.
      r.expect_map(item, path, {"name", "appear_time_s", "detection", "airspace_file"});
      PopUpEvent timing = read_event_timing(r, item, path, s.events.size());
      // A zone file is published, not sensed: broadcast unless the event says otherwise.
      if (!Reader::has(item, "detection")) timing.detection = PopUpEvent::Detection::Broadcast;
      YAML::Node file_item;
      file_item["file"] = item["airspace_file"];
      for (NoFlyZone& z : read_airspace_zones(r, file_item, path, s.map, s.notes, s.external_files)) {
        PopUpEvent e = timing;
        e.name = timing.name + ": " + z.name;
        e.no_fly_zone = std::move(z);
        if (s.events.size() >= max_list_items) r.fail("events", "too many events (limit 10000)");
        s.events.push_back(std::move(e));
      }
    }
  }
  return s;
}

/// Counts the values of a YAML document as the parser streams them, and stops the parse
/// past the limit. An alias adds none: yaml-cpp's tree shares the anchored node.
class ValueCounter final : public YAML::EventHandler {
 public:
  struct TooMany {};
  explicit ValueCounter(std::size_t limit) : limit_(limit) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { add(); }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override { add(); }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    add();
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { add(); }
  void OnMapEnd() override {}

 private:
  void add() {
    if (++count_ > limit_) throw TooMany{};
  }
  std::size_t limit_;
  std::size_t count_ = 0;
};

}  // namespace

Scenario load_scenario_text(std::string_view yaml_text, const std::string& source_name,
                            const std::filesystem::path& base_dir, const ScenarioLimits& limits) {
  if (const std::size_t bad = io_detail::first_invalid_utf8(yaml_text); bad != std::string_view::npos) {
    throw InputError(source_name, "", "the file is not valid UTF-8 (byte " + std::to_string(bad) + ")");
  }
  // yaml-cpp's tree is the loader's largest cost by far (about 0.5 KB a value, 12 KB for
  // a building with a 6-vertex footprint): the values are counted first, in a streaming
  // pass that holds nothing, and a document with more is refused before the tree is built.
  const std::size_t value_limit = limits.max_yaml_values;
  std::optional<Scenario> scenario;
  std::optional<Reader> reader;
  try {
    {
      std::istringstream in{std::string(yaml_text)};
      YAML::Parser parser(in);
      ValueCounter counter(value_limit);
      parser.HandleNextDocument(counter);
    }
    // One copy of the text, moved into the stream (YAML::Load(std::string) makes two).
    std::istringstream in{std::string(yaml_text)};
    const YAML::Node root = YAML::Load(in);
    try {
      reader.emplace(source_name, base_dir, limits);
      scenario = read_scenario(*reader, root, source_name, base_dir);
    } catch (const YAML::Exception& e) {
      // Defensive: the reader checks node types first, so this means a yaml-cpp surprise.
      throw InputError(source_name, "", std::string("malformed YAML structure: ") + e.what());
    }
  } catch (const ValueCounter::TooMany&) {
    throw InputError(source_name, "",
                     "the YAML document has more than " + std::to_string(value_limit) +
                         " values (mappings, lists and scalars), the limit that bounds the loader's memory "
                         "(docs/performance.md, \"Memory per building and per zone\")");
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null()) {
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
    }
    throw InputError(source_name, "", "YAML syntax error" + where + ": " + e.msg);
  }
  // The tree is gone (root went out of scope): the planning map is built without it.
  check_consistency(*reader, *scenario);
  return std::move(*scenario);
}

Scenario load_scenario_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(source, "", "cannot open scenario file (missing or not a regular file)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(source, "", "cannot read scenario file: " + ec.message());
  if (size > max_file_bytes) {
    throw InputError(source, "",
                     "scenario file is " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(max_file_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source, "", "cannot open scenario file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(source, "", "error while reading scenario file");
  Scenario s = load_scenario_text(text, source, std::filesystem::absolute(path, ec).parent_path());
  if (s.name.empty()) s.name = path.stem().string();
  return s;
}

Scenario builtin_paper_mountain() {
  return load_scenario_text(builtin_paper_mountain_yaml(), "<built-in paper-mountain>");
}

std::vector<std::string> builtin_scenario_names() { return {"paper-mountain", "paper-urban"}; }

std::string_view builtin_scenario_yaml(std::string_view name) {
  if (name == "paper-mountain") return builtin_paper_mountain_yaml();
  if (name == "paper-urban") return builtin_paper_urban_yaml();
  std::string valid;
  for (const auto& n : builtin_scenario_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "scene", "no built-in scene '" + std::string(name) + "' (valid: " + valid + ")");
}

Scenario builtin_scenario(std::string_view name) {
  return load_scenario_text(builtin_scenario_yaml(name), "<built-in " + std::string(name) + ">");
}

std::string relocatable_scenario_text(std::string_view text, const Scenario& scenario) {
  std::string out(text);
  if (scenario.external_files.empty()) return out;
  try {
    if (YAML::Load(out)["file_base_dir"]) return out;
  } catch (const YAML::Exception&) {
    return out;  // it was loaded from this text, so this does not happen
  }
  std::string dir = std::filesystem::absolute(scenario.file_base_dir).lexically_normal().string();
  std::string quoted;
  for (char c : dir) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  if (!out.empty() && out.back() != '\n') out += '\n';
  out += "# Added by uavplan when copying the scenario: its relative file names start here.\n";
  out += "file_base_dir: '" + quoted + "'\n";
  return out;
}

}  // namespace uavplan
