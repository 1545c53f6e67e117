// Above-ground limits over real ground (issue 29), end to end: `uavplan run ... --export all`
// on SRTM tiles, then every point of the certified path (mission.geojson, every 10 m), of
// the flown track (trajectory.csv) and of the QGroundControl mission (mission.plan) is
// measured against the raw tile with the test's own reader and arithmetic (big-endian
// int16 samples, the four samples round a point), never the library's raster code:
//   - a vehicle ceiling above ground: at most the ceiling above the LOWEST of the four
//     samples round the point (so above the raster's bilinear and nearest ground too);
//   - a zone floor above ground: a point inside the zone's ring is below the floor above
//     the lowest of its four samples, or above the zone's top;
//   - a zone ceiling above ground: a point inside the ring is above the ceiling over the
//     HIGHEST of its four samples;
//   - clearance (conservative resampling only, the one that promises it): h_min above the
//     highest of the four;
// and the exported zone bands (GeoJSON floor_amsl_m / ceiling_amsl_m) against the tile's
// own lowest and highest samples under the zone. A plan may instead be honestly
// infeasible (no path, or a scenario refused with its reason); that is checked too.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/lon_lat_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace fs = std::filesystem;
using namespace uavplan::cli_test;
using nlohmann::json;

namespace {

const fs::path shared_data = UAVPLAN_SHARED_DATA_DIR;
const fs::path gabon_tile = shared_data / "dem/N00E010.hgt";

/// A 1201 x 1201 SRTM3 tile: big-endian int16, row 0 at the north edge, 1/1200 degree.
class RawTile {
 public:
  RawTile(const fs::path& file, double south_deg, double west_deg) : south_(south_deg), west_(west_deg) {
    std::ifstream in(file, std::ios::binary);
    std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() != 1201u * 1201u * 2u) return;
    heights_.resize(1201u * 1201u);
    for (std::size_t k = 0; k < heights_.size(); ++k) heights_[k] = std::int16_t((b[2 * k] << 8) | b[2 * k + 1]);
  }
  bool loaded() const { return !heights_.empty(); }
  double at(int row, int column) const { return heights_[std::size_t(row) * 1201 + std::size_t(column)]; }

  /// The lowest and highest of the four samples round (lat, lon): the tile's bilinear and
  /// nearest ground there lie between them.
  void around(double lat, double lon, double& lowest, double& highest) const {
    const double r = (south_ + 1.0 - lat) * 1200.0, c = (lon - west_) * 1200.0;
    const int r0 = int(std::floor(r)), c0 = int(std::floor(c));
    lowest = 1e9, highest = -1e9;
    for (int dr = 0; dr <= 1; ++dr) {
      for (int dc = 0; dc <= 1; ++dc) {
        lowest = std::min(lowest, at(r0 + dr, c0 + dc));
        highest = std::max(highest, at(r0 + dr, c0 + dc));
      }
    }
  }

  /// The lowest and highest sample among those round any point of a latitude-longitude
  /// box (the samples of the cells that meet it).
  void range_in(double lat0, double lat1, double lon0, double lon1, double& lowest, double& highest) const {
    const int r0 = int(std::floor((south_ + 1.0 - lat1) * 1200.0));
    const int r1 = int(std::floor((south_ + 1.0 - lat0) * 1200.0)) + 1;
    const int c0 = int(std::floor((lon0 - west_) * 1200.0)), c1 = int(std::floor((lon1 - west_) * 1200.0)) + 1;
    lowest = 1e9, highest = -1e9;
    for (int r = std::max(r0, 0); r <= std::min(r1, 1200); ++r) {
      for (int c = std::max(c0, 0); c <= std::min(c1, 1200); ++c) {
        lowest = std::min(lowest, at(r, c));
        highest = std::max(highest, at(r, c));
      }
    }
  }

 private:
  double south_, west_;
  std::vector<std::int16_t> heights_;
};

