#include "uavplan/geo/airspace_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

const std::filesystem::path nofly_dir = std::filesystem::path(UAVPLAN_SHARED_DATA_DIR) / "nofly";
const std::string source = "zones.geojson";

std::vector<AirspaceFeature> read_geojson(const std::string& text) {
  return read_airspace_text(text, AirspaceFormat::GeoJson, source);
}

std::vector<AirspaceFeature> read_kml(const std::string& text) {
  return read_airspace_text(text, AirspaceFormat::Kml, "zones.kml");
}

/// One feature named `name` with the given properties and geometry.
std::string feature_json(const std::string& name, const std::string& geometry,
                         const std::string& more_properties = "") {
  return R"({"type": "Feature", "properties": {"name": ")" + name + "\"" + more_properties + R"(}, "geometry": )" +
         geometry + "}";
}

std::string collection(const std::string& features) {
  return R"({"type": "FeatureCollection", "features": [)" + features + "]}";
}

std::string polygon(const std::string& rings) { return R"({"type": "Polygon", "coordinates": [)" + rings + "]}"; }

const std::string square = "[[24.0, 60.0], [24.1, 60.0], [24.1, 60.1], [24.0, 60.1], [24.0, 60.0]]";

/// The read must throw InputError naming the file, a field containing `field`, the
/// feature and a reason containing `reason`.
void expect_refused(const std::function<void()>& read, const std::string& file, const std::string& field,
                    const std::string& feature, const std::string& reason) {
  try {
    read();
    ADD_FAILURE() << "accepted, expected a refusal: " << reason;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("'" + feature + "'"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

void expect_geojson_refused(const std::string& text, const std::string& field, const std::string& feature,
                            const std::string& reason) {
  expect_refused([&] { read_geojson(text); }, source, field, feature, reason);
}

const AirspaceFeature* find_named(const std::vector<AirspaceFeature>& zones, const std::string& name) {
  const auto it = std::find_if(zones.begin(), zones.end(), [&](const AirspaceFeature& f) { return f.name == name; });
  return it == zones.end() ? nullptr : &*it;
}

// ---------------------------------------------------------------------------------------
// Real files

TEST(AirspaceFile, FinnishRestrictedAreasAreReadAsLatLonWithoutTheClosingVertex) {
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_airspace_file(nofly_dir / "finland_rajoitukset_restricted.geojson"));
  ASSERT_EQ(zones.size(), 51u);
  const AirspaceFeature& loviisa = zones.front();
  EXPECT_EQ(loviisa.name, "Loviisa");
  EXPECT_EQ(loviisa.field, "features[0]");
  ASSERT_EQ(loviisa.ring_lat_lon_deg.size(), 6u);  // 7 positions in the file
  EXPECT_DOUBLE_EQ(loviisa.ring_lat_lon_deg.front()[0], 60.407778);
  EXPECT_DOUBLE_EQ(loviisa.ring_lat_lon_deg.front()[1], 26.370833);
  EXPECT_NE(loviisa.ring_lat_lon_deg.back(), loviisa.ring_lat_lon_deg.front());
  EXPECT_FALSE(loviisa.lower);
  EXPECT_FALSE(loviisa.upper);
  EXPECT_EQ(loviisa.holes_ignored, 0u);
}

TEST(AirspaceFile, FinnishControlledAreasIncludeHelsinkiVantaa) {
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_airspace_file(nofly_dir / "finland_valvottu_controlled.geojson"));
  EXPECT_EQ(zones.size(), 28u);
  const AirspaceFeature* ctr = find_named(zones, "Helsinki-Vantaa CTR N");
  ASSERT_NE(ctr, nullptr);
  EXPECT_EQ(ctr->ring_lat_lon_deg.size(), 13u);  // 14 positions in the file
}

TEST(AirspaceFile, QGroundControlKmlPolygonHasFourVertices) {
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_airspace_file(nofly_dir / "qgc_PolygonGood.kml"));
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_EQ(zones[0].name, "Untitled Polygon");
  EXPECT_EQ(zones[0].field, "Placemark[0]");
  ASSERT_EQ(zones[0].ring_lat_lon_deg.size(), 4u);
  for (const auto& v : zones[0].ring_lat_lon_deg) {
    EXPECT_NEAR(v[0], 47.66, 0.01);
    EXPECT_NEAR(v[1], -122.105, 0.01);
  }
  EXPECT_FALSE(zones[0].lower);
  EXPECT_FALSE(zones[0].upper);
}

