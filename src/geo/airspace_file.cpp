#include "uavplan/geo/airspace_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "uavplan/core/message_number.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/map/polygon.hpp"
#include "gdal_library.hpp"
#include "uavplan/core/utf8_validation.hpp"

namespace uavplan {

namespace {

using nlohmann::json;
using LonLat = std::array<double, 2>;

// Caps that keep a hostile or mistyped file from exhausting memory or time; national
// airspace files hold a few thousand zones of a few hundred vertices each.
constexpr std::size_t max_features = 100'000;
// The self-intersection test is quadratic in the worst case.
constexpr std::size_t max_ring_vertices = 10'000;
constexpr std::uintmax_t max_file_bytes = 64u << 20;
// Far above any airspace: 100 km is where space begins.
constexpr double max_abs_limit_m = 1.0e5;
constexpr double metres_per_foot = 0.3048;

std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string upper_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// Text quoted in a message, cut at a UTF-8 character boundary when it is long.
std::string shortened(std::string text) {
  constexpr std::size_t max_quoted = 40;
  if (text.size() <= max_quoted) return text;
  std::size_t cut = max_quoted - 3;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

/// Where errors of one feature are reported: the file, and the feature's name in every
/// reason so that a user can find it without counting features.
struct FeatureSite {
  const std::string& source;
  std::string name;

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(source, field, "feature '" + name + "': " + reason);
  }
};

// ---------------------------------------------------------------------------------------
// Ring checks shared by both formats, in lon/lat degrees

void check_position(double lon, double lat, const FeatureSite& site, const std::string& field) {
  if (!std::isfinite(lon) || !std::isfinite(lat)) site.fail(field, "coordinates must be finite numbers");
  if (lon < -180.0 || lon > 180.0) { site.fail(field, "longitude " + message_number(lon) + " is outside [-180, 180]"); }
  if (lat < -90.0 || lat > 90.0) { site.fail(field, "latitude " + message_number(lat) + " is outside [-90, 90]"); }
}

void check_vertex_count(std::size_t positions, const FeatureSite& site, const std::string& field) {
  // One more than the cap: a closed ring repeats its first vertex.
  if (positions > max_ring_vertices + 1) {
    site.fail(field, "ring has " + std::to_string(positions) + " positions, more than the limit of " +
                         std::to_string(max_ring_vertices) + " vertices");
  }
}

std::string describe_edge(const std::vector<LonLat>& ring, std::size_t i) {
  const LonLat& a = ring[i];
  const LonLat& b = ring[(i + 1) % ring.size()];
  return "(lat " + message_number(a[1]) + ", lon " + message_number(a[0]) + ")-(lat " + message_number(b[1]) +
         ", lon " + message_number(b[0]) + ")";
}

void drop_repeated_vertices(std::vector<LonLat>& ring) {
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
}

/// Checks an outer ring that no longer repeats its first vertex and returns it as
/// [lat, lon].
std::vector<std::array<double, 2>> finish_outer_ring(std::vector<LonLat> ring, const FeatureSite& site,
                                                     const std::string& field) {
  drop_repeated_vertices(ring);
  if (ring.size() < 3) {
    site.fail(field, "the outer ring has " + std::to_string(ring.size()) + " distinct vertices, fewer than 3");
  }
  // The geometry is map/polygon's, the one rule for every source of zones and footprints,
  // applied here in degrees: x is the longitude, y the latitude.
  std::vector<Vec2> degrees;
  degrees.reserve(ring.size());
  for (const LonLat& p : ring) degrees.emplace_back(p[0], p[1]);
  if (ring_is_collinear(degrees)) site.fail(field, "the outer ring has zero area (its vertices are collinear)");
  if (const auto crossing = first_self_crossing(degrees)) {
    site.fail(field, "the outer ring crosses itself: edge " + describe_edge(ring, crossing->first_edge) +
                         " meets edge " + describe_edge(ring, crossing->second_edge) + " at (lat " +
                         message_number(crossing->point.y()) + ", lon " + message_number(crossing->point.x()) + ")");
  }
  std::vector<std::array<double, 2>> lat_lon;
  lat_lon.reserve(ring.size());
  for (const LonLat& p : ring) lat_lon.push_back({p[1], p[0]});
  return lat_lon;
}

void check_feature_count(std::size_t count, const std::string& source, const std::string& field) {
  if (count > max_features) {
    throw InputError(source, field, "more than the limit of " + std::to_string(max_features) + " features");
  }
}

// ---------------------------------------------------------------------------------------
// GeoJSON (RFC 7946)

struct VerticalLimits {
  std::optional<AirspaceLimit> lower;
  std::optional<AirspaceLimit> upper;
};

/// The property names of one limit in the two supported forms.
struct LimitKeys {
  const char* simple_value;      // metres
  const char* simple_reference;  // AMSL | AGL
  const char* ed269_value;       // in uomDimensions
  const char* ed269_reference;   // AMSL | AGL | SFC/GND (lower only) | WGS84 (refused)
  bool is_lower;
};

constexpr LimitKeys lower_keys{"floor_m", "floor_reference", "lowerLimit", "lowerVerticalReference", true};
constexpr LimitKeys upper_keys{"ceiling_m", "ceiling_reference", "upperLimit", "upperVerticalReference", false};

/// A value quoted in a message, cut short: a misplaced array could be megabytes long.
std::string shown(const json& value) { return shortened(value.dump()); }

bool present(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && !it->is_null();
}

class GeoJsonReader {
 public:
  explicit GeoJsonReader(const std::string& source) : source_(source) {}

