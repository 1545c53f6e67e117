// Issue 34: a planning map whose floor is dilated where it is read (FloorBuild::on_demand)
// plans exactly as one dilated whole, waypoint for waypoint and J to the last bit, on the
// paper scenes, real-gabon and the Finnish corridor at 100 m. Both plans must succeed: a
// comparison of two failures would prove nothing.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/uavplan.hpp"

#include "../support/same_bits.hpp"

namespace uavplan {
namespace {

const std::string scenarios = std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario with_floor_build(Scenario s, FloorBuild how) {
  s.map.floor_build = how;
  return s;
}

using test_support::same_bits;

/// Plans the scenario on both floors and compares everything a plan reports.
void expect_same_plans(const Scenario& scenario, bool expect_lazy_somewhere) {
  const Mission whole(with_floor_build(scenario, FloorBuild::whole));
  const Mission lazy(with_floor_build(scenario, FloorBuild::on_demand));
  ASSERT_TRUE(whole.map().floor_dilated_everywhere());
  const PlanResult a = whole.plan();
  const PlanResult b = lazy.plan();
  ASSERT_TRUE(a.found()) << scenario.name << ": " << a.reason;
  ASSERT_TRUE(b.found()) << scenario.name << ": " << b.reason;
  // The lazy map really was lazy: the search and the judge read a corridor of it.
  if (expect_lazy_somewhere) { EXPECT_FALSE(lazy.map().floor_dilated_everywhere()) << scenario.name; }
  ASSERT_EQ(a.trajectory.points.size(), b.trajectory.points.size()) << scenario.name;
  for (std::size_t k = 0; k < a.trajectory.points.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(same_bits(a.trajectory.points[k][c], b.trajectory.points[k][c]))
          << scenario.name << " waypoint " << k << " coordinate " << c << ": " << a.trajectory.points[k][c] << " vs "
          << b.trajectory.points[k][c];
    }
  }
  EXPECT_TRUE(same_bits(a.cost.total, b.cost.total))
      << scenario.name << ": J " << a.cost.total << " vs " << b.cost.total;
  EXPECT_TRUE(same_bits(a.cost.length_m, b.cost.length_m)) << scenario.name;
  EXPECT_TRUE(same_bits(a.cost.exposure_m, b.cost.exposure_m)) << scenario.name;
  EXPECT_EQ(a.verdict.feasible(), b.verdict.feasible()) << scenario.name;
  EXPECT_TRUE(same_bits(a.verdict.min_clearance_m, b.verdict.min_clearance_m)) << scenario.name;
  EXPECT_EQ(a.verdict.violations.size(), b.verdict.violations.size()) << scenario.name;
  EXPECT_EQ(a.stats.nodes_expanded, b.stats.nodes_expanded) << scenario.name;
}

TEST(FloorBuildExactness, PaperScenesPlanTheSameOnAFloorDilatedWhereItIsRead) {
  for (const char* name : {"paper-mountain.yaml", "paper-urban.yaml"}) {
    expect_same_plans(load_scenario_file(scenarios + name), false);
  }
}

TEST(FloorBuildExactness, RealGabonPlansTheSameOnAFloorDilatedWhereItIsRead) {
  expect_same_plans(load_scenario_file(scenarios + "real-gabon.yaml"), false);
}

TEST(FloorBuildExactness, TheFinnishCorridorAt100mPlansTheSameOnAFloorDilatedWhereItIsRead) {
  std::string text = text_of(scenarios + "real-finland.yaml");
  const std::string::size_type at = text.find("\n  resolution_m: ");
  ASSERT_NE(at, std::string::npos);
  const std::string::size_type end = text.find('\n', at + 1);
  text.replace(at, end - at, "\n  resolution_m: 100");
  const Scenario s = load_scenario_text(text, "real-finland-100m.yaml", scenarios);
  ASSERT_EQ(s.map.resolution_m, 100.0);
  expect_same_plans(s, true);
}

/// Flies the scenario on a map fused and dilated whole and on one fused and dilated where
/// read: the same reference, detours, flown track, J and verdicts, and the flight's map
/// fused only where it was read.
void expect_same_flights(const Scenario& scenario) {
  const Mission whole(with_floor_build(scenario, FloorBuild::whole));
  const Mission lazy(with_floor_build(scenario, FloorBuild::on_demand));
  ASSERT_FALSE(whole.map().fused_tiles().has_value());
  ASSERT_TRUE(lazy.map().fused_tiles().has_value());
  const MissionRun a = whole.fly();
  const MissionRun b = lazy.fly();
  ASSERT_TRUE(a.flight.has_value() && b.flight.has_value()) << scenario.name;
  ASSERT_TRUE(a.success()) << scenario.name << ": " << a.flight->reason;
  ASSERT_TRUE(b.success()) << scenario.name << ": " << b.flight->reason;
  const SimulationResult& fa = *a.flight;
  const SimulationResult& fb = *b.flight;
  ASSERT_FALSE(fa.detections.empty()) << scenario.name << ": the pop-up was sensed";
  ASSERT_EQ(fa.detections.size(), fb.detections.size()) << scenario.name;
  ASSERT_EQ(fa.final_waypoints.size(), fb.final_waypoints.size()) << scenario.name;
  for (std::size_t k = 0; k < fa.final_waypoints.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(same_bits(fa.final_waypoints[k][c], fb.final_waypoints[k][c]))
          << scenario.name << " waypoint " << k << " coordinate " << c;
    }
  }
  ASSERT_EQ(fa.flown.points.size(), fb.flown.points.size()) << scenario.name;
  for (std::size_t k = 0; k < fa.flown.points.size(); ++k) {
    ASSERT_TRUE(same_bits(fa.flown.points[k].x(), fb.flown.points[k].x())) << scenario.name << " sample " << k;
    ASSERT_TRUE(same_bits(fa.flown.points[k].z(), fb.flown.points[k].z())) << scenario.name << " sample " << k;
  }
  EXPECT_TRUE(same_bits(fa.flown_cost.total, fb.flown_cost.total)) << scenario.name;
  EXPECT_TRUE(same_bits(fa.final_waypoints_cost.total, fb.final_waypoints_cost.total)) << scenario.name;
  EXPECT_EQ(fa.flown_verdict.violations.size(), fb.flown_verdict.violations.size()) << scenario.name;
  EXPECT_TRUE(same_bits(fa.flown_verdict.min_clearance_m, fb.flown_verdict.min_clearance_m)) << scenario.name;
  EXPECT_EQ(fa.final_waypoints_verdict.feasible(), fb.final_waypoints_verdict.feasible()) << scenario.name;
  // The flight's map took the pop-up where it was read, not over the whole map.
  ASSERT_TRUE(fb.final_map && fb.final_map->fused_tiles().has_value());
  EXPECT_GT(fb.final_map->fused_tiles()->filled, 0u) << scenario.name;
  EXPECT_LT(fb.final_map->fused_tiles()->filled, fb.final_map->fused_tiles()->total) << scenario.name;
}