// ---------------------------------------------------------------------------------------
// GeoJSON shapes and properties

TEST(AirspaceFile, MultiPolygonPartsBecomeFeaturesOfTheirOwn) {
  const std::string far_square = "[[25.0, 61.0], [25.1, 61.0], [25.1, 61.1], [25.0, 61.1], [25.0, 61.0]]";
  const std::string text = collection(
      feature_json("Twin", R"({"type": "MultiPolygon", "coordinates": [[)" + square + "], [" + far_square + "]]}"));
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(text));
  ASSERT_EQ(zones.size(), 2u);
  EXPECT_EQ(zones[0].name, "Twin (part 1)");
  EXPECT_EQ(zones[1].name, "Twin (part 2)");
  EXPECT_EQ(zones[0].field, "features[0].geometry.coordinates[0]");
  EXPECT_EQ(zones[1].field, "features[0].geometry.coordinates[1]");
  ASSERT_EQ(zones[1].ring_lat_lon_deg.size(), 4u);
  EXPECT_EQ(zones[1].ring_lat_lon_deg[0][0], 61.0);
}

TEST(AirspaceFile, HoleIsCountedAndTheZoneKeptSolid) {
  const std::string hole = "[[24.04, 60.04], [24.04, 60.06], [24.06, 60.06], [24.06, 60.04], [24.04, 60.04]]";
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(collection(feature_json("Ring", polygon(square + "," + hole)))));
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_EQ(zones[0].holes_ignored, 1u);
  ASSERT_EQ(zones[0].ring_lat_lon_deg.size(), 4u);
  EXPECT_EQ(zones[0].ring_lat_lon_deg[2][0], 60.1);
}

TEST(AirspaceFile, Ed269LimitsInFeetAreConvertedToMetres) {
  const std::string props = R"(, "uomDimensions": "FT", "lowerLimit": 0, "lowerVerticalReference": "SFC",)"
                            R"( "upperLimit": 400, "upperVerticalReference": "AGL")";
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(collection(feature_json("Park", polygon(square), props))));
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_FALSE(zones[0].lower);  // the surface
  ASSERT_TRUE(zones[0].upper);
  EXPECT_DOUBLE_EQ(zones[0].upper->value_m, 121.92);
  EXPECT_EQ(zones[0].upper->reference, AirspaceLimit::Reference::Agl);
}

TEST(AirspaceFile, Ed269LimitsDefaultToMetresAmsl) {
  const std::string props = R"(, "lowerLimit": 150, "upperLimit": 1500)";
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(collection(feature_json("TMA", polygon(square), props))));
  ASSERT_EQ(zones.size(), 1u);
  ASSERT_TRUE(zones[0].lower && zones[0].upper);
  EXPECT_EQ(zones[0].lower->value_m, 150.0);
  EXPECT_EQ(zones[0].lower->reference, AirspaceLimit::Reference::Amsl);
  EXPECT_EQ(zones[0].upper->value_m, 1500.0);
}

TEST(AirspaceFile, SimpleFloorAndCeilingInMetres) {
  const std::string props = R"(, "floor_m": 100, "ceiling_m": 300, "ceiling_reference": "AGL")";
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(collection(feature_json("Band", polygon(square), props))));
  ASSERT_EQ(zones.size(), 1u);
  ASSERT_TRUE(zones[0].lower && zones[0].upper);
  EXPECT_EQ(zones[0].lower->value_m, 100.0);
  EXPECT_EQ(zones[0].lower->reference, AirspaceLimit::Reference::Amsl);
  EXPECT_EQ(zones[0].upper->value_m, 300.0);
  EXPECT_EQ(zones[0].upper->reference, AirspaceLimit::Reference::Agl);
}

TEST(AirspaceFile, BareGeometryAndSingleFeatureAreAccepted) {
  std::vector<AirspaceFeature> bare;
  ASSERT_NO_THROW(bare = read_geojson(polygon(square)));
  ASSERT_EQ(bare.size(), 1u);
  EXPECT_EQ(bare[0].name, "feature 0");
  std::vector<AirspaceFeature> single;
  ASSERT_NO_THROW(single = read_geojson(feature_json("Alone", polygon(square))));
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].name, "Alone");
}

