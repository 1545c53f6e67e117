// Geographic scenarios (issue 9): WGS84 positions, heights above ground, airspace files in
// the map and as pop-up events, and copies of a scenario that still find its files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/lon_lat_polygon.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "uavplan/core/input_error.hpp"
#include "uavplan/io/local_geodetic_frame.hpp"
#include "uavplan/io/scenario_loader.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"

namespace fs = std::filesystem;
using namespace uavplan;

namespace {

const fs::path shared = UAVPLAN_SHARED_DATA_DIR;
const fs::path scenarios = fs::path(UAVPLAN_SOURCE_DIR) / "scenarios";

/// A flat scene around Helsinki-Vantaa with the Finnish zone files; `start` and `extra`
/// are spliced in.
std::string finnish_scene(const std::string& start) {
  return "geo_origin: {latitude_deg: 60.32, longitude_deg: 24.95, altitude_m: 0}\n"
         "map:\n"
         "  bounds: {x_min_m: -30000, x_max_m: 30000, y_min_m: -30000, y_max_m: 30000}\n"
         "  resolution_m: 500\n"
         "  airspace:\n"
         "    - file: " + (shared / "nofly/finland_valvottu_controlled.geojson").string() + "\n"
         "    - file: " + (shared / "nofly/finland_rajoitukset_restricted.geojson").string() + "\n"
         "vehicle: {ceiling: {reference: above_datum, value_m: 1000}}\n"
         "start: " + start + "\n"
         "goal: {latitude_deg: 60.10, longitude_deg: 24.60, altitude_m: 300}\n";
}


}  // namespace

TEST(GeographicScenario, FinnishZonesAreLoadedAndOutsideOnesSkippedWithANote) {
  const Scenario s = load_scenario_text(finnish_scene("{latitude_deg: 60.10, longitude_deg: 25.30, altitude_m: 300}"),
                                        "finland.yaml");
  std::size_t helsinki = 0;
  for (const NoFlyZone& z : s.map.no_fly_zones) helsinki += z.name.rfind("Helsinki-Vantaa", 0) == 0;
  EXPECT_EQ(helsinki, 2u);  // CTR N and CTR S lie within 30 km of the origin
  EXPECT_GT(s.map.no_fly_zones.size(), 2u);
  EXPECT_LT(s.map.no_fly_zones.size(), 79u);  // far zones (Lapland, the west coast) are not
  std::size_t skipped = 0;
  for (const std::string& note : s.notes) skipped += note.find("outside the flight area: skipped") != std::string::npos;
  EXPECT_EQ(skipped + s.map.no_fly_zones.size(), 51u + 28u);
  EXPECT_EQ(s.external_files.size(), 2u);
}

TEST(GeographicScenario, AStartInsideAFinnishZoneIsRefusedNamingTheZone) {
  std::ifstream in(shared / "nofly/finland_valvottu_controlled.geojson");
  const nlohmann::json file = nlohmann::json::parse(in);
  const nlohmann::json& ring = file["features"][0]["geometry"]["coordinates"][0];
  ASSERT_EQ(file["features"][0]["properties"]["name"], "Helsinki-Vantaa CTR N");
  ASSERT_TRUE(test_support::inside_lon_lat_ring(ring, 60.35, 24.95));
  try {
    load_scenario_text(finnish_scene("{latitude_deg: 60.35, longitude_deg: 24.95, altitude_m: 300}"), "finland.yaml");
    FAIL() << "a start inside Helsinki-Vantaa CTR N was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "finland.yaml");
    EXPECT_EQ(e.field(), "start");
    EXPECT_NE(e.reason().find("inside no-fly zone 'Helsinki-Vantaa CTR N'"), std::string::npos) << e.what();
  }
}

