// Geographic scenarios (issue 9): WGS84 positions, heights above ground, airspace files in
// the map and as pop-up events, and copies of a scenario that still find its files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/lon_lat_polygon.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "uavplan/core/input_error.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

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
         "    - file: " +
         (shared / "nofly/finland_valvottu_controlled.geojson").string() +
         "\n"
         "    - file: " +
         (shared / "nofly/finland_rajoitukset_restricted.geojson").string() +
         "\n"
         "vehicle: {ceiling: {reference: above_datum, value_m: 1000}}\n"
         "start: " +
         start +
         "\n"
         "goal: {latitude_deg: 60.10, longitude_deg: 24.60, altitude_m: 300}\n";
}

}  // namespace

TEST(GeographicScenario, FinnishZonesAreLoadedAndOutsideOnesSkippedWithANote) {
  const Scenario s =
      load_scenario_text(finnish_scene("{latitude_deg: 60.10, longitude_deg: 25.30, altitude_m: 300}"), "finland.yaml");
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
      "  elevation: {file: " +
      (shared / "dem/N00E010.hgt").string() +
      "}\n"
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
  // ... and a note says how high above the raster's own surface that is (issue 29): the
  // tile's bilinear value there, by the test's own reading of the big-endian samples.
  std::ifstream in(shared / "dem/N00E010.hgt", std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(b.size(), 1201u * 1201u * 2u);
  const auto sample = [&](int r, int c) {
    const std::size_t k = std::size_t(r) * 1201 + std::size_t(c);
    return double(std::int16_t((b[2 * k] << 8) | b[2 * k + 1]));
  };
  const double r = (1.0 - 0.545) * 1200.0, c = (10.131 - 10.0) * 1200.0;
  const int r0 = int(r), c0 = int(c);
  const double fr = r - r0, fc = c - c0;
  const double raw = (sample(r0, c0) * (1 - fc) + sample(r0, c0 + 1) * fc) * (1 - fr) +
                     (sample(r0 + 1, c0) * (1 - fc) + sample(r0 + 1, c0 + 1) * fc) * fr;
  std::ostringstream above, ground;
  above.precision(10), ground.precision(10);
  above << std::round((s.start.z() - raw) * 10.0) / 10.0;
  ground << std::round(raw * 10.0) / 10.0;
  bool noted = false;
  for (const std::string& note : s.notes) {
    noted = noted || (note.starts_with("start: 100 m above the planning ground") &&
                      note.find(above.str() + " m above the raster's own ground there (" + ground.str() + " m") !=
                          std::string::npos);
  }
  EXPECT_TRUE(noted) << "no note on the start's height above the raster (" << above.str() << " m over " << ground.str()
                     << " m)";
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
      "  elevation: {file: " +
      (shared / "dem/N00E010.hgt").string() +
      "}\n"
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
  // The floor over the low ground (issue 29), the ceiling over the high envelope: every
  // point of them under the zone's box.
  double lowest = 1e9, highest = -1e9;
  for (double y = box.y_min_m; y <= box.y_max_m; y += 45.0)
    for (double x = box.x_min_m; x <= box.x_max_m; x += 45.0) {
      lowest = std::min(lowest, map.low_ground_height_m(x, y));
      highest = std::max(highest, s.map.elevation->high_grid().bilinear(x, y));
    }
  EXPECT_LE(z.floor_m, lowest + 30.0 + 1e-6);
  EXPECT_GE(z.ceiling_m, highest + 120.0 - 1e-6);
  EXPECT_LT(lowest, low - 10.0) << "the low ground is well below the planning ground here";
}

TEST(GeographicScenario, AirspaceHeightsAboveAnalyticGroundHoldTheFormula) {
  // An airspace file's limits above ground over eqs. 8-9 (a hill and a ripple of base
  // terrain): the floor at or below the formula's lowest under the zone plus the limit, the
  // ceiling at or above its highest, swept here every 5 m with the test's own arithmetic.
  const fs::path dir = fs::temp_directory_path() / ("uavplan-geo-analytic-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "zone.geojson")
      << R"({"type": "Feature", "properties": {"name": "hill zone", "lowerLimit": 50, "lowerVerticalReference": "AGL",
             "upperLimit": 200, "upperVerticalReference": "AGL"},
             "geometry": {"type": "Polygon", "coordinates": [[[10.493, 0.4935], [10.507, 0.4935], [10.507, 0.5065],
             [10.493, 0.5065], [10.493, 0.4935]]]}})";
  const std::string text =
      "geo_origin: {latitude_deg: 0.5, longitude_deg: 10.5, altitude_m: 0}\n"
      "map:\n"
      "  bounds: {x_min_m: -5000, x_max_m: 5000, y_min_m: -5000, y_max_m: 5000}\n"
      "  resolution_m: 100\n"
      "  base_terrain: {a: 0.3, b: 0.5, c: 0.2, d: 1.5, e: 0.4, f: 0.3, g: 2.0, scale_m: 40, offset: 2}\n"
      "  peaks: [{name: hill, x_m: 130, y_m: -70, height_m: 600, x_decay_m: 350, y_decay_m: 500}]\n"
      "  airspace: [{file: zone.geojson}]\n"
      "vehicle: {ceiling: {reference: above_datum, value_m: 2000}}\n"
      "start: {x_m: -4500, y_m: -4500, z_m: 400}\n"
      "goal: {x_m: 4500, y_m: 4500, z_m: 1200}\n";
  const Scenario s = load_scenario_text(text, "analytic-band.yaml", dir);
  fs::remove_all(dir);
  ASSERT_EQ(s.map.no_fly_zones.size(), 1u);
  const NoFlyZone& z = s.map.no_fly_zones[0];
  const auto formula = [](double x_m, double y_m) {
    const double x = x_m / 1000.0, y = y_m / 1000.0, r = std::sqrt(x * x + y * y);
    const double z1 = 40.0 * (std::sin(y + 0.3) + 0.5 * std::sin(x) + 0.2 * std::cos(1.5 * r) + 0.4 * std::cos(y) +
                              0.3 * std::sin(2.0 * r) + 2.0);
    const double u = (x_m - 130.0) / 350.0, v = (y_m + 70.0) / 500.0;
    return std::max(z1, 600.0 * std::exp(-u * u - v * v));
  };
  const MapBounds box = z.footprint_bounds();
  double low = 1e9, high = -1e9;
  for (double y = box.y_min_m; y <= box.y_max_m; y += 5.0)
    for (double x = box.x_min_m; x <= box.x_max_m; x += 5.0) {
      low = std::min(low, formula(x, y));
      high = std::max(high, formula(x, y));
    }
  ASSERT_GT(high - low, 300.0) << "the zone should lie over the hill";
  EXPECT_LE(z.floor_m, low + 50.0);
  EXPECT_GE(z.ceiling_m, high + 200.0);
  // Not far off: within a few cells' relief of the formula's own extremes.
  EXPECT_GT(z.floor_m, low + 50.0 - 150.0);
  EXPECT_LT(z.ceiling_m, high + 200.0 + 50.0);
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
                   "elevation: {file: x.tif}}\nstart: {x_m: 100, y_m: 100, z_m: 100}\n" +
                       goal,
                   "map.elevation")
                .find("needs geo_origin"),
            std::string::npos);
  const std::string origin = "geo_origin: {latitude_deg: 0.5, longitude_deg: 10.5}\n";
  EXPECT_NE(reason(origin +
                       "map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, resolution_m: 50, "
                       "peaks: [{x_m: 1, y_m: 1, height_m: 5, x_decay_m: 9, y_decay_m: 9}], elevation: {file: " +
                       (shared / "dem/N00E010.hgt").string() + "}}\nstart: {x_m: 100, y_m: 100, z_m: 900}\n" + goal,
                   "map.elevation")
                .find("not both"),
            std::string::npos);
  EXPECT_NE(reason(origin + map +
                       "start: {latitude_deg: 0.5, longitude_deg: 10.5, altitude_m: 100, "
                       "altitude_reference: wgs84}\n" +
                       goal,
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
