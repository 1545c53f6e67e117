#include "uavplan/scenario_io/scenario_with_events.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/circle_zone.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Values no short decimal writes exactly, so a rounded write would not read back.
std::vector<PopUpEvent> awkward_events() {
  PopUpEvent threat;
  threat.name = "threat: with a colon";
  threat.appear_time_s = 0.1 + 0.2;
  threat.detection = PopUpEvent::Detection::Sensor;
  threat.threat = Threat{"t", 1234.5678901234567, 987.65432109876543, 1.0 / 3.0, 1.0, 0.3, 0.7, 2.0};
  PopUpEvent circle;
  circle.name = "circle";
  circle.appear_time_s = 150.0;
  circle.detection = PopUpEvent::Detection::Broadcast;
  NoFlyZone c = test_support::circle_zone("c", 4000.0 / 3.0, 2000.0 / 7.0, 350.125);
  c.floor_m = 12.5;
  c.ceiling_m = 120.0 / 7.0 + 100.0;
  circle.no_fly_zone = c;
  PopUpEvent polygon = circle;
  polygon.name = "polygon";
  NoFlyZone p;
  p.name = "p";
  p.shape = NoFlyZone::Shape::Polygon;
  p.polygon = {Vec2(1000.0, 1000.0), Vec2(1500.0 + 1.0 / 3.0, 1000.0), Vec2(1200.0, 1400.0 / 3.0 + 1000.0)};
  polygon.no_fly_zone = p;
  return {threat, circle, polygon};
}

TEST(ScenarioWithEvents, ReadsBackAsTheScenarioWithOnlyItsEventsAndSeedChanged) {
  const std::filesystem::path file = std::filesystem::path(UAVPLAN_SOURCE_DIR) / "scenarios/paper-urban.yaml";
  const std::string text = slurp(file);
  const Scenario before = load_scenario_text(text, file.string());
  ASSERT_FALSE(before.events.empty());
  ASSERT_NE(before.seed, 12345u);
  const std::vector<PopUpEvent> events = awkward_events();
  const std::string out = scenario_text_with_events(text, file.string(), events, 12345, "line one\n\nline three");
  EXPECT_EQ(out.rfind("# line one\n#\n# line three\n", 0), 0u) << out.substr(0, 200);
  const Scenario after = load_scenario_text(out, "rewritten");
  EXPECT_EQ(after.seed, 12345u);
  EXPECT_EQ(after.name, before.name);
  EXPECT_TRUE(after.map == before.map);  // bounds, buildings, threats, zones: field by field
  EXPECT_EQ(after.start, before.start);
  EXPECT_EQ(after.goal, before.goal);
  EXPECT_EQ(after.vehicle.speed_mps, before.vehicle.speed_mps);
  EXPECT_EQ(after.vehicle.min_lateral_clearance_m, before.vehicle.min_lateral_clearance_m);
  EXPECT_EQ(after.vehicle.ceiling.value_m, before.vehicle.ceiling.value_m);
  EXPECT_EQ(after.cost.exposure, before.cost.exposure);
  ASSERT_EQ(after.events.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    const PopUpEvent& a = after.events[i];
    const PopUpEvent& e = events[i];
    EXPECT_EQ(a.name, e.name);
    EXPECT_EQ(a.appear_time_s, e.appear_time_s) << e.name;  // bit for bit
    EXPECT_EQ(a.detection, e.detection) << e.name;
    EXPECT_EQ(a.threat, e.threat) << e.name;
    EXPECT_EQ(a.no_fly_zone, e.no_fly_zone) << e.name;
  }
}

TEST(ScenarioWithEvents, NoEventsLeavesNoneAndTheDefaultsOfAZoneStayDefaults) {
  const std::string text = std::string(builtin_paper_mountain_yaml());
  const Scenario none = load_scenario_text(scenario_text_with_events(text, "built-in", {}, 3, ""), "rewritten");
  EXPECT_TRUE(none.events.empty());
  EXPECT_EQ(none.seed, 3u);
  // A zone from the ground to infinity (the defaults, which YAML has no number for).
  PopUpEvent e;
  e.name = "open";
  e.detection = PopUpEvent::Detection::Broadcast;
  const NoFlyZone z = test_support::circle_zone("", 25000.0, 15000.0, 2000.0);
  e.no_fly_zone = z;
  const Scenario open = load_scenario_text(scenario_text_with_events(text, "built-in", {&e, 1}, 3, ""), "rewritten");
  ASSERT_EQ(open.events.size(), 1u);
  ASSERT_TRUE(open.events[0].no_fly_zone.has_value());
  EXPECT_EQ(open.events[0].no_fly_zone->floor_m, z.floor_m);
  EXPECT_EQ(open.events[0].no_fly_zone->ceiling_m, z.ceiling_m);
}

TEST(ScenarioWithEvents, TextThatIsNotAScenarioIsAnInputErrorNamingItsSource) {
  for (const char* text : {"map: [unclosed", "- a list"}) {
    try {
      (void)scenario_text_with_events(text, "bad.yaml", {}, 1, "");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what(); }
  }
}

}  // namespace
}  // namespace uavplan