TEST(AirspaceFile, NamesFallBackThroughIdToTheIndex) {
  const std::string text =
      collection(R"({"type": "Feature", "properties": {"id": 42}, "geometry": )" + polygon(square) + "}," +
                 R"({"type": "Feature", "id": "EFR1", "properties": null, "geometry": )" + polygon(square) + "}," +
                 R"({"type": "Feature", "properties": {"title": "Park"}, "geometry": )" + polygon(square) + "}," +
                 R"({"type": "Feature", "properties": {}, "geometry": )" + polygon(square) + "}");
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(text));
  ASSERT_EQ(zones.size(), 4u);
  EXPECT_EQ(zones[0].name, "42");
  EXPECT_EQ(zones[1].name, "EFR1");
  EXPECT_EQ(zones[2].name, "Park");
  EXPECT_EQ(zones[3].name, "feature 3");
}

TEST(AirspaceFile, PointsLinesAndNullGeometriesAreSkipped) {
  const std::string text =
      collection(feature_json("Mast", R"({"type": "Point", "coordinates": [24.0, 60.0]})") + "," +
                 feature_json("Wire", R"({"type": "LineString", "coordinates": [[24, 60], [25, 61]]})") + "," +
                 feature_json("Nowhere", "null") + "," + feature_json("Zone", polygon(square)));
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_geojson(text));
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_EQ(zones[0].name, "Zone");
  EXPECT_EQ(zones[0].field, "features[3]");
}

// ---------------------------------------------------------------------------------------
// KML shapes

TEST(AirspaceFile, KmlPlacemarksInNestedFoldersWithNamespacesAndMultiGeometry) {
  const std::string text = R"(<?xml version="1.0"?>
<kml:kml xmlns:kml="http://www.opengis.net/kml/2.2"><kml:Document><kml:Folder><kml:Folder>
  <kml:Placemark><kml:name> Open square </kml:name><kml:Polygon><kml:outerBoundaryIs><kml:LinearRing>
    <kml:coordinates>24.0,60.0 24.1,60.0,5 24.1,60.1 24.0,60.1</kml:coordinates>
  </kml:LinearRing></kml:outerBoundaryIs>
  <kml:innerBoundaryIs><kml:LinearRing><kml:coordinates>24.04,60.04 24.04,60.06 24.06,60.06 24.04,60.04</kml:coordinates></kml:LinearRing></kml:innerBoundaryIs>
  </kml:Polygon></kml:Placemark>
</kml:Folder></kml:Folder>
<kml:Placemark><kml:MultiGeometry><kml:Point><kml:coordinates>24,60</kml:coordinates></kml:Point>
  <kml:Polygon><kml:outerBoundaryIs><kml:LinearRing><kml:coordinates>25,61 25.1,61 25.1,61.1 25,61</kml:coordinates></kml:LinearRing></kml:outerBoundaryIs></kml:Polygon>
  <kml:MultiGeometry><kml:Polygon><kml:outerBoundaryIs><kml:LinearRing><kml:coordinates>26,62 26.1,62 26.1,62.1 26,62</kml:coordinates></kml:LinearRing></kml:outerBoundaryIs></kml:Polygon></kml:MultiGeometry>
</kml:MultiGeometry></kml:Placemark>
</kml:Document></kml:kml>)";
  std::vector<AirspaceFeature> zones;
  ASSERT_NO_THROW(zones = read_kml(text));
  ASSERT_EQ(zones.size(), 3u);
  EXPECT_EQ(zones[0].name, "Open square");
  EXPECT_EQ(zones[0].field, "Placemark[0]");
  EXPECT_EQ(zones[0].ring_lat_lon_deg.size(), 4u);  // the open ring closed, not shortened
  EXPECT_EQ(zones[0].holes_ignored, 1u);
  EXPECT_EQ(zones[1].name, "feature 1 (part 1)");
  EXPECT_EQ(zones[1].field, "Placemark[1].MultiGeometry.Polygon[0]");
  EXPECT_EQ(zones[1].ring_lat_lon_deg.size(), 3u);
  EXPECT_EQ(zones[2].name, "feature 1 (part 2)");
  EXPECT_EQ(zones[2].ring_lat_lon_deg[0][0], 62.0);
}

// ---------------------------------------------------------------------------------------
// Refusals: each names the file, the feature's field, the feature and the reason

