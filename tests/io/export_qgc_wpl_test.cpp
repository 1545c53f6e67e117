// QGroundControl .plan and QGC WPL 110 exports: parsed back, checked against the real
// files in shared/data/missions for structure, coordinates compared with the waypoints.
// Tolerances: .plan (full double precision) 1e-6 m; WPL (8 decimals of a degree, about
// 1.1 mm, altitude 6 decimals) 0.01 m.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "export_test_fixtures.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/qgc_plan_export.hpp"
#include "uavplan/formats/qgc_plan_reader.hpp"
#include "uavplan/formats/wpl_export.hpp"
#include "uavplan/formats/wpl_reader.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {
namespace {

using nlohmann::json;

const std::filesystem::path missions = std::filesystem::path(UAVPLAN_SHARED_DATA_DIR) / "missions";

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::set<std::string> keys(const json& object) {
  std::set<std::string> out;
  for (const auto& [key, value] : object.items()) out.insert(key);
  return out;
}

// Same key set and, key by key, the same JSON kind (numbers of any kind count as one).
void expect_same_shape(const json& ours, const json& real, const std::string& where) {
  ASSERT_TRUE(ours.is_object()) << where;
  EXPECT_EQ(keys(ours), keys(real)) << where;
  for (const auto& [key, value] : real.items()) {
    if (!ours.contains(key)) continue;
    const json& mine = ours[key];
    if (value.is_number()) {
      EXPECT_TRUE(mine.is_number()) << where << "." << key;
    } else {
      EXPECT_EQ(mine.type(), value.type()) << where << "." << key;
    }
  }
}

ExportedMission fixture_mission() { return make_mission(test::export_scenario(), test::export_waypoints()); }

TEST(ExportQgcPlan, MatchesTheRealPlanStructure) {
  const json real = json::parse(slurp(missions / "mavsdk_qgroundcontrol_sample.plan"));
  const json ours = json::parse(format_qgc_plan(fixture_mission()));
  expect_same_shape(ours, real, "plan");
  expect_same_shape(ours["mission"], real["mission"], "mission");
  expect_same_shape(ours["geoFence"], real["geoFence"], "geoFence");
  expect_same_shape(ours["rallyPoints"], real["rallyPoints"], "rallyPoints");
  EXPECT_EQ(ours["fileType"], "Plan");
  EXPECT_EQ(ours["version"], 1);
  EXPECT_EQ(ours["mission"]["version"], 2);
  EXPECT_EQ(ours["geoFence"]["version"], 2);
  EXPECT_EQ(ours["mission"]["plannedHomePosition"].size(), 3u);

  // Every waypoint item has exactly the keys QGC writes for a NAV_WAYPOINT.
  const json* real_waypoint = nullptr;
  for (const json& item : real["mission"]["items"])
    if (item["command"] == 16) real_waypoint = &item;
  ASSERT_NE(real_waypoint, nullptr);
  ASSERT_EQ(ours["mission"]["items"].size(), test::export_waypoints().size());
  int jump_id = 1;
  for (const json& item : ours["mission"]["items"]) {
    expect_same_shape(item, *real_waypoint, "item");
    EXPECT_EQ(item["type"], "SimpleItem");
    EXPECT_EQ(item["command"], 16);
    EXPECT_EQ(item["frame"], 0);         // MAV_FRAME_GLOBAL: altitude AMSL
    EXPECT_EQ(item["AltitudeMode"], 2);  // QGC absolute
    EXPECT_EQ(item["doJumpId"], jump_id++);
    ASSERT_EQ(item["params"].size(), (*real_waypoint)["params"].size());
    EXPECT_TRUE(item["params"][3].is_null());
    EXPECT_EQ(item["Altitude"], item["params"][6]);
  }
}

TEST(ExportQgcPlan, CoordinatesConvertBackToTheWaypoints) {
  const ExportedMission mission = fixture_mission();
  const json plan = json::parse(format_qgc_plan(mission));
  const LocalGeodeticFrame frame(mission.origin);
  const auto& items = plan["mission"]["items"];
  ASSERT_FALSE(mission.waypoints.points.empty());
  ASSERT_EQ(items.size(), mission.waypoints.size());
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
    const json& p = items[i]["params"];
    const Vec3 back = frame.to_local({p[4].get<double>(), p[5].get<double>(), p[6].get<double>()});
    EXPECT_NEAR((back - mission.waypoints.points[i]).norm(), 0.0, 1e-6) << i;
  }
  const json& home = plan["mission"]["plannedHomePosition"];
  const Vec3 home_local = frame.to_local({home[0].get<double>(), home[1].get<double>(), home[2].get<double>()});
  EXPECT_NEAR((home_local - mission.waypoints.points.front()).norm(), 0.0, 1e-6);
  EXPECT_EQ(plan["mission"]["cruiseSpeed"], 42.0);
}