TEST(GeographicScenario, PositionsThreatsAndZonesInWgs84MatchTheFrame) {
  const std::string text =
      "geo_origin: {latitude_deg: 0.545, longitude_deg: 10.275, altitude_m: 0}\n"
      "map:\n"
      "  bounds: {x_min_m: -20000, x_max_m: 20000, y_min_m: -20000, y_max_m: 20000}\n"
      "  resolution_m: 90\n"
      "  elevation: {file: " + (shared / "dem/N00E010.hgt").string() + "}\n"
      "  threats: [{latitude_deg: 0.60, longitude_deg: 10.20, alpha: 100, b: 1, c: 1, d: 1, n: 1}]\n"
      "  no_fly_zones:\n"
      "    - {name: ring, circle: {latitude_deg: 0.50, longitude_deg: 10.30, radius_m: 800}}\n"
      "    - {name: box, polygon_lat_lon: [[0.40, 10.40], [0.40, 10.42], [0.42, 10.42]], ceiling_m: 900}\n"
      "vehicle: {ceiling: {reference: above_datum, value_m: 2000}}\n"
      "start: {latitude_deg: 0.545, longitude_deg: 10.131, altitude_m: 100, altitude_reference: agl}\n"
      "goal: {latitude_deg: 0.6897, longitude_deg: 10.2436, altitude_m: 1200}\n";
  const Scenario s = load_scenario_text(text, "geo.yaml");
  const LocalGeodeticFrame frame(*s.origin);
  const auto expect_at = [&](double x, double y, double lat, double lon) {
    const Vec3 p = frame.to_local(GeodeticPoint{lat, lon, 0.0});
    EXPECT_NEAR(x, p.x(), 1e-6);
    EXPECT_NEAR(y, p.y(), 1e-6);
  };
  expect_at(s.map.threats.at(0).x_m, s.map.threats.at(0).y_m, 0.60, 10.20);
  expect_at(s.map.no_fly_zones.at(0).centre.x(), s.map.no_fly_zones.at(0).centre.y(), 0.50, 10.30);
  ASSERT_EQ(s.map.no_fly_zones.at(1).polygon.size(), 3u);
  expect_at(s.map.no_fly_zones.at(1).polygon[2].x(), s.map.no_fly_zones.at(1).polygon[2].y(), 0.42, 10.42);
  expect_at(s.start.x(), s.start.y(), 0.545, 10.131);
  expect_at(s.goal.x(), s.goal.y(), 0.6897, 10.2436);
  EXPECT_DOUBLE_EQ(s.goal.z(), 1200.0);  // AMSL with the origin at sea level
  // Above ground: 100 m over the scenario's own ground at the start.
  const EquivalentDigitalMap map(s.map);
  EXPECT_NEAR(s.start.z() - map.ground_height_m(s.start.x(), s.start.y()), 100.0, 1e-6);
  EXPECT_GT(map.ground_height_m(s.start.x(), s.start.y()), 20.0);  // real ground, not the datum
}

TEST(GeographicScenario, AirspaceHeightsAboveGroundBecomeAConservativeBand) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan-geo-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "zone.geojson")
      << R"({"type": "Feature", "properties": {"name": "low", "lowerLimit": 30, "lowerVerticalReference": "AGL",
             "upperLimit": 120, "upperVerticalReference": "AGL"},
             "geometry": {"type": "Polygon", "coordinates": [[[10.20, 0.50], [10.26, 0.50], [10.26, 0.56], [10.20, 0.50]]]}})";
  const std::string text =
      "geo_origin: {latitude_deg: 0.545, longitude_deg: 10.275, altitude_m: 0}\n"
      "map:\n"
      "  bounds: {x_min_m: -20000, x_max_m: 20000, y_min_m: -20000, y_max_m: 20000}\n"
      "  resolution_m: 90\n"
      "  elevation: {file: " + (shared / "dem/N00E010.hgt").string() + "}\n"
      "  airspace: [{file: zone.geojson}]\n"
      "vehicle: {ceiling: {reference: above_datum, value_m: 2000}}\n"
      "start: {latitude_deg: 0.545, longitude_deg: 10.131, altitude_m: 300}\n"
      "goal: {latitude_deg: 0.6897, longitude_deg: 10.2436, altitude_m: 1200}\n";
  const Scenario s = load_scenario_text(text, "band.yaml", dir);
  fs::remove_all(dir);
  ASSERT_EQ(s.map.no_fly_zones.size(), 1u);
  const NoFlyZone& z = s.map.no_fly_zones[0];
  // The test's own sweep of the ground under the zone's box.
  const EquivalentDigitalMap map(s.map);
  const MapBounds box = z.footprint_bounds();
  double low = 1e9, high = -1e9;
  for (double y = box.y_min_m; y <= box.y_max_m; y += 45.0)
    for (double x = box.x_min_m; x <= box.x_max_m; x += 45.0) {
      low = std::min(low, map.ground_height_m(x, y));
      high = std::max(high, map.ground_height_m(x, y));
    }
  ASSERT_GT(high - low, 50.0) << "the zone should lie over uneven ground";
  EXPECT_LE(z.floor_m, low + 30.0 + 1e-6);
  EXPECT_GE(z.ceiling_m, high + 120.0 - 1e-6);
}