TEST(AirspaceFile, RefusesSelfIntersectingRing) {
  const std::string bow_tie = "[[24.0, 60.0], [24.1, 60.1], [24.1, 60.0], [24.0, 60.1], [24.0, 60.0]]";
  expect_geojson_refused(
      collection(feature_json("Square", polygon(square)) + "," + feature_json("Bowtie", polygon(bow_tie))),
      "features[1].geometry.coordinates[0]", "Bowtie", "crosses itself");
  // Where, by map/polygon's first_self_crossing: the rule the scenario loader applies too.
  expect_geojson_refused(collection(feature_json("Bowtie", polygon(bow_tie))), "features[0].geometry.coordinates[0]",
                         "Bowtie",
                         "edge (lat 60, lon 24)-(lat 60.1, lon 24.1) meets edge (lat 60, lon 24.1)-(lat "
                         "60.1, lon 24) at (lat 60.05, lon 24.05)");
  // A figure eight whose loops only touch at one vertex is refused too.
  const std::string eight =
      "[[24.0, 60.0], [24.2, 60.0], [24.1, 60.1], [24.2, 60.2], [24.0, 60.2], [24.1, 60.1], [24.0, "
      "60.0]]";
  expect_geojson_refused(collection(feature_json("Eight", polygon(eight))), "features[0].geometry.coordinates[0]",
                         "Eight", "crosses itself");
}

TEST(AirspaceFile, RefusesRingThatFoldsBackOnItself) {
  const std::string spike =
      "[[24.0, 60.0], [24.1, 60.0], [24.1, 60.1], [24.1, 60.05], [24.1, 60.2], [24.0, 60.1], "
      "[24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("Spike", polygon(spike))), "features[0].geometry.coordinates[0]",
                         "Spike", "crosses itself");
}

TEST(AirspaceFile, RefusesOpenGeoJsonRing) {
  const std::string open = "[[24.0, 60.0], [24.1, 60.0], [24.1, 60.1], [24.0, 60.1]]";
  expect_geojson_refused(collection(feature_json("Open", polygon(open))), "features[0].geometry.coordinates[0]", "Open",
                         "not closed");
}

TEST(AirspaceFile, RefusesLongitudeBeyond180) {
  const std::string ring = "[[24.0, 60.0], [190, 60.0], [24.1, 60.1], [24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("East", polygon(ring))), "features[0].geometry.coordinates[0][1]",
                         "East", "longitude 190 is outside [-180, 180]");
}

TEST(AirspaceFile, RefusesLatitudeBelowMinus90) {
  const std::string ring = "[[24.0, 60.0], [24.1, -91], [24.1, 60.1], [24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("South", polygon(ring))), "features[0].geometry.coordinates[0][1]",
                         "South", "latitude -91 is outside [-90, 90]");
}

TEST(AirspaceFile, RefusesTextCoordinate) {
  const std::string ring = R"([[24.0, 60.0], [24.1, "60.0"], [24.1, 60.1], [24.0, 60.0]])";
  expect_geojson_refused(collection(feature_json("Quoted", polygon(ring))), "features[0].geometry.coordinates[0][1][1]",
                         "Quoted", "must be numbers");
}

TEST(AirspaceFile, RefusesRingWithFewerThanThreeDistinctVertices) {
  const std::string ring = "[[24.0, 60.0], [24.1, 60.0], [24.1, 60.0], [24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("Sliver", polygon(ring))), "features[0].geometry.coordinates[0]",
                         "Sliver", "fewer than 3");
}

TEST(AirspaceFile, RefusesZeroAreaRing) {
  const std::string ring = "[[24.0, 60.0], [24.1, 60.1], [24.2, 60.2], [24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("Line", polygon(ring))), "features[0].geometry.coordinates[0]", "Line",
                         "zero area");
}