  std::vector<AirspaceFeature> read(std::string_view text) {
    json root;
    try {
      root = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
      throw InputError(source_, "", std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object()) throw InputError(source_, "", "a GeoJSON file must hold a JSON object");
    const std::string type = type_of(root, "");
    if (type == "FeatureCollection") {
      collection(root);
    } else if (type == "Feature") {
      feature(root, "", 0);
    } else {
      geometry(root, "", FeatureSite{source_, "feature 0"}, "", VerticalLimits{});
    }
    return std::move(out_);
  }

 private:
  std::string type_of(const json& object, const std::string& path) const {
    const auto it = object.find("type");
    if (it == object.end() || !it->is_string()) {
      throw InputError(source_, join(path, "type"), "missing or not a text value");
    }
    return it->get<std::string>();
  }

  void collection(const json& root) {
    const auto it = root.find("features");
    if (it == root.end() || !it->is_array()) {
      throw InputError(source_, "features", "a FeatureCollection needs an array 'features'");
    }
    check_feature_count(it->size(), source_, "features");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string path = indexed("features", i);
      if (!(*it)[i].is_object() || type_of((*it)[i], path) != "Feature") {
        throw InputError(source_, path, "must be a GeoJSON Feature object");
      }
      feature((*it)[i], path, i);
    }
  }

  void feature(const json& f, const std::string& path, std::size_t index) {
    static const json no_properties = json::object();
    const auto props_it = f.find("properties");
    const bool has_props = props_it != f.end() && !props_it->is_null();
    if (has_props && !props_it->is_object()) {
      throw InputError(source_, join(path, "properties"), "must be an object or null");
    }
    const json& props = has_props ? *props_it : no_properties;
    const FeatureSite site{source_, feature_name(f, props, index)};
    const VerticalLimits limits = vertical_limits(props, join(path, "properties"), site);
    const auto geometry_it = f.find("geometry");
    if (geometry_it == f.end()) site.fail(join(path, "geometry"), "missing (write null for no geometry)");
    // RFC 7946 §3.2: an unlocated feature has a null geometry; it restricts nothing.
    if (geometry_it->is_null()) return;
    geometry(*geometry_it, join(path, "geometry"), site, path, limits);
  }

  static std::string feature_name(const json& f, const json& props, std::size_t index) {
    for (const char* key : {"name", "id", "identifier", "title"}) {
      const auto it = props.find(key);
      if (it == props.end()) continue;
      if (it->is_string() && !it->get<std::string>().empty()) return it->get<std::string>();
      if (it->is_number_integer() && std::string_view(key) != "name") return it->dump();
    }
    // RFC 7946 §3.2: the feature's own identifier, outside the properties.
    const auto id = f.find("id");
    if (id != f.end() && id->is_string() && !id->get<std::string>().empty()) return id->get<std::string>();
    if (id != f.end() && id->is_number()) return id->dump();
    return "feature " + std::to_string(index);
  }