TEST(FloorBuildExactness, PaperMountainFliesTheSameOnAMapFusedWhereItIsRead) {
  expect_same_flights(load_scenario_file(scenarios + "paper-mountain.yaml"));
}

/// The paper mountain stretched k times each way (relief, threats, start and goal), on
/// the same 100 m grid: k^2 times the nodes, the same search in the scaled frame.
Scenario stretched_mountain(double k) {
  Scenario s = load_scenario_file(scenarios + "paper-mountain.yaml");
  s.checked_map = nullptr;
  MapBounds& b = s.map.bounds;
  b = {b.x_min_m * k, b.x_max_m * k, b.y_min_m * k, b.y_max_m * k};
  s.map.horizontal_unit_m *= k;
  for (Peak& p : s.map.peaks) p.x_m *= k, p.y_m *= k, p.x_decay_m *= k, p.y_decay_m *= k;
  for (Threat& t : s.map.threats) t.x_m *= k, t.y_m *= k;
  for (PopUpEvent& e : s.events) {
    if (e.threat) e.threat->x_m *= k, e.threat->y_m *= k;
  }
  s.start.x() *= k, s.start.y() *= k, s.goal.x() *= k, s.goal.y() *= k;
  return s;
}

TEST(FloorBuildExactness, AStretchedMountainPlansTheSameOnAGroundSampledWhereItIsRead) {
  // 1501 x 901 nodes, past whole_floor_max_nodes: the automatic build samples the ground
  // where it is read.
  const Scenario s = stretched_mountain(3.0);
  ASSERT_TRUE(ground_sampled_where_read(s.map));
  expect_same_plans(s, true);
  const Mission lazy(with_floor_build(s, FloorBuild::automatic));
  ASSERT_TRUE(lazy.map().ground_tiles().has_value());
  EXPECT_EQ(lazy.map().ground_tiles()->filled, 0u);
  ASSERT_TRUE(lazy.plan().found());
  // The search and its judge read a part of the ground, not all of it.
  const auto tiles = *lazy.map().ground_tiles();
  EXPECT_GT(tiles.filled, 0u);
  EXPECT_LT(tiles.filled, tiles.total * 9 / 10) << tiles.filled << " of " << tiles.total;
}

TEST(FloorBuildExactness, AutomaticDilatesTheSmallMapsWholeAndTheLargeOnesWhereRead) {
  EXPECT_TRUE(Mission::builtin("paper-mountain").map().floor_dilated_everywhere());
  std::string text = text_of(scenarios + "real-finland.yaml");
  const std::string::size_type at = text.find("\n  resolution_m: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at + 1) - at, "\n  resolution_m: 150");
  const Scenario s = load_scenario_text(text, "real-finland-150m.yaml", scenarios);
  ASSERT_EQ(s.map.floor_build, FloorBuild::automatic);
  ASSERT_GT(HeightGrid::node_count(s.map.bounds, s.map.resolution_m), whole_floor_max_nodes);
  EXPECT_FALSE(Mission(s).map().floor_dilated_everywhere());
}

}  // namespace
}  // namespace uavplan
