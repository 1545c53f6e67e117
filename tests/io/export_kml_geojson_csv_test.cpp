// KML and GeoJSON exports read back with real parsers (GDAL/OGR's KML and LIBKML
// drivers, the GeoJSON driver, nlohmann::json), the geodetic CSV and the dispatcher.
// Tolerances: KML (9 decimals of a degree, altitude to the millimetre) 0.01 m; GeoJSON
// and CSV (full double precision) 1e-6 m.
#include <gtest/gtest.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "export_test_fixtures.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/geodetic_csv_export.hpp"
#include "uavplan/formats/geojson_export.hpp"
#include "uavplan/formats/kml_export.hpp"
#include "uavplan/formats/mission_export.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {
namespace {

using nlohmann::json;

struct DatasetCloser {
  void operator()(GDALDataset* ds) const noexcept { GDALClose(GDALDataset::ToHandle(ds)); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

Dataset open_vector(const std::filesystem::path& path, const char* driver) {
  GDALAllRegister();
  const char* drivers[] = {driver, nullptr};
  return Dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, nullptr, nullptr)));
}

/// Every feature of every layer by its name field, geometry cloned.
std::map<std::string, std::unique_ptr<OGRGeometry>> features_by_name(GDALDataset& ds) {
  std::map<std::string, std::unique_ptr<OGRGeometry>> out;
  for (OGRLayer* layer : ds.GetLayers()) {
    for (auto& feature : *layer) {
      int field = feature->GetFieldIndex("Name");
      if (field < 0) field = feature->GetFieldIndex("name");
      const std::string name = field >= 0 ? feature->GetFieldAsString(field) : "";
      OGRGeometry* g = feature->GetGeometryRef();
      out[name] = g ? std::unique_ptr<OGRGeometry>(g->clone()) : nullptr;
    }
  }
  return out;
}

/// The driver the test reads with is registered: a GDAL built without it fails the test
/// rather than letting a refusal to open anything pass for a refusal of bad XML.
::testing::AssertionResult driver_registered(const char* driver) {
  GDALAllRegister();
  if (GetGDALDriverManager()->GetDriverByName(driver) != nullptr) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "this GDAL has no " << driver << " driver (ogrinfo --formats)";
}

Vec3 local_of(const LocalGeodeticFrame& frame, const OGRPoint& p) {
  return frame.to_local({p.getY(), p.getX(), p.getZ()});
}

ExportedMission fixture_mission() { return make_mission(test::export_scenario(), test::export_waypoints()); }

class ExportKml : public ::testing::TestWithParam<const char*> {};