/// Writes a synthetic SRTM3 tile, heights h(lat, lon) rounded to metres.
void write_tile(const fs::path& file, double south_deg, double west_deg,
                const std::function<double(double, double)>& h) {
  std::vector<unsigned char> bytes(1201u * 1201u * 2u);
  for (int r = 0; r <= 1200; ++r) {
    for (int c = 0; c <= 1200; ++c) {
      const double metres = h(south_deg + 1.0 - r / 1200.0, west_deg + c / 1200.0);
      const auto v = std::uint16_t(std::int16_t(std::lround(metres)));
      const std::size_t k = std::size_t(r) * 1201 + std::size_t(c);
      bytes[2 * k] = static_cast<unsigned char>(v >> 8);
      bytes[2 * k + 1] = static_cast<unsigned char>(v & 0xff);
    }
  }
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

/// A zone of an airspace file: its ring ([lon, lat], closed) and ED-269 limits in metres.
struct AglZone {
  std::string name;
  json ring;
  std::optional<double> floor_agl_m, ceiling_agl_m, ceiling_amsl_m;

  /// The ring's latitude-longitude box.
  void box(double& lat0, double& lat1, double& lon0, double& lon1) const {
    lat0 = lon0 = 1e9, lat1 = lon1 = -1e9;
    for (const auto& v : ring) {
      lat0 = std::min(lat0, double(v[1])), lat1 = std::max(lat1, double(v[1]));
      lon0 = std::min(lon0, double(v[0])), lon1 = std::max(lon1, double(v[0]));
    }
  }
  json feature() const {
    json p = {{"name", name}, {"uomDimensions", "M"}, {"lowerVerticalReference", "SFC"}};
    if (floor_agl_m) {
      p["lowerLimit"] = *floor_agl_m;
      p["lowerVerticalReference"] = "AGL";
    }
    if (ceiling_agl_m) {
      p["upperLimit"] = *ceiling_agl_m;
      p["upperVerticalReference"] = "AGL";
    }
    if (ceiling_amsl_m) {
      p["upperLimit"] = *ceiling_amsl_m;
      p["upperVerticalReference"] = "AMSL";
    }
    return {{"type", "Feature"}, {"properties", p}, {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}};
  }
};

AglZone box_zone(std::string name, double lat0, double lat1, double lon0, double lon1,
                 std::optional<double> floor_agl_m, std::optional<double> ceiling_agl_m,
                 std::optional<double> ceiling_amsl_m) {
  return {std::move(name), json::array({{lon0, lat0}, {lon1, lat0}, {lon1, lat1}, {lon0, lat1}, {lon0, lat0}}),
          floor_agl_m, ceiling_agl_m, ceiling_amsl_m};
}

void write_zones(const fs::path& file, const std::vector<AglZone>& zones) {
  json features = json::array();
  for (const AglZone& z : zones) features.push_back(z.feature());
  std::ofstream(file) << json{{"type", "FeatureCollection"}, {"features", features}}.dump(1);
}

struct Point {
  double lat, lon, amsl;
};

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

/// The certified path of the final waypoints, as exported (every 10 m).
std::vector<Point> certified_path(const fs::path& run) {
  std::vector<Point> out;
  const json mission = read_json(run / "mission.geojson");  // held: a loop over a temporary's member dangles
  for (const auto& f : mission["features"]) {
    if (f["properties"]["kind"] != "trajectory") continue;
    for (const auto& p : f["geometry"]["coordinates"]) out.push_back({p[1], p[0], p[2]});
  }
  return out;
}

/// The flown track (local x, y, z above the datum), through the scenario's origin.
std::vector<Point> flown_track(const fs::path& run, const uavplan::GeoOrigin& origin) {
  const uavplan::LocalGeodeticFrame frame(origin);
  std::vector<Point> out;
  std::ifstream in(run / "trajectory.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double v[3];
    char comma;
    s >> v[0] >> comma >> v[1] >> comma >> v[2];
    const uavplan::GeodeticPoint g = frame.to_geodetic(uavplan::Vec3(v[0], v[1], v[2]));
    out.push_back({g.latitude_deg, g.longitude_deg, g.altitude_m});
  }
  return out;
}

/// The QGroundControl mission's waypoints (absolute altitudes: AltitudeMode 2, frame 0).
std::vector<Point> plan_items(const fs::path& run) {
  std::vector<Point> out;
  const json plan = read_json(run / "mission.plan");
  for (const auto& item : plan["mission"]["items"]) {
    EXPECT_EQ(item["AltitudeMode"], 2);
    EXPECT_EQ(item["frame"], 0);
    out.push_back({item["params"][4], item["params"][5], item["Altitude"]});
  }
  return out;
}

struct Limits {
  std::optional<double> ceiling_agl_m;
  std::optional<double> clearance_m;  ///< checked over the highest sample (conservative only)
  std::vector<AglZone> zones;
};

/// How close the points come to each limit (the largest excess; negative: inside all).
struct Measured {
  double ceiling = -1e9, clearance = 1e9, zone_floor = -1e9, zone_ceiling = -1e9;
  std::size_t in_floor_zones = 0, in_ceiling_zones = 0;
};

Measured measure(const std::vector<Point>& points, const RawTile& tile, const Limits& limits, const std::string& what) {
  Measured m;
  EXPECT_FALSE(points.empty()) << what;
  for (const Point& p : points) {
    double lowest = 0.0, highest = 0.0;
    tile.around(p.lat, p.lon, lowest, highest);
    if (limits.ceiling_agl_m) m.ceiling = std::max(m.ceiling, p.amsl - (lowest + *limits.ceiling_agl_m));
    if (limits.clearance_m) m.clearance = std::min(m.clearance, p.amsl - highest);
    for (const AglZone& z : limits.zones) {
      if (!uavplan::test_support::inside_lon_lat_ring(z.ring, p.lat, p.lon)) continue;
      if (z.floor_agl_m && !(z.ceiling_amsl_m && p.amsl > *z.ceiling_amsl_m)) {
        ++m.in_floor_zones;
        m.zone_floor = std::max(m.zone_floor, p.amsl - (lowest + *z.floor_agl_m));
      }
      if (z.ceiling_agl_m) {
        ++m.in_ceiling_zones;
        m.zone_ceiling = std::max(m.zone_ceiling, highest + *z.ceiling_agl_m - p.amsl);
      }
    }
  }
  if (limits.ceiling_agl_m) { EXPECT_LE(m.ceiling, 0.0) << what << ": above the ceiling over the raw ground"; }
  if (limits.clearance_m) {
    EXPECT_GE(m.clearance, *limits.clearance_m) << what << ": below h_min over the raw ground";
  }
  EXPECT_LE(m.zone_floor, 0.0) << what << ": above a zone's floor over the raw ground, inside it";
  EXPECT_LE(m.zone_ceiling, 0.0) << what << ": below a zone's ceiling over the raw ground, inside it";
  return m;
}

/// The exported zone bands hold the zone's own at every point under it inside the map
/// (the latitude-longitude box inside the map's square of half-side half_m round the origin).
void check_exported_zones(const fs::path& run, const RawTile& tile, const std::vector<AglZone>& zones,
                          const uavplan::GeoOrigin& origin, double half_m) {
  const uavplan::LocalGeodeticFrame frame(origin);
  const uavplan::GeodeticPoint sw = frame.to_geodetic(uavplan::Vec3(-half_m, -half_m, 0.0));
  const uavplan::GeodeticPoint ne = frame.to_geodetic(uavplan::Vec3(half_m, half_m, 0.0));
  const uavplan::GeodeticPoint nw = frame.to_geodetic(uavplan::Vec3(-half_m, half_m, 0.0));
  const uavplan::GeodeticPoint se = frame.to_geodetic(uavplan::Vec3(half_m, -half_m, 0.0));
  for (const AglZone& z : zones) {
    double lowest = 0.0, highest = 0.0, lat0, lat1, lon0, lon1;
    z.box(lat0, lat1, lon0, lon1);
    lat0 = std::max({lat0, sw.latitude_deg, se.latitude_deg});
    lat1 = std::min({lat1, nw.latitude_deg, ne.latitude_deg});
    lon0 = std::max({lon0, sw.longitude_deg, nw.longitude_deg});
    lon1 = std::min({lon1, se.longitude_deg, ne.longitude_deg});
    tile.range_in(lat0, lat1, lon0, lon1, lowest, highest);
    bool found = false;
    const json mission = read_json(run / "mission.geojson");
    for (const auto& f : mission["features"]) {
      if (f["properties"]["kind"] != "no_fly_zone" || f["properties"]["name"] != z.name) continue;
      found = true;
      if (z.floor_agl_m) { EXPECT_LE(double(f["properties"]["floor_amsl_m"]), lowest + *z.floor_agl_m) << z.name; }
      if (z.ceiling_agl_m) {
        EXPECT_GE(double(f["properties"]["ceiling_amsl_m"]), highest + *z.ceiling_agl_m) << z.name;
      }
    }
    EXPECT_TRUE(found) << z.name << " is not in the exported GeoJSON";
  }
}

struct Outcome {
  bool planned = false;
  Measured certified, flown, plan;
};

/// Runs the scenario; a successful run must keep every limit over the raw tile, a failed
/// one must say why (no path) and export no mission.
Outcome run_and_measure(const fs::path& scenario, const fs::path& out, const RawTile& tile, const Limits& limits,
                        const uavplan::GeoOrigin& origin, double map_half_m) {
  Outcome o;
  const CliRun r = run("run " + quoted(scenario.string()) + " --out " + quoted(out.string()) + " --export all");
  SCOPED_TRACE(scenario.filename().string() + ": " + r.output);
  if (r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(contains(r.out, "reference no_path")) << "an honest refusal names its reason";
    EXPECT_FALSE(fs::exists(out / "mission.plan"));
    return o;
  }
  EXPECT_TRUE(contains(r.out, "result    SUCCESS"));
  o.planned = true;
  o.certified = measure(certified_path(out), tile, limits, "certified path");
  o.flown = measure(flown_track(out, origin), tile, limits, "flown track");
  o.plan = measure(plan_items(out), tile, limits, ".plan items");
  check_exported_zones(out, tile, limits.zones, origin, map_half_m);
  return o;
}

/// real-gabon.yaml on the raw tile, with a ceiling and an airspace file of the test's.
std::string gabon_scenario(const std::string& resampling, const std::string& ceiling, const fs::path& zones) {
  std::ifstream in(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios/real-gabon.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("file: data/gabon-crystal-mountains-srtm3.tif", "file: '" + gabon_tile.string() + "'");
  replace("resampling: conservative", "resampling: " + resampling);
  replace("file: data/gabon-airspace.geojson", "file: '" + zones.string() + "'");
  replace("ceiling: {reference: above_datum, value_m: 650}", "ceiling: " + ceiling);
  return text;
}

const uavplan::GeoOrigin gabon_origin{0.545, 10.275, 0.0};

}  // namespace

TEST(AglLimitsCli, G1TheZoneFloorStandsOverTheLowestRawGroundOrTheGoalIsRefused) {
  // G1: a zone from 100 m AGL (ED-269) over a 700 m square, the goal under it at 70 m
  // AGL. The floor used to stand 100 m over the lowest *raised* node (306 m), 124 m above
  // the floor over the raw tile's lowest sample (183 m); the path flew 326 m inside the
  // zone's real band. The goal, 70 m over the planning ground, is 141 m over the raw
  // ground there, so inside the zone's real band: refused, naming the zone.
  const RawTile tile(gabon_tile, 0, 10);
  ASSERT_TRUE(tile.loaded());
  const fs::path findings = shared_data / "safety-findings";
  const fs::path out = fresh_dir("agl-g1");
  const CliRun r = run("run " + quoted((findings / "G1-gabon-agl-floor-on-raised-ground.yaml").string()) + " --out " +
                       quoted(out.string()) + " --export all");
  if (r.exit_code == 2) {
    EXPECT_TRUE(contains(r.err, "field 'goal'")) << r.err;
    EXPECT_TRUE(contains(r.err, "inside no-fly zone 'agl-zone'")) << r.err;
  } else {
    const json zones = read_json(findings / "G1-gabon-agl-floor.geojson");
    const json ring = zones["features"][0]["geometry"]["coordinates"][0];
    Limits limits;
    limits.zones = {AglZone{"agl-zone", ring, 100.0, std::nullopt, 914.4}};
    const Outcome o = run_and_measure(findings / "G1-gabon-agl-floor-on-raised-ground.yaml", out, tile, limits,
                                      gabon_origin, 20000.0);
    (void)o;
  }
  // validate says the same, and its note says how high above the raster's own ground the
  // goal is.
  const CliRun v = run("validate " + quoted((findings / "G1-gabon-agl-floor-on-raised-ground.yaml").string()));
  EXPECT_EQ(v.exit_code, r.exit_code) << v.output;
  fs::remove_all(out);
}

TEST(AglLimitsCli, G2TheCeilingAboveGroundHoldsOverTheRawGroundOrThePlanIsHonestlyInfeasible) {
  // G2: ceiling 120 m above ground. Measured from the raised ground, the certified and
  // flown paths were above raw ground + 120 m on 18 of 26 km, by up to 98 m. Measured from
  // the low ground, the band between h_min over the planning ground and the ceiling over
  // the low ground is empty over most of the foothills at 90 m cells: no path.
  const RawTile tile(gabon_tile, 0, 10);
  ASSERT_TRUE(tile.loaded());
  const fs::path out = fresh_dir("agl-g2");
  Limits limits;
  limits.ceiling_agl_m = 120.0;
  limits.clearance_m = 40.0;
  run_and_measure(shared_data / "safety-findings/G2-gabon-agl-ceiling-on-raised-ground.yaml", out, tile, limits,
                  gabon_origin, 20000.0);
  fs::remove_all(out);
}

TEST(AglLimitsCli, RealGabonUnderACeilingAboveGroundWithEitherResampling) {
  // real-gabon.yaml on the raw tile with its AMSL ceiling replaced by one above ground:
  // 300 m (conservative) and 250 m (bilinear), the lowest that plan here. Before the low
  // envelope the same scenarios flew up to 152 m and 11 m above the ceiling over the raw
  // tile's lowest sample.
  const RawTile tile(gabon_tile, 0, 10);
  ASSERT_TRUE(tile.loaded());
  const fs::path dir = fresh_dir("agl-gabon-ceiling");
  fs::create_directories(dir);
  // The scenario's own airspace file: its restricted area is from the ground (0 ft AGL)
  // to 3,000 ft AMSL.
  const fs::path airspace = fs::path(UAVPLAN_SOURCE_DIR) / "scenarios/data/gabon-airspace.geojson";
  const AglZone restricted{"Ogooue lowland restricted area (fictional)",
                           read_json(airspace)["features"][0]["geometry"]["coordinates"][0], 0.0, std::nullopt,
                           3000 * 0.3048};
  for (const auto& [resampling, ceiling_m] : {std::pair{"conservative", 300.0}, std::pair{"bilinear", 250.0}}) {
    SCOPED_TRACE(resampling);
    const fs::path scenario = dir / (std::string(resampling) + ".yaml");
    std::ofstream(scenario) << gabon_scenario(
        resampling, "{reference: above_ground, value_m: " + std::to_string(int(ceiling_m)) + "}", airspace);
    Limits limits;
    limits.ceiling_agl_m = ceiling_m;
    limits.zones = {restricted};
    if (std::string(resampling) == "conservative") limits.clearance_m = 40.0;
    const Outcome o = run_and_measure(scenario, dir / resampling, tile, limits, gabon_origin, 20000.0);
    EXPECT_TRUE(o.planned);
    // The ceiling shapes the route: the certified path comes within 40 m of it.
    if (o.planned) { EXPECT_GT(o.certified.ceiling, -40.0); }
  }
  fs::remove_all(dir);
}

TEST(AglLimitsCli, RealGabonZonesWithFloorsAndCeilingsAboveGround) {
  // Two zones of the test's own over real-gabon (ceiling 650 m AMSL as shipped): a band
  // across the whole map from 150 m AGL to 3,000 m AMSL, which the route can only pass
  // under, in the western lowland, and a box round the start from the ground to 100 m AGL,
  // which it leaves above. Every point inside them is outside their real bands over the
  // raw tile, and the exported bands hold those bands.
  const RawTile tile(gabon_tile, 0, 10);
  ASSERT_TRUE(tile.loaded());
  const fs::path dir = fresh_dir("agl-gabon-zones");
  fs::create_directories(dir);
  const std::vector<AglZone> zones{
      box_zone("agl-floor band", 0.575, 0.585, 10.05, 10.50, 150.0, std::nullopt, 3000.0),
      box_zone("agl-ceiling box", 0.53, 0.56, 10.115, 10.147, std::nullopt, 100.0, std::nullopt)};
  write_zones(dir / "zones.geojson", zones);
  for (const char* resampling : {"conservative", "bilinear"}) {
    SCOPED_TRACE(resampling);
    const fs::path scenario = dir / (std::string(resampling) + ".yaml");
    std::ofstream(scenario) << gabon_scenario(resampling, "{reference: above_datum, value_m: 650}",
                                              dir / "zones.geojson");
    Limits limits;
    limits.zones = zones;
    if (std::string(resampling) == "conservative") limits.clearance_m = 40.0;
    const Outcome o = run_and_measure(scenario, dir / resampling, tile, limits, gabon_origin, 20000.0);
    ASSERT_TRUE(o.planned);
    EXPECT_GT(o.certified.in_floor_zones, 50u) << "the route passes under the band";
    EXPECT_GT(o.certified.in_ceiling_zones, 50u) << "the route leaves the box above it";
  }
  fs::remove_all(dir);
}

TEST(AglLimitsCli, ASteepSlopeUnderEveryLimitAboveGroundWithEitherResampling) {
  // A tile the test writes (N00E020.hgt): a lowland at 100 m, a 20-degree slope rising
  // 546 m over 1.5 km, a plateau, with +-25 m of relief every few hundred metres. A zone
  // floor 350 m AGL across the slope (to 5,000 m AMSL: it can only be passed under), a zone
  // round the start from the ground to 60 m AGL, and a vehicle ceiling above ground: each
  // plan keeps every limit over the raw tile, or has no path. Before the low envelope, the
  // conservative plans flew 32-111 m above the ceiling over the lowest raw sample at
  // ceilings of 250-150 m, the bilinear one 6 m at 150 m.
  const fs::path dir = fresh_dir("agl-steep");
  fs::create_directories(dir);
  const double slope = std::tan(20.0 * 3.14159265358979 / 180.0);
  write_tile(dir / "N00E020.hgt", 0, 20, [&](double lat, double lon) {
    const double x = (lon - 20.5) * 111320.0, y = (lat - 0.5) * 110574.0;
    return 100.0 + slope * std::clamp(x, 0.0, 1500.0) +
           25.0 * std::sin(2.0 * 3.14159265358979 * x / 450.0) * std::sin(2.0 * 3.14159265358979 * y / 530.0);
  });
  const RawTile tile(dir / "N00E020.hgt", 0, 20);
  ASSERT_TRUE(tile.loaded());
  const std::vector<AglZone> zones{
      box_zone("slope floor", 0.45, 0.55, 20.50629, 20.50808, 350.0, std::nullopt, 5000.0),
      box_zone("start ceiling", 0.49, 0.51, 20.455, 20.475, std::nullopt, 60.0, std::nullopt)};
  write_zones(dir / "zones.geojson", zones);
  int planned_conservative = 0, planned_bilinear = 0;
  for (const auto& [resampling, ceiling_m] : {std::pair{"conservative", 250.0}, std::pair{"conservative", 300.0},
                                              std::pair{"bilinear", 150.0}, std::pair{"bilinear", 250.0}}) {
    const std::string name = std::string(resampling) + "-" + std::to_string(int(ceiling_m));
    SCOPED_TRACE(name);
    const fs::path scenario = dir / (name + ".yaml");
    std::ofstream(scenario) << "format_version: 1\nname: steep\nseed: 1\n"
                               "geo_origin: {latitude_deg: 0.5, longitude_deg: 20.5, altitude_m: 0}\n"
                               "map:\n"
                               "  bounds: {x_min_m: -6000, x_max_m: 6000, y_min_m: -4000, y_max_m: 4000}\n"
                               "  resolution_m: 90\n"
                               "  elevation: {file: N00E020.hgt, resampling: "
                            << resampling
                            << "}\n"
                               "  airspace: [{file: zones.geojson}]\n"
                               "vehicle:\n"
                               "  min_leg_length_m: 500\n"
                               "  max_range_factor: 1.8\n"
                               "  ceiling: {reference: above_ground, value_m: "
                            << ceiling_m
                            << "}\n"
                               "start: {latitude_deg: 0.5, longitude_deg: 20.4641, altitude_m: 100, "
                               "altitude_reference: agl}\n"
                               "goal: {latitude_deg: 0.5, longitude_deg: 20.5359, altitude_m: 100, "
                               "altitude_reference: agl}\n";
    Limits limits;
    limits.ceiling_agl_m = ceiling_m;
    limits.zones = zones;
    if (std::string(resampling) == "conservative") limits.clearance_m = 40.0;
    // The map is 12 km x 8 km: its zone check looks within the 8 km square round the origin.
    const Outcome o = run_and_measure(scenario, dir / name, tile, limits, uavplan::GeoOrigin{0.5, 20.5, 0.0}, 4000.0);
    if (o.planned) {
      (std::string(resampling) == "conservative" ? planned_conservative : planned_bilinear)++;
      EXPECT_GT(o.certified.in_floor_zones, 5u) << "the route passes under the slope's zone";
      EXPECT_GT(o.certified.in_ceiling_zones, 50u) << "the route leaves the start's zone above it";
    }
  }
  EXPECT_GE(planned_conservative, 1) << "a ceiling that leaves a band on the slope plans";
  EXPECT_GE(planned_bilinear, 1);
  fs::remove_all(dir);
}