  void geometry(const json& g, const std::string& path, const FeatureSite& site, const std::string& feature_field,
                const VerticalLimits& limits) {
    if (!g.is_object()) site.fail(path, "a geometry must be an object or null");
    const std::string type = type_of(g, path);
    if (type == "Point" || type == "MultiPoint" || type == "LineString" || type == "MultiLineString") {
      return;  // not an area: nothing can be inside it
    }
    if (type == "GeometryCollection") {
      site.fail(join(path, "type"), "GeometryCollection is not supported: give each polygon its own Feature");
    }
    if (type != "Polygon" && type != "MultiPolygon") {
      site.fail(join(path, "type"), "unknown geometry type '" + shortened(type) + "'");
    }
    const std::string coords_path = join(path, "coordinates");
    const auto coords = g.find("coordinates");
    if (coords == g.end() || !coords->is_array()) site.fail(coords_path, "must be an array");
    if (type == "Polygon") {
      add(polygon(*coords, coords_path, site), site.name, feature_field, limits);
      return;
    }
    multi_polygon(*coords, coords_path, site, limits);
  }

  void multi_polygon(const json& parts, const std::string& path, const FeatureSite& site,
                     const VerticalLimits& limits) {
    if (parts.empty()) site.fail(path, "a MultiPolygon needs at least one polygon");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::string part_path = indexed(path, k);
      const FeatureSite part_site{source_, site.name + " (part " + std::to_string(k + 1) + ")"};
      if (!parts[k].is_array()) part_site.fail(part_path, "must be an array of rings");
      add(polygon(parts[k], part_path, part_site), part_site.name, part_path, limits);
    }
  }

  void add(AirspaceFeature f, std::string name, std::string field, const VerticalLimits& limits) {
    check_feature_count(out_.size() + 1, source_, field);
    f.name = std::move(name);
    f.field = std::move(field);
    f.lower = limits.lower;
    f.upper = limits.upper;
    out_.push_back(std::move(f));
  }

  /// rings: the polygon's coordinates array; the outer ring and the holes.
  AirspaceFeature polygon(const json& rings, const std::string& path, const FeatureSite& site) const {
    if (rings.empty()) site.fail(path, "a polygon needs an outer ring");
    AirspaceFeature f;
    // Holes are read to refuse broken ones, then dropped: the zone is treated as solid.
    for (std::size_t r = 1; r < rings.size(); ++r) ring(rings[r], indexed(path, r), site);
    f.holes_ignored = rings.size() - 1;
    std::vector<LonLat> outer = ring(rings[0], indexed(path, 0), site);
    outer.pop_back();  // the closing repeat of the first position
    f.ring_lat_lon_deg = finish_outer_ring(std::move(outer), site, indexed(path, 0));
    return f;
  }

  /// A closed linear ring (RFC 7946 §3.1.6), returned as read.
  std::vector<LonLat> ring(const json& positions, const std::string& path, const FeatureSite& site) const {
    if (!positions.is_array()) site.fail(path, "a ring must be an array of positions");
    check_vertex_count(positions.size(), site, path);
    if (positions.size() < 4) {
      site.fail(path,
                "a ring needs at least 4 positions (3 vertices and the closing repeat of the "
                "first), got " +
                    std::to_string(positions.size()));
    }
    std::vector<LonLat> out;
    out.reserve(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) out.push_back(position(positions[i], indexed(path, i), site));
    if (out.front() != out.back()) {
      site.fail(path, "the ring is not closed: its last position must repeat the first (RFC 7946 §3.1.6)");
    }
    return out;
  }

  static LonLat position(const json& p, const std::string& path, const FeatureSite& site) {
    if (!p.is_array() || p.size() < 2) site.fail(path, "a position must be an array [lon, lat] or [lon, lat, alt]");
    for (std::size_t c = 0; c < p.size(); ++c) {
      if (!p[c].is_number()) site.fail(indexed(path, c), "coordinates must be numbers, got " + shown(p[c]));
    }
    const double lon = p[0].get<double>(), lat = p[1].get<double>();
    check_position(lon, lat, site, path);
    return {lon, lat};
  }

  // --- vertical limits --------------------------------------------------------------

  VerticalLimits vertical_limits(const json& props, const std::string& path, const FeatureSite& site) const {
    VerticalLimits v{limit(props, path, site, lower_keys), limit(props, path, site, upper_keys)};
    if (v.lower && v.upper && v.lower->reference == v.upper->reference && !(v.lower->value_m < v.upper->value_m)) {
      site.fail(path, "the lower limit " + message_number(v.lower->value_m) + " m is not below the upper limit " +
                          message_number(v.upper->value_m) + " m");
    }
    return v;
  }