TEST(ExportQgcPlan, AcceptanceRadiusIsWhereTheFilletLeavesTheLeg) {
  // Own arithmetic: tangent length R tan(theta / 2) with R = V / (yaw rate x the planning
  // fraction) and theta the horizontal turn at the waypoint; the ends have no turn.
  const Scenario scenario = test::export_scenario();
  const ExportedMission mission = fixture_mission();
  const json plan = json::parse(format_qgc_plan(mission));
  const auto& items = plan["mission"]["items"];
  const auto& w = mission.waypoints.points;
  const double R =
      scenario.vehicle.speed_mps / (scenario.vehicle.max_yaw_rate_radps * scenario.vehicle.planning_rate_fraction);
  ASSERT_EQ(items.size(), w.size());
  int turning = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    double expected = min_acceptance_radius_m;
    if (i > 0 && i + 1 < w.size()) {
      const Vec2 u = horizontal(w[i]) - horizontal(w[i - 1]), v = horizontal(w[i + 1]) - horizontal(w[i]);
      const double theta = std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v)));
      expected = std::max(expected, R * std::tan(theta / 2));
      turning += theta > 1e-6;
    }
    EXPECT_NEAR(items[i]["params"][1].get<double>(), expected, 1e-6) << i;
  }
  EXPECT_GT(turning, 0);
  // The WPL file carries the same radius as p2 (its sixth field), after the home item.
  std::istringstream wpl(format_wpl(mission));
  std::string line;
  std::getline(wpl, line);  // header
  std::getline(wpl, line);  // home
  for (std::size_t i = 0; i < w.size(); ++i) {
    ASSERT_TRUE(std::getline(wpl, line));
    std::istringstream fields(line);
    std::string f;
    for (int k = 0; k < 6; ++k) std::getline(fields, f, '\t');
    EXPECT_NEAR(std::stod(f), items[i]["params"][1].get<double>(), 1e-5) << i;
  }
}

TEST(ExportQgcPlan, GeofenceHoldsEveryNoFlyZoneAsExclusion) {
  const ExportedMission mission = fixture_mission();
  const LocalGeodeticFrame frame(mission.origin);
  const QgcPlan plan = parse_qgc_plan(format_qgc_plan(mission), "ours.plan");
  // One static polygon; one static and one pop-up circle.
  ASSERT_EQ(plan.fence_polygons.size(), 1u);
  ASSERT_EQ(plan.fence_circles.size(), 2u);
  EXPECT_FALSE(plan.fence_polygons[0].inclusion);
  ASSERT_EQ(plan.fence_polygons[0].vertices.size(), 4u);
  for (const auto& v : plan.fence_polygons[0].vertices) {
    const Vec3 local = frame.to_local({v[0], v[1], 0.0});
    EXPECT_TRUE(std::abs(local.x() - 10000.0) < 1e-6 || std::abs(local.x() - 14000.0) < 1e-6);
    EXPECT_TRUE(std::abs(local.y() - 8000.0) < 1e-6 || std::abs(local.y() - 12000.0) < 1e-6);
  }
  const QgcGeofenceCircle& popup = plan.fence_circles[1];
  EXPECT_FALSE(popup.inclusion);
  EXPECT_DOUBLE_EQ(popup.radius_m, 1200.0);
  const Vec3 centre = frame.to_local({popup.latitude_deg, popup.longitude_deg, 0.0});
  EXPECT_NEAR(centre.x(), 30000.0, 1e-6);
  EXPECT_NEAR(centre.y(), 5000.0, 1e-6);
}

TEST(ExportQgcPlan, ReaderRoundTripsOurPlan) {
  const ExportedMission mission = fixture_mission();
  const test::ScratchDirectory dir("plan_round_trip");
  write_qgc_plan(dir / "m.plan", mission);
  const QgcPlan plan = read_qgc_plan(dir / "m.plan");
  ASSERT_EQ(plan.items.size(), mission.waypoints.size());
  EXPECT_EQ(plan.firmware_type, 12);
  EXPECT_EQ(plan.vehicle_type, 1);
  const LocalGeodeticFrame frame(mission.origin);
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const auto& item = plan.items[i];
    EXPECT_EQ(item.command, 16);
    EXPECT_EQ(item.frame, 0);
    EXPECT_TRUE(std::isnan(item.params[3]));
    const Vec3 back = frame.to_local({item.params[4], item.params[5], item.params[6]});
    EXPECT_NEAR((back - mission.waypoints.points[i]).norm(), 0.0, 1e-6);
  }
}