TEST_P(ExportKml, ParsesBackWithTrajectoryPointsAndZones) {
  const ExportedMission mission = fixture_mission();
  ASSERT_TRUE(driver_registered(GetParam()));
  const test::ScratchDirectory dir(std::string("kml_") + GetParam());
  write_kml(dir / "m.kml", mission);
  const Dataset ds = open_vector(dir / "m.kml", GetParam());
  ASSERT_NE(ds, nullptr) << "GDAL could not parse the KML with " << GetParam();
  const auto features = features_by_name(*ds);
  const LocalGeodeticFrame frame(mission.origin);

  ASSERT_TRUE(features.count("Trajectory"));
  const auto* line = features.at("Trajectory")->toLineString();
  // The line is the densified flyable path, starting and ending on the first and last
  // waypoint, every point of it at most the densification step from the next.
  ASSERT_EQ(static_cast<std::size_t>(line->getNumPoints()), mission.flyable.size());
  ASSERT_GT(mission.flyable.size(), mission.waypoints.size());
  for (int i = 0; i < line->getNumPoints(); ++i) {
    OGRPoint p;
    line->getPoint(i, &p);
    EXPECT_NEAR((local_of(frame, p) - mission.flyable[std::size_t(i)]).norm(), 0.0, 0.01);
  }
  EXPECT_LT((mission.flyable.front() - mission.waypoints.points.front()).norm(), 1e-6);
  EXPECT_LT((mission.flyable.back() - mission.waypoints.points.back()).norm(), 1e-6);
  ASSERT_TRUE(features.count("Start") && features.count("Goal"));
  EXPECT_NEAR((local_of(frame, *features.at("Start")->toPoint()) - mission.start).norm(), 0.0, 0.01);
  EXPECT_NEAR((local_of(frame, *features.at("Goal")->toPoint()) - mission.goal).norm(), 0.0, 0.01);

  // The escaped name comes back as written.
  ASSERT_TRUE(features.count("range & <danger>"));
  const auto* ground_zone = features.at("range & <danger>")->toPolygon();
  const OGRLinearRing* ring = ground_zone->getExteriorRing();
  ASSERT_EQ(ring->getNumPoints(), 5);  // closed
  for (int i = 0; i < ring->getNumPoints(); ++i) {
    OGRPoint p;
    ring->getPoint(i, &p);
    const Vec3 local = local_of(frame, p);
    EXPECT_TRUE(std::abs(local.x() - 10000.0) < 0.01 || std::abs(local.x() - 14000.0) < 0.01);
    // No ceiling: drawn kml_open_ceiling_margin_m above the highest point (3100.5 m).
    EXPECT_NEAR(local.z(), 3100.5 + kml_open_ceiling_margin_m, 0.01);
  }
  // A zone with a floor is a prism: floor, ceiling and one wall per edge.
  ASSERT_TRUE(features.count("banded circle"));
  const auto* prism = features.at("banded circle")->toGeometryCollection();
  ASSERT_EQ(prism->getNumGeometries(), 2 + circle_polygon_vertices);
  OGRPoint floor_point, top_point;
  prism->getGeometryRef(0)->toPolygon()->getExteriorRing()->getPoint(0, &floor_point);
  prism->getGeometryRef(1)->toPolygon()->getExteriorRing()->getPoint(0, &top_point);
  EXPECT_NEAR(local_of(frame, floor_point).z(), 1000.0, 0.01);
  EXPECT_NEAR(local_of(frame, top_point).z(), 3000.0, 0.01);
  EXPECT_NEAR((local_of(frame, floor_point).head<2>() - Vec2(25000.0, 15000.0)).norm(), 2500.0, 0.01);
  EXPECT_TRUE(features.count("closure"));
}

// Both drivers parse with expat, a strict XML parser: an unescaped '&' is refused, so the
// test above passing means the export is well-formed XML.
TEST_P(ExportKml, DriverRefusesMalformedXml) {
  ASSERT_TRUE(driver_registered(GetParam()));
  std::string kml = format_kml(fixture_mission());
  const test::ScratchDirectory dir(std::string("kml_bad_") + GetParam());
  {
    std::ofstream out(dir / "good.kml");
    out << kml;
  }
  // The same file before the damage opens: the refusal below is the XML's doing.
  ASSERT_NE(open_vector(dir / "good.kml", GetParam()), nullptr);
  const std::size_t start = kml.find("<name>Start</name>");
  ASSERT_NE(start, std::string::npos);
  kml.replace(start, 18, "<name>S & T</name>");
  {
    std::ofstream out(dir / "bad.kml");
    out << kml;
  }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const Dataset ds = open_vector(dir / "bad.kml", GetParam());
  CPLPopErrorHandler();
  EXPECT_EQ(ds, nullptr);
}

INSTANTIATE_TEST_SUITE_P(GdalDrivers, ExportKml, ::testing::Values("KML", "LIBKML"));