  std::optional<AirspaceLimit> limit(const json& props, const std::string& path, const FeatureSite& site,
                                     const LimitKeys& keys) const {
    const bool simple = present(props, keys.simple_value);
    const bool ed269 = present(props, keys.ed269_value);
    if (simple && ed269) {
      site.fail(join(path, keys.simple_value),
                std::string("given together with ") + keys.ed269_value + ": use one form");
    }
    if (simple) {
      const double v = number(props, path, keys.simple_value, site);
      return checked(v, reference(props, path, keys.simple_reference, site, false), path, keys.simple_value, site);
    }
    if (!ed269) return std::nullopt;
    const std::string ref = reference_text(props, path, keys.ed269_reference, site);
    if (ref == "SFC" || ref == "GND") return ground(props, path, site, keys);
    const double v = number(props, path, keys.ed269_value, site) * ed269_unit(props, path, site);
    return checked(v, reference(props, path, keys.ed269_reference, site, true), path, keys.ed269_value, site);
  }

  std::optional<AirspaceLimit> ground(const json& props, const std::string& path, const FeatureSite& site,
                                      const LimitKeys& keys) const {
    if (!keys.is_lower) site.fail(join(path, keys.ed269_reference), "the surface can only be a lower limit");
    if (present(props, keys.ed269_value) && number(props, path, keys.ed269_value, site) != 0.0) {
      site.fail(join(path, keys.ed269_value), "must be 0 (or absent) when the reference is the surface");
    }
    return std::nullopt;  // from the ground
  }

  std::optional<AirspaceLimit> checked(double value_m, AirspaceLimit::Reference ref, const std::string& path,
                                       const char* key, const FeatureSite& site) const {
    if (std::abs(value_m) > max_abs_limit_m) {
      site.fail(join(path, key), "magnitude " + message_number(value_m) + " m is beyond the limit of " +
                                     message_number(max_abs_limit_m) + " m");
    }
    if (ref == AirspaceLimit::Reference::Agl && value_m < 0.0) {
      site.fail(join(path, key), "a height above ground must not be negative, got " + message_number(value_m));
    }
    return AirspaceLimit{value_m, ref};
  }

  double number(const json& props, const std::string& path, const char* key, const FeatureSite& site) const {
    const json& v = props.at(key);
    if (!v.is_number()) site.fail(join(path, key), "must be a number, got " + shown(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) site.fail(join(path, key), "must be a finite number");
    return d;
  }

  double ed269_unit(const json& props, const std::string& path, const FeatureSite& site) const {
    if (!present(props, "uomDimensions")) return 1.0;
    const json& u = props.at("uomDimensions");
    const std::string unit = u.is_string() ? upper_case(u.get<std::string>()) : "";
    if (unit == "M") return 1.0;
    if (unit == "FT") return metres_per_foot;
    site.fail(join(path, "uomDimensions"), "must be \"M\" or \"FT\", got " + shown(u));
  }

  std::string reference_text(const json& props, const std::string& path, const char* key,
                             const FeatureSite& site) const {
    if (!present(props, key)) return "AMSL";
    const json& r = props.at(key);
    if (!r.is_string()) site.fail(join(path, key), "must be a text value, got " + shown(r));
    return upper_case(r.get<std::string>());
  }

  AirspaceLimit::Reference reference(const json& props, const std::string& path, const char* key,
                                     const FeatureSite& site, bool ed269) const {
    const std::string ref = reference_text(props, path, key, site);
    if (ref == "AMSL") return AirspaceLimit::Reference::Amsl;
    if (ref == "AGL") return AirspaceLimit::Reference::Agl;
    if (ed269 && ref == "WGS84") {
      site.fail(join(path, key),
                "WGS84 ellipsoid heights are not supported: they differ from AMSL by the "
                "geoid undulation (up to about 100 m); convert the limit to AMSL");
    }
    site.fail(join(path, key), "must be \"AMSL\" or \"AGL\"" +
                                   std::string(ed269 ? " (or \"SFC\" for a lower limit)" : "") + ", got '" +
                                   shortened(ref) + "'");
  }

  const std::string& source_;
  std::vector<AirspaceFeature> out_;
};

// ---------------------------------------------------------------------------------------
// KML (OGC 12-007r2), read with GDAL's minixml (loaded on first use: gdal_library.hpp)

/// The element's name without a namespace prefix: kml:Placemark is a Placemark.
std::string_view local_name(const CPLXMLNode* n) {
  const std::string_view name = n->pszValue;
  const auto colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

bool is_element(const CPLXMLNode* n, std::string_view name) { return n->eType == CXT_Element && local_name(n) == name; }

std::vector<const CPLXMLNode*> children(const CPLXMLNode* n, std::string_view name) {
  std::vector<const CPLXMLNode*> out;
  for (const CPLXMLNode* c = n->psChild; c; c = c->psNext) {
    if (is_element(c, name)) out.push_back(c);
  }
  return out;
}

std::string text_of(const CPLXMLNode* n) {
  std::string s;
  for (const CPLXMLNode* c = n->psChild; c; c = c->psNext) {
    if (c->eType == CXT_Text) s += c->pszValue;
  }
  return s;
}

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1));
}