TEST(AirspaceFile, RefusesRingBeyondTheVertexCap) {
  std::string ring = "[";
  for (int i = 0; i <= 10'000; ++i) ring += "[24.0, " + std::to_string(60.0 + i * 1e-5) + "],";
  ring += "[25.0, 60.0], [24.0, 60.0]]";
  expect_geojson_refused(collection(feature_json("Huge", polygon(ring))), "features[0].geometry.coordinates[0]", "Huge",
                         "more than the limit");
}

TEST(AirspaceFile, RefusesLowerLimitNotBelowUpper) {
  const std::string props = R"(, "floor_m": 300, "ceiling_m": 300)";
  expect_geojson_refused(collection(feature_json("Flat", polygon(square), props)), "features[0].properties", "Flat",
                         "not below the upper limit");
}

TEST(AirspaceFile, RefusesWgs84EllipsoidReference) {
  const std::string props = R"(, "upperLimit": 500, "upperVerticalReference": "WGS84")";
  expect_geojson_refused(collection(feature_json("Ellipsoid", polygon(square), props)),
                         "features[0].properties.upperVerticalReference", "Ellipsoid", "WGS84");
}

TEST(AirspaceFile, RefusesUnknownUnitAndBothLimitForms) {
  expect_geojson_refused(
      collection(feature_json("Miles", polygon(square), R"(, "uomDimensions": "NM", "upperLimit": 1)")),
      "features[0].properties.uomDimensions", "Miles", "\"M\" or \"FT\"");
  expect_geojson_refused(collection(feature_json("Both", polygon(square), R"(, "floor_m": 1, "lowerLimit": 1)")),
                         "features[0].properties.floor_m", "Both", "use one form");
}

TEST(AirspaceFile, RefusesGeometryCollection) {
  const std::string g = R"({"type": "GeometryCollection", "geometries": []})";
  expect_geojson_refused(collection(feature_json("Mixed", g)), "features[0].geometry.type", "Mixed",
                         "GeometryCollection is not supported");
}

TEST(AirspaceFile, RefusesMalformedJsonWithItsPosition) {
  try {
    read_geojson("{\"type\": \"FeatureCollection\",\n \"features\": [}");
    ADD_FAILURE() << "malformed JSON accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), source);
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("line 2"), std::string::npos) << e.what();
  }
}

TEST(AirspaceFile, RefusesMalformedXmlWithItsPosition) {
  try {
    read_kml("<kml>\n<Document>\n<Placemark></Document>\n</kml>");
    ADD_FAILURE() << "malformed XML accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "zones.kml");
    EXPECT_NE(e.reason().find("not valid XML"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("Line"), std::string::npos) << e.what();
  }
}

TEST(AirspaceFile, RefusesKmlWithBadCoordinates) {
  const std::string text =
      "<kml><Placemark><name>Far</name><Polygon><outerBoundaryIs><LinearRing><coordinates>"
      "24,60 24.1,60 24.1,95 24,60</coordinates></LinearRing></outerBoundaryIs></Polygon>"
      "</Placemark></kml>";
  expect_refused([&] { read_kml(text); }, "zones.kml", "Placemark[0].Polygon.outerBoundaryIs.LinearRing.coordinates",
                 "Far", "latitude 95 is outside");
  const std::string words =
      "<kml><Placemark><name>Words</name><Polygon><outerBoundaryIs><LinearRing><coordinates>"
      "24,60 24.1,north 24.1,60.1</coordinates></LinearRing></outerBoundaryIs></Polygon>"
      "</Placemark></kml>";
  expect_refused([&] { read_kml(words); }, "zones.kml", "Placemark[0]", "Words", "'24.1,north' is not lon,lat[,alt]");
}

TEST(AirspaceFile, RefusesLatin1Text) {
  try {
    read_kml("<kml><Placemark><name>P\xe4ij\xe4nne</name></Placemark></kml>");
    ADD_FAILURE() << "Latin-1 text accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "zones.kml");
    EXPECT_NE(e.reason().find("not valid UTF-8 (byte 23)"), std::string::npos) << e.what();
  }
}

TEST(AirspaceFile, RefusesWrongExtension) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "uavplan_airspace_test_extension";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "zones.txt";
  std::ofstream(file) << polygon(square);
  try {
    read_airspace_file(file);
    ADD_FAILURE() << "a .txt file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(e.reason().find("'.txt'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_EQ(airspace_format_of("a/B.GeoJSON"), AirspaceFormat::GeoJson);
  EXPECT_EQ(airspace_format_of("zones.json"), AirspaceFormat::GeoJson);
  EXPECT_EQ(airspace_format_of("zones.kml"), AirspaceFormat::Kml);
  EXPECT_THROW(airspace_format_of("zones.kmz"), InputError);
}

}  // namespace
}  // namespace uavplan