TEST(ExportQgcPlan, ReaderParsesTheRealPlans) {
  const QgcPlan sample = read_qgc_plan(missions / "mavsdk_qgroundcontrol_sample.plan");
  ASSERT_EQ(sample.items.size(), 6u);
  EXPECT_EQ(sample.items[0].command, 22);
  EXPECT_EQ(sample.items[0].frame, 3);
  EXPECT_DOUBLE_EQ(sample.items[0].params[0], 15.0);
  EXPECT_DOUBLE_EQ(sample.items[0].params[4], 47.3977507);
  EXPECT_DOUBLE_EQ(sample.items[0].params[5], 8.5456075);
  EXPECT_DOUBLE_EQ(sample.items[0].params[6], 50.0);
  EXPECT_EQ(sample.items[2].command, 2000);
  EXPECT_DOUBLE_EQ(sample.items[3].params[4], 47.39827377);
  EXPECT_EQ(sample.items[5].command, 20);
  EXPECT_NEAR(sample.planned_home.altitude_m, 488.931, 1e-3);

  // The survey's ComplexItem expands into its transect SimpleItems: 13 items in all.
  EXPECT_EQ(read_qgc_plan(missions / "mavsdk_qgroundcontrol_sample_with_survey.plan").items.size(), 13u);
  EXPECT_EQ(read_qgc_plan(missions / "mavsdk_qgroundcontrol_sample_with_digicam_control.plan").items.size(), 1u);
}

TEST(ExportQgcPlan, ReaderRejectsTheWrongOverallVersion) {
  try {
    read_qgc_plan(missions / "mavsdk_qgroundcontrol_sample_wrong_overall_version.plan");
    FAIL() << "version 42 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "version");
    EXPECT_NE(std::string(e.what()).find("42"), std::string::npos);
  }
}

TEST(ExportQgcPlan, ReaderRejectsBrokenPlansWithTheirField) {
  EXPECT_THROW(parse_qgc_plan("{", "x.plan"), InputError);
  EXPECT_THROW(parse_qgc_plan("[]", "x.plan"), InputError);
  EXPECT_THROW(parse_qgc_plan(R"({"fileType":"Mission","version":1})", "x.plan"), InputError);
  json plan = json::parse(format_qgc_plan(fixture_mission()));
  plan["mission"]["items"][1]["params"].erase(0);
  try {
    parse_qgc_plan(plan.dump(), "x.plan");
    FAIL() << "six params accepted";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "mission.items[1].params"); }
  EXPECT_THROW(read_qgc_plan("/nonexistent/none.plan"), InputError);
}

// Found by fuzzing (docs/robustness.md): ComplexItems nested 16,000 deep in a 1 MB plan
// overflowed the stack of the recursive reader. Deep nesting is now an InputError naming
// the list (1,000 levels, which the old reader accepted, are enough to show it); a few
// levels still read.
TEST(ExportQgcPlan, ReaderRefusesComplexItemsNestedTooDeep) {
  const auto nested = [](int depth) {
    std::string items;
    for (int k = 0; k < depth; ++k) items += R"([{"type":"ComplexItem","TransectStyleComplexItem":{"Items":)";
    items += "[]";
    for (int k = 0; k < depth; ++k) items += "}}]";
    return R"({"fileType":"Plan","version":1,"mission":{"version":2,"firmwareType":12,)"
           R"("vehicleType":2,"cruiseSpeed":15,"hoverSpeed":5,"plannedHomePosition":[1,2,3],)"
           R"("items":)" +
           items + "}}";
  };
  EXPECT_TRUE(parse_qgc_plan(nested(3), "x.plan").items.empty());
  try {
    parse_qgc_plan(nested(1000), "x.plan");
    FAIL() << "1,000 nested ComplexItems accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("nested"), std::string::npos) << e.what();
    EXPECT_EQ(e.field().rfind("mission.items[0].TransectStyleComplexItem.Items[0]", 0), 0u) << e.field();
  }
}