bool parse_double(std::string_view s, double& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

class KmlReader {
 public:
  explicit KmlReader(const std::string& source) : source_(source) {}

  std::vector<AirspaceFeature> read(std::string_view text) {
    const io_detail::GdalApi& gdal = io_detail::gdal_api(source_, "");
    const std::unique_ptr<CPLXMLNode, decltype(gdal.CPLDestroyXMLNode)> tree(parse(gdal, std::string(text)),
                                                                             gdal.CPLDestroyXMLNode);
    const CPLXMLNode* kml = nullptr;
    for (const CPLXMLNode* n = tree.get(); n; n = n->psNext) {
      if (is_element(n, "kml")) kml = n;
    }
    if (!kml) throw InputError(source_, "", "not a KML document: no <kml> root element");
    walk(kml);
    return std::move(out_);
  }

 private:
  CPLXMLNode* parse(const io_detail::GdalApi& gdal, const std::string& text) const {
    gdal.CPLPushErrorHandler(gdal.CPLQuietErrorHandler);
    gdal.CPLErrorReset();
    CPLXMLNode* tree = gdal.CPLParseXMLString(text.c_str());
    const std::string message = gdal.CPLGetLastErrorType() == CE_None ? "" : gdal.CPLGetLastErrorMsg();
    gdal.CPLPopErrorHandler();
    if (!tree || !message.empty()) {
      gdal.CPLDestroyXMLNode(tree);
      throw InputError(source_, "", "not valid XML: " + (message.empty() ? std::string("empty document") : message));
    }
    return tree;
  }

  // Recursion depth is bounded: minixml refuses documents nested deeper than 10,000.
  void walk(const CPLXMLNode* n) {
    for (const CPLXMLNode* c = n->psChild; c; c = c->psNext) {
      if (c->eType != CXT_Element) continue;
      // Every Placemark counts, not only those under Document and Folder: dropping a zone
      // would be the unsafe mistake.
      if (local_name(c) == "Placemark") {
        placemark(c);
      } else {
        walk(c);
      }
    }
  }

  void placemark(const CPLXMLNode* p) {
    const std::size_t index = placemarks_++;
    check_feature_count(placemarks_, source_, "Placemark");
    const std::string path = indexed("Placemark", index);
    const auto names = children(p, "name");
    std::string name = names.empty() ? "" : trimmed(text_of(names.front()));
    if (name.empty()) name = "feature " + std::to_string(index);
    std::vector<const CPLXMLNode*> polygons;
    collect_polygons(p, polygons);
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      const bool multi = polygons.size() > 1;
      const FeatureSite site{source_, multi ? name + " (part " + std::to_string(k + 1) + ")" : name};
      const std::string field = multi ? indexed(path + ".MultiGeometry.Polygon", k) : path;
      add(polygon(polygons[k], multi ? field : path + ".Polygon", site), site.name, field);
    }
  }

  /// Polygons directly in the Placemark or in (nested) MultiGeometry; other geometries
  /// (points, lines, models) enclose nothing.
  static void collect_polygons(const CPLXMLNode* n, std::vector<const CPLXMLNode*>& out) {
    for (const CPLXMLNode* c = n->psChild; c; c = c->psNext) {
      if (is_element(c, "Polygon")) out.push_back(c);
      if (is_element(c, "MultiGeometry")) collect_polygons(c, out);
    }
  }

  void add(AirspaceFeature f, std::string name, std::string field) {
    check_feature_count(out_.size() + 1, source_, field);
    f.name = std::move(name);
    f.field = std::move(field);
    out_.push_back(std::move(f));  // KML has no vertical limits: ground to unbounded
  }

  AirspaceFeature polygon(const CPLXMLNode* poly, const std::string& path, const FeatureSite& site) const {
    const auto outer = children(poly, "outerBoundaryIs");
    if (outer.size() != 1) {
      site.fail(join(path, "outerBoundaryIs"), "a Polygon needs exactly one, got " + std::to_string(outer.size()));
    }
    AirspaceFeature f;
    const auto inner = children(poly, "innerBoundaryIs");
    for (std::size_t r = 0; r < inner.size(); ++r) boundary(inner[r], indexed(join(path, "innerBoundaryIs"), r), site);
    f.holes_ignored = inner.size();
    const std::string outer_path = join(path, "outerBoundaryIs.LinearRing.coordinates");
    f.ring_lat_lon_deg =
        finish_outer_ring(boundary(outer.front(), join(path, "outerBoundaryIs"), site), site, outer_path);
    return f;
  }

  /// The ring of an outerBoundaryIs or innerBoundaryIs; open rings are accepted, as
  /// Google Earth and QGroundControl do.
  std::vector<LonLat> boundary(const CPLXMLNode* b, const std::string& path, const FeatureSite& site) const {
    const auto rings = children(b, "LinearRing");
    if (rings.size() != 1) site.fail(join(path, "LinearRing"), "expected exactly one LinearRing");
    const auto coords = children(rings.front(), "coordinates");
    const std::string coords_path = join(path, "LinearRing.coordinates");
    if (coords.size() != 1) site.fail(coords_path, "expected exactly one coordinates element");
    return tuples(text_of(coords.front()), coords_path, site);
  }

  static std::vector<LonLat> tuples(const std::string& text, const std::string& path, const FeatureSite& site) {
    std::vector<LonLat> out;
    std::istringstream in(text);
    for (std::string tuple; in >> tuple;) {
      check_vertex_count(out.size() + 1, site, path);
      out.push_back(lon_lat(tuple, out.size(), path, site));
    }
    return out;
  }

  static LonLat lon_lat(const std::string& tuple, std::size_t index, const std::string& path, const FeatureSite& site) {
    std::array<double, 3> v{};
    std::size_t count = 0;
    std::string_view rest = tuple;
    bool ok = true;
    while (ok) {
      const auto comma = rest.find(',');
      ok = count < v.size() && parse_double(rest.substr(0, comma), v[count++]);
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (!ok || count < 2) {
      site.fail(path, "tuple " + std::to_string(index) + " '" + shortened(tuple) + "' is not lon,lat[,alt]");
    }
    check_position(v[0], v[1], site, path);
    return {v[0], v[1]};
  }

  const std::string& source_;
  std::size_t placemarks_ = 0;
  std::vector<AirspaceFeature> out_;
};

}  // namespace