TEST(GeographicScenario, AZoneFilePublishedInFlightBecomesOneEventPerZone) {
  const std::string text =
      "geo_origin: {latitude_deg: 47.66, longitude_deg: -122.105, altitude_m: 0}\n"
      "map:\n"
      "  bounds: {x_min_m: -3000, x_max_m: 3000, y_min_m: -3000, y_max_m: 3000}\n"
      "  resolution_m: 50\n"
      "vehicle: {ceiling: {reference: above_datum, value_m: 500}}\n"
      "start: {x_m: -2500, y_m: -2500, z_m: 100}\n"
      "goal: {x_m: 2500, y_m: 2500, z_m: 100}\n"
      "events:\n"
      "  - {name: geofence, appear_time_s: 30, airspace_file: " +
      (shared / "nofly/qgc_PolygonGood.kml").string() + "}\n";
  const Scenario s = load_scenario_text(text, "kml.yaml");
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].name, "geofence: Untitled Polygon");
  EXPECT_EQ(s.events[0].appear_time_s, 30.0);
  EXPECT_EQ(s.events[0].detection, PopUpEvent::Detection::Broadcast);
  ASSERT_TRUE(s.events[0].no_fly_zone.has_value());
  EXPECT_EQ(s.events[0].no_fly_zone->polygon.size(), 4u);
  EXPECT_TRUE(s.map.no_fly_zones.empty());
}

TEST(GeographicScenario, GeographicInputNeedsAnOriginAndOneTerrainSource) {
  const auto reason = [](const std::string& text, const std::string& field) {
    try {
      load_scenario_text(text, "bad.yaml");
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      return e.reason();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return std::string();
  };
  const std::string map = "map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, resolution_m: 50}\n";
  const std::string goal = "goal: {x_m: 900, y_m: 900, z_m: 100}\n";
  EXPECT_NE(reason(map + "start: {latitude_deg: 1, longitude_deg: 2, altitude_m: 100}\n" + goal, "start")
                .find("needs geo_origin"),
            std::string::npos);
  EXPECT_NE(reason("map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, resolution_m: 50, "
                   "elevation: {file: x.tif}}\nstart: {x_m: 100, y_m: 100, z_m: 100}\n" + goal,
                   "map.elevation")
                .find("needs geo_origin"),
            std::string::npos);
  const std::string origin = "geo_origin: {latitude_deg: 0.5, longitude_deg: 10.5}\n";
  EXPECT_NE(reason(origin + "map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, resolution_m: 50, "
                            "peaks: [{x_m: 1, y_m: 1, height_m: 5, x_decay_m: 9, y_decay_m: 9}], elevation: {file: " +
                       (shared / "dem/N00E010.hgt").string() + "}}\nstart: {x_m: 100, y_m: 100, z_m: 900}\n" + goal,
                   "map.elevation")
                .find("not both"),
            std::string::npos);
  EXPECT_NE(reason(origin + map + "start: {latitude_deg: 0.5, longitude_deg: 10.5, altitude_m: 100, "
                                  "altitude_reference: wgs84}\n" + goal,
                   "start.altitude_reference")
                .find("amsl or agl"),
            std::string::npos);
  EXPECT_NE(reason(origin + map + "start: {latitude_deg: 91, longitude_deg: 10.5, altitude_m: 100}\n" + goal,
                   "start.latitude_deg")
                .find("[-90, 90]"),
            std::string::npos);
}

TEST(GeographicScenario, ACopyOfTheRealScenarioStillFindsItsFiles) {
  const fs::path original = scenarios / "real-gabon.yaml";
  const Scenario s = load_scenario_file(original);
  ASSERT_TRUE(s.map.elevation);
  ASSERT_EQ(s.external_files.size(), 2u);
  std::ifstream in(original);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string copy_text = relocatable_scenario_text(text, s);
  EXPECT_NE(copy_text.find("file_base_dir: '" + fs::absolute(scenarios).lexically_normal().string()),
            std::string::npos);
  const fs::path dir = fs::temp_directory_path() / ("uavplan-copy-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.yaml") << copy_text;
  const Scenario copy = load_scenario_file(dir / "scenario.yaml");
  fs::remove_all(dir);
  ASSERT_TRUE(copy.map.elevation);
  EXPECT_EQ(copy.map.no_fly_zones.size(), s.map.no_fly_zones.size());
  const HeightGrid& a = s.map.elevation->grid();
  const HeightGrid& b = copy.map.elevation->grid();
  ASSERT_EQ(a.columns(), b.columns());
  for (std::size_t i = 0; i < a.columns(); i += 17) EXPECT_EQ(a.at(i, i % a.rows()), b.at(i, i % b.rows()));
  // A scenario without external files is copied unchanged.
  EXPECT_EQ(relocatable_scenario_text("x: 1\n", builtin_paper_mountain()), "x: 1\n");
}