TEST(ExportKmlText, UsesAbsoluteAltitudeAndEscapesXml) {
  const std::string kml = format_kml(fixture_mission());
  EXPECT_NE(kml.find("<altitudeMode>absolute</altitudeMode>"), std::string::npos);
  EXPECT_EQ(kml.find("clampToGround"), std::string::npos);
  EXPECT_NE(kml.find("export &lt;test&gt; &amp; &quot;quotes&quot;"), std::string::npos);
  EXPECT_EQ(xml_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
}

TEST(ExportGeoJson, IsAnRfc7946FeatureCollection) {
  const ExportedMission mission = fixture_mission();
  const json doc = json::parse(format_geojson(mission));
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_FALSE(doc.contains("crs"));  // RFC 7946 removed it: WGS84 lon/lat only
  const LocalGeodeticFrame frame(mission.origin);
  std::map<std::string, const json*> by_kind_name;
  for (const json& f : doc["features"]) {
    EXPECT_EQ(f["type"], "Feature");
    by_kind_name[f["properties"]["kind"].get<std::string>() + ":" + f["properties"]["name"].get<std::string>()] = &f;
  }
  const json& line = (*by_kind_name.at("trajectory:" + mission.name))["geometry"];
  ASSERT_EQ(line["type"], "LineString");
  ASSERT_EQ(line["coordinates"].size(), mission.flyable.size());
  for (std::size_t i = 0; i < mission.flyable.size(); ++i) {
    const json& c = line["coordinates"][i];
    ASSERT_EQ(c.size(), 3u);  // [lon, lat, alt]
    const Vec3 back = frame.to_local({c[1].get<double>(), c[0].get<double>(), c[2].get<double>()});
    EXPECT_NEAR((back - mission.flyable[i]).norm(), 0.0, 1e-6) << i;
    if (i > 0) { EXPECT_LE((mission.flyable[i] - mission.flyable[i - 1]).norm(), flyable_step_m + 1e-6); }
  }
  const json& start = (*by_kind_name.at("start:Start"))["geometry"]["coordinates"];
  EXPECT_NEAR(
      (frame.to_local({start[1].get<double>(), start[0].get<double>(), start[2].get<double>()}) - mission.start).norm(),
      0.0, 1e-6);

  int zones = 0;
  for (const json& f : doc["features"]) {
    if (f["properties"]["kind"] != "no_fly_zone") continue;
    ++zones;
    ASSERT_EQ(f["geometry"]["type"], "Polygon");
    const json& ring = f["geometry"]["coordinates"][0];
    EXPECT_EQ(ring.front(), ring.back());  // closed
    double twice_area = 0.0;               // counter-clockwise (right-hand rule)
    for (std::size_t k = 0; k + 1 < ring.size(); ++k)
      twice_area += ring[k][0].get<double>() * ring[k + 1][1].get<double>() -
                    ring[k + 1][0].get<double>() * ring[k][1].get<double>();
    EXPECT_GT(twice_area, 0.0) << f["properties"]["name"];
    if (f["properties"]["shape"] == "circle") {
      EXPECT_EQ(ring.size(), std::size_t(circle_polygon_vertices) + 1);
      const Vec3 v = frame.to_local({ring[0][1].get<double>(), ring[0][0].get<double>(), 0.0});
      const Vec2 centre = f["properties"]["name"] == "closure" ? Vec2(30000, 5000) : Vec2(25000, 15000);
      EXPECT_NEAR((v.head<2>() - centre).norm(), f["properties"]["radius_m"].get<double>(), 1e-6);
    }
  }
  EXPECT_EQ(zones, 3);
  const json& banded = (*by_kind_name.at("no_fly_zone:banded circle"))["properties"];
  EXPECT_DOUBLE_EQ(banded["floor_amsl_m"].get<double>(), 1000.0 + 1543.08);
  EXPECT_DOUBLE_EQ(banded["ceiling_amsl_m"].get<double>(), 3000.0 + 1543.08);
  const json& open = (*by_kind_name.at("no_fly_zone:closure"))["properties"];
  EXPECT_TRUE(open["floor_amsl_m"].is_null());
  EXPECT_TRUE(open["ceiling_amsl_m"].is_null());
  EXPECT_EQ(open["pop_up"], true);
  EXPECT_EQ(open["appear_time_s"], 120.0);
}

TEST(ExportGeoJson, GdalReadsIt) {
  const ExportedMission mission = fixture_mission();
  const test::ScratchDirectory dir("geojson_gdal");
  write_geojson(dir / "m.geojson", mission);
  const Dataset ds = open_vector(dir / "m.geojson", "GeoJSON");
  ASSERT_NE(ds, nullptr);
  ASSERT_EQ(ds->GetLayerCount(), 1);
  OGRLayer* layer = ds->GetLayer(0);
  EXPECT_EQ(layer->GetFeatureCount(), 3 + 3);
  std::map<std::string, int> kinds;
  for (auto& f : *layer) {
    const std::string kind = f->GetFieldAsString("kind");
    ++kinds[kind];
    const auto type = wkbFlatten(f->GetGeometryRef()->getGeometryType());
    if (kind == "trajectory") {
      EXPECT_EQ(type, wkbLineString);
      EXPECT_TRUE(f->GetGeometryRef()->Is3D());
    }
    if (kind == "no_fly_zone") { EXPECT_EQ(type, wkbPolygon); }
  }
  EXPECT_EQ(kinds["trajectory"], 1);
  EXPECT_EQ(kinds["start"], 1);
  EXPECT_EQ(kinds["goal"], 1);
  EXPECT_EQ(kinds["no_fly_zone"], 3);
}

TEST(ExportGeodeticCsv, AddsLatLonAltColumnsThatRoundTrip) {
  Trajectory waypoints = test::export_waypoints();
  waypoints.extra_columns = {"t"};
  for (std::size_t i = 0; i < waypoints.size(); ++i) waypoints.extra_values.push_back(10.0 * double(i));
  const ExportedMission mission = make_mission(test::export_scenario(), waypoints);
  const test::ScratchDirectory dir("csv");
  write_geodetic_csv(dir / "m.csv", mission);
  const Trajectory back = read_trajectory_csv(dir / "m.csv");
  ASSERT_EQ(back.extra_columns, (std::vector<std::string>{"t", "lat_deg", "lon_deg", "alt_amsl_m"}));
  const LocalGeodeticFrame frame(mission.origin);
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back.points[i], waypoints.points[i]);
    EXPECT_EQ(back.extra(i, 0), 10.0 * double(i));
    const Vec3 local = frame.to_local({back.extra(i, 1), back.extra(i, 2), back.extra(i, 3)});
    EXPECT_NEAR((local - waypoints.points[i]).norm(), 0.0, 1e-6);
  }
}