AirspaceFormat airspace_format_of(const std::filesystem::path& file) {
  const std::string ext = upper_case(file.extension().string());
  if (ext == ".GEOJSON" || ext == ".JSON") return AirspaceFormat::GeoJson;
  if (ext == ".KML") return AirspaceFormat::Kml;
  const std::string hint = ext == ".KMZ" ? " (a .kmz is zipped: unzip it and read its doc.kml)" : "";
  throw InputError(
      file.string(), "",
      "unknown airspace file extension '" + file.extension().string() + "': expected .geojson, .json or .kml" + hint);
}

std::vector<AirspaceFeature> read_airspace_text(std::string_view text, AirspaceFormat format,
                                                const std::string& source_name) {
  if (text.size() > max_file_bytes) {
    throw InputError(source_name, "",
                     "airspace file is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                         std::to_string(max_file_bytes));
  }
  if (const std::size_t bad = io_detail::first_invalid_utf8(text); bad != std::string_view::npos) {
    throw InputError(source_name, "", "the file is not valid UTF-8 (byte " + std::to_string(bad) + ")");
  }
  try {
    if (format == AirspaceFormat::Kml) return KmlReader(source_name).read(text);
    return GeoJsonReader(source_name).read(text);
  } catch (const json::exception& e) {
    // Only reached if a type check above was missed; still the user's input at fault.
    throw InputError(source_name, "", std::string("malformed GeoJSON: ") + e.what());
  }
}

std::vector<AirspaceFeature> read_airspace_file(const std::filesystem::path& file) {
  const AirspaceFormat format = airspace_format_of(file);
  const std::string source = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(source, "", "cannot open airspace file (missing or not a regular file)");
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(source, "", "cannot read airspace file: " + ec.message());
  if (size > max_file_bytes) {
    throw InputError(source, "",
                     "airspace file is " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(max_file_bytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(source, "", "cannot open airspace file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(source, "", "error while reading airspace file");
  return read_airspace_text(text, format, source);
}

}  // namespace uavplan