// --- QGC WPL 110 ---------------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::size_t tab_fields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), '\t')) + 1;
}

TEST(ExportWpl, MatchesTheRealWaypointFilesLayout) {
  const auto real = lines_of(slurp(missions / "qgc_MissionPlanner.waypoints.txt"));
  const auto ours = lines_of(format_wpl(fixture_mission()));
  ASSERT_FALSE(real.empty()) << "could not read " << (missions / "qgc_MissionPlanner.waypoints.txt");
  ASSERT_FALSE(ours.empty());
  EXPECT_EQ(ours.front(), real.front());
  EXPECT_EQ(ours.front(), "QGC WPL 110");
  for (std::size_t i = 1; i < real.size(); ++i) EXPECT_EQ(tab_fields(real[i]), 12u);
  ASSERT_EQ(ours.size(), test::export_waypoints().size() + 2);  // header + home + waypoints
  for (std::size_t i = 1; i < ours.size(); ++i) EXPECT_EQ(tab_fields(ours[i]), 12u) << ours[i];

  // Home at index 0 in frame 0 like the QGC file's, current = 1; waypoints cmd 16.
  const auto real_items = read_wpl(missions / "qgc_MissionPlanner.waypoints.txt");
  const auto items = parse_wpl(format_wpl(fixture_mission()), "ours.waypoints");
  ASSERT_FALSE(real_items.empty());
  ASSERT_FALSE(items.empty());
  EXPECT_EQ(items[0].seq, real_items[0].seq);
  EXPECT_EQ(items[0].current, real_items[0].current);
  EXPECT_EQ(items[0].frame, real_items[0].frame);
  EXPECT_EQ(items[0].command, real_items[0].command);
  for (std::size_t i = 1; i < items.size(); ++i) {
    EXPECT_EQ(items[i].current, 0);
    EXPECT_EQ(items[i].frame, 0);
    EXPECT_EQ(items[i].command, 16);
    EXPECT_EQ(items[i].auto_continue, 1);
  }
}

TEST(ExportWpl, CoordinatesConvertBackWithinACentimetre) {
  const ExportedMission mission = fixture_mission();
  const auto items = parse_wpl(format_wpl(mission), "ours.waypoints");
  ASSERT_FALSE(mission.waypoints.points.empty());
  ASSERT_EQ(items.size(), mission.waypoints.size() + 1);  // home + waypoints
  const LocalGeodeticFrame frame(mission.origin);
  auto local = [&frame](const WplItem& item) {
    return frame.to_local({item.params[4], item.params[5], item.params[6]});
  };
  EXPECT_NEAR((local(items[0]) - mission.waypoints.points.front()).norm(), 0.0, 0.01);
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i)
    EXPECT_NEAR((local(items[i + 1]) - mission.waypoints.points[i]).norm(), 0.0, 0.01) << i;
}

TEST(ExportWpl, ReaderReadsTheRealFiles) {
  // CRLF line ends, and a missing final newline.
  const auto qgc = read_wpl(missions / "qgc_MissionPlanner.waypoints.txt");
  ASSERT_EQ(qgc.size(), 15u);
  EXPECT_DOUBLE_EQ(qgc[0].params[4], 40.122269);
  EXPECT_DOUBLE_EQ(qgc[0].params[5], -105.170967);
  EXPECT_NEAR(qgc[0].params[6], 1543.08, 1e-3);
  EXPECT_EQ(qgc[7].command, 177);
  EXPECT_DOUBLE_EQ(qgc[7].params[1], -1.0);
  EXPECT_EQ(qgc[14].command, 21);
  const auto mavsdk = read_wpl(missions / "mavsdk_mission_planner_sample.txt");
  ASSERT_EQ(mavsdk.size(), 4u);
  EXPECT_EQ(mavsdk[3].command, 20);
  EXPECT_EQ(mavsdk[0].frame, 5);
}

TEST(ExportWpl, ReaderRejectsBrokenFilesWithTheLine) {
  EXPECT_THROW(parse_wpl("", "x"), InputError);
  EXPECT_THROW(parse_wpl("QGC WPL 100\n", "x"), InputError);
  try {
    parse_wpl("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\n", "x");
    FAIL() << "11 fields accepted";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "line 2"); }
  EXPECT_THROW(parse_wpl("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\tnorth\t2\t3\t1\n", "x"), InputError);
  EXPECT_THROW(parse_wpl("QGC WPL 110\n1\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\t1\n", "x"), InputError);
}

}  // namespace
}  // namespace uavplan