TEST(ExportDispatcher, FormatNamesAndAll) {
  EXPECT_EQ(parse_mission_format("qgc-plan"), MissionFormat::QgcPlan);
  EXPECT_EQ(parse_mission_formats({"all"}).size(), 5u);
  EXPECT_EQ(parse_mission_formats({"kml", "wpl", "kml"}),
            (std::vector<MissionFormat>{MissionFormat::Kml, MissionFormat::Wpl}));
  try {
    parse_mission_format("shapefile");
    FAIL() << "unknown format accepted";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "format"); }
  for (const MissionFormat f : all_mission_formats()) EXPECT_EQ(parse_mission_format(mission_format_name(f)), f);
}

TEST(ExportDispatcher, WritesEveryFileAndNoTemporaries) {
  const test::ScratchDirectory scratch("dispatch");
  const std::filesystem::path dir = scratch / "nested";
  const auto written = export_mission(test::export_scenario(), test::export_waypoints(), "all", dir);
  ASSERT_EQ(written.size(), 5u);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 5u);
  for (const auto& path : written) EXPECT_GT(std::filesystem::file_size(path), 100u) << path;
}

TEST(ExportDispatcher, RejectsAnEmptyTrajectoryAndWarnsAboutTheDefaultOrigin) {
  EXPECT_THROW(make_mission(test::export_scenario(), Trajectory{}), InputError);
  Scenario degenerate = test::export_scenario();
  degenerate.map.no_fly_zones[0].polygon.resize(2);
  EXPECT_THROW(make_mission(degenerate, test::export_waypoints()), InputError);
  Scenario no_origin = test::export_scenario();
  EXPECT_TRUE(default_origin_warning(no_origin).empty());
  no_origin.origin.reset();
  EXPECT_NE(default_origin_warning(no_origin).find("default origin"), std::string::npos);
  const ExportedMission mission = make_mission(no_origin, test::export_waypoints());
  EXPECT_TRUE(mission.origin_is_default);
  EXPECT_DOUBLE_EQ(mission.origin.latitude_deg, default_geo_origin().latitude_deg);
}

}  // namespace
}  // namespace uavplan
