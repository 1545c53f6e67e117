#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim_test_support.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/plan_repair.hpp"

namespace uavplan {
namespace {

using test::SidestepReplanner;

struct Scene {
  EquivalentDigitalMap map{test::flat_spec(), test::test_vehicle().certified_lateral_margin_m()};
  VehicleLimits vehicle = test::test_vehicle();
  CostWeights weights{};
};

std::size_t column(const Trajectory& t, std::string_view name) {
  const auto it = std::find(t.extra_columns.begin(), t.extra_columns.end(), name);
  return static_cast<std::size_t>(it - t.extra_columns.begin());
}

TEST(FlightSimulator, ADecisionsCountOfZeroIsRefusedNamingTheOption) {
  const Scene scene;
  auto refusal = [&scene](SimulationOptions o) -> std::string {
    try {
      const FlightSimulator sim(scene.map, scene.vehicle, scene.weights, o);
    } catch (const std::invalid_argument& e) { return e.what(); }
    return {};
  };
  SimulationOptions no_goals;
  no_goals.max_local_goal_tries = 0;
  EXPECT_NE(refusal(no_goals).find("max_local_goal_tries"), std::string::npos) << refusal(no_goals);
  SimulationOptions no_hold_goals;
  no_hold_goals.hold_local_goal_tries = 0;
  EXPECT_NE(refusal(no_hold_goals).find("hold_local_goal_tries"), std::string::npos) << refusal(no_hold_goals);
  SimulationOptions less_work_in_a_hold;
  less_work_in_a_hold.hold_work_scale = 0.5;
  EXPECT_NE(refusal(less_work_in_a_hold).find("hold_work_scale"), std::string::npos) << refusal(less_work_in_a_hold);
  SimulationOptions no_hold_expansions;
  no_hold_expansions.hold_search_expansions = 0;
  EXPECT_NE(refusal(no_hold_expansions).find("hold_search_expansions"), std::string::npos)
      << refusal(no_hold_expansions);
  SimulationOptions no_expansions;
  no_expansions.decision_fallback_expansions = 0;
  EXPECT_NE(refusal(no_expansions).find("decision_fallback_expansions"), std::string::npos) << refusal(no_expansions);
  EXPECT_EQ(refusal(SimulationOptions{}), "");
}

TEST(FlightSimulator, FollowsAZigZagReferenceWithBoundedDeviation) {
  Scene scene;
  // 45-degree turns and climbs/descents at about 11 degrees.
  const std::vector<Vec3> ref{{1000, 0, 300},      {5000, 0, 300},       {8000, 3000, 900},
                              {12000, 3000, 900},  {15000, 0, 400},      {20000, 0, 400},
                              {23000, -3000, 400}, {30000, -3000, 1000}, {36000, -3000, 300}};
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(ref, {}, nullptr, nullptr, 1);
  ASSERT_EQ(r.status, MissionStatus::GoalReached) << r.reason;
  EXPECT_TRUE(r.detections.empty());
  EXPECT_TRUE(r.replans.empty());
  // The turn radius is V / eta = 250 m; a 45-degree corner flown at it deviates by
  // R (1 / cos(22.5 deg) - 1) = 21 m. Pursuit overshoots a little more, never by a radius.
  EXPECT_LT(r.max_cross_track_m, 120.0);
  RecordProperty("max_cross_track_m", std::to_string(r.max_cross_track_m));
  RecordProperty("max_below_m", std::to_string(r.max_below_plan_m));
  RecordProperty("max_above_m", std::to_string(r.max_above_plan_m));
  EXPECT_LT(r.max_below_plan_m, 15.0);
  EXPECT_LT(r.max_above_plan_m, 60.0);
  EXPECT_TRUE(r.flown_verdict.feasible());
  EXPECT_NEAR(r.flown_length_m, polyline_length_m(ref), 0.03 * polyline_length_m(ref));
  // The recorded rates obey eta and mu, the recorded pitch obeys phi_max.
  const std::size_t yr = column(r.flown, "yaw_rate");
  const std::size_t pr = column(r.flown, "pitch_rate");
  const std::size_t pitch = column(r.flown, "pitch");
  for (std::size_t i = 0; i < r.flown.size(); ++i) {
    EXPECT_LE(std::abs(r.flown.extra(i, yr)), scene.vehicle.max_yaw_rate_radps + 1e-12);
    EXPECT_LE(std::abs(r.flown.extra(i, pr)), scene.vehicle.max_pitch_rate_radps + 1e-12);
    EXPECT_LE(std::abs(r.flown.extra(i, pitch)), scene.vehicle.max_climb_rad + 1e-12);
  }
  // Time is sampled at the fixed step.
  const std::size_t t = column(r.flown, "t");
  EXPECT_NEAR(r.flown.extra(1, t) - r.flown.extra(0, t), 0.5, 1e-12);
}

TEST(FlightSimulator, ThreatThatNeverTouchesThePlanCausesNoReplan) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::threat_event("far-away", 20000, 4000)};
  SidestepReplanner local;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 1);
  EXPECT_EQ(r.status, MissionStatus::GoalReached);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].action, ReplanAction::None);
  EXPECT_TRUE(r.replans.empty());
  EXPECT_EQ(local.calls, 0);
  EXPECT_EQ(r.final_waypoints, r.reference);
  EXPECT_TRUE(r.success());
}

TEST(FlightSimulator, PopUpThreatCuttingThePlanIsDetectedInFlightAndAvoided) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::threat_event("pop-up", 20000, 0)};
  SidestepReplanner local;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const std::vector<Vec3> ref = test::straight_reference();
  const SimulationResult r = sim.run(ref, events, &local, nullptr, 11);

  // Before the flight the reference is fine; on the final map it is not.
  const TrajectoryValidator final_check(*r.final_map, scene.vehicle);
  EXPECT_FALSE(final_check.validate(ref, std::nullopt).feasible());

  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_GT(r.detections[0].time_s, 0.0);
  EXPECT_NEAR(r.detections[0].distance_m, scene.vehicle.sensor_range_m, 60.0);
  EXPECT_EQ(r.detections[0].action, ReplanAction::Replanned);
  ASSERT_EQ(r.replans.size(), 1u);
  const ReplanRecord& rec = r.replans[0];
  EXPECT_TRUE(rec.accepted) << rec.reason;
  EXPECT_EQ(rec.causes, std::vector<std::string>{"pop-up"});
  EXPECT_GT(rec.lead_distance_m, 0.0);
  EXPECT_GE(rec.latency_s, 0.0);
  EXPECT_GT(rec.detour_cost.length_m, 0.0);
  // The detour starts ahead of the vehicle, before the threat.
  EXPECT_GT(rec.local_start.x(), rec.position.x());
  EXPECT_LT(rec.local_start.x(), 20000.0 - 1300.0);

  EXPECT_EQ(r.status, MissionStatus::GoalReached) << r.reason;
  EXPECT_TRUE(r.final_waypoints_verdict.feasible());
  EXPECT_TRUE(r.flown_verdict.feasible());
  EXPECT_TRUE(r.success());
  EXPECT_NE(r.final_waypoints, r.reference);
}

TEST(FlightSimulator, NoReplannerFliesThroughAndTheVerdictSaysSo) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::threat_event("pop-up", 20000, 0)};
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(test::straight_reference(), events, nullptr, nullptr, 1);
  ASSERT_EQ(r.replans.size(), 1u);
  EXPECT_FALSE(r.replans[0].accepted);
  EXPECT_FALSE(r.replans[0].reason.empty());
  EXPECT_EQ(r.detections[0].action, ReplanAction::ReplanFailed);
  EXPECT_FALSE(r.flown_verdict.feasible());
  EXPECT_GT(r.flown_verdict.count(ViolationKind::Clearance), 0u);
  EXPECT_FALSE(r.success());
}

TEST(FlightSimulator, TwoThreatsInARowGiveTwoReplans) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::threat_event("first", 12000, 0), test::threat_event("second", 28000, 0)};
  SidestepReplanner local;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 3);
  ASSERT_EQ(r.replans.size(), 2u);
  EXPECT_TRUE(r.replans[0].accepted) << r.replans[0].reason;
  EXPECT_TRUE(r.replans[1].accepted) << r.replans[1].reason;
  EXPECT_LT(r.replans[0].time_s, r.replans[1].time_s);
  EXPECT_EQ(r.replans[0].causes.front(), "first");
  EXPECT_EQ(r.replans[1].causes.front(), "second");
  EXPECT_TRUE(r.success()) << to_string(r.status) << " " << r.reason;
  // Each replanning event gets its own seed.
  ASSERT_GE(local.seeds.size(), 2u);
  EXPECT_NE(local.seeds.front(), local.seeds.back());
}

TEST(FlightSimulator, ThreatAppearingOnTopOfTheVehicleIsAClearFailureNotACrash) {
  Scene scene;
  // Appears at t = 100 s right where the vehicle is (x = 1 km + 5 km).
  const std::vector<PopUpEvent> events{test::threat_event("on-top", 6000, 0, 100.0)};
  SidestepReplanner local;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 1);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_NEAR(r.detections[0].time_s, 100.0, 1e-9);
  // Nothing can be validated: the first attempt says why, and the plan is looked at again
  // a few times as the vehicle moves on (it takes the first way out that opens).
  ASSERT_GE(r.replans.size(), 1u);
  for (const ReplanRecord& rec : r.replans) EXPECT_FALSE(rec.accepted);
  EXPECT_NE(r.replans[0].reason.find("no room"), std::string::npos) << r.replans[0].reason;
  EXPECT_TRUE(r.detections[0].no_reaction_distance);
  EXPECT_NE(r.status, MissionStatus::Crashed);
  EXPECT_FALSE(r.flown_verdict.feasible());
  EXPECT_FALSE(r.success());
}

TEST(FlightSimulator, BroadcastNoFlyZoneIsKnownAtItsTimeAndAvoided) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::zone_event("atc", 25000, 0, 1200, 60.0, PopUpEvent::Detection::Broadcast)};
  SidestepReplanner local;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 1);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_NEAR(r.detections[0].time_s, 60.0, 1e-9);
  EXPECT_EQ(r.detections[0].detection, "broadcast");
  EXPECT_GT(r.detections[0].distance_m, scene.vehicle.sensor_range_m);
  ASSERT_EQ(r.replans.size(), 1u);
  EXPECT_TRUE(r.replans[0].accepted) << r.replans[0].reason;
  EXPECT_EQ(r.flown_verdict.count(ViolationKind::NoFlyZone), 0u);
  EXPECT_TRUE(r.success());
}

TEST(FlightSimulator, SameSeedSameFlight) {
  Scene scene;
  const std::vector<PopUpEvent> events{test::threat_event("pop-up", 20000, 0)};
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights);
  SidestepReplanner a;
  SidestepReplanner b;
  const SimulationResult ra = sim.run(test::straight_reference(), events, &a, nullptr, 42);
  const SimulationResult rb = sim.run(test::straight_reference(), events, &b, nullptr, 42);
  EXPECT_EQ(ra.flown.points, rb.flown.points);
  EXPECT_EQ(ra.flown.extra_values, rb.flown.extra_values);
  EXPECT_EQ(ra.final_waypoints, rb.final_waypoints);
  EXPECT_EQ(a.seeds, b.seeds);
  SidestepReplanner c;
  (void)sim.run(test::straight_reference(), events, &c, nullptr, 43);
  EXPECT_NE(a.seeds, c.seeds);
}

TEST(FlightSimulator, TimeLimitIsReportedHonestly) {
  Scene scene;
  SimulationOptions opt;
  opt.time_limit_s = 60.0;
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights, opt);
  const SimulationResult r = sim.run(test::straight_reference(), {}, nullptr, nullptr, 1);
  EXPECT_EQ(r.status, MissionStatus::TimeLimit);
  EXPECT_FALSE(r.success());
  EXPECT_NEAR(r.flight_time_s, 60.0, 0.5);
}

TEST(FlightSimulator, FlyingIntoRisingGroundIsACrash) {
  MapSpec spec = test::flat_spec();
  Building wall;
  wall.name = "wall";
  wall.footprint = {{15000, -9000}, {15500, -9000}, {15500, 9000}, {15000, 9000}};
  wall.height_m = 2000.0;
  spec.buildings.push_back(wall);
  const EquivalentDigitalMap map(spec, test::test_vehicle().certified_lateral_margin_m());
  const FlightSimulator sim(map, test::test_vehicle(), CostWeights{});
  const SimulationResult r = sim.run(test::straight_reference(), {}, nullptr, nullptr, 1);
  EXPECT_EQ(r.status, MissionStatus::Crashed);
  EXPECT_FALSE(r.success());
  EXPECT_LT(r.flown.points.back().x(), 15600.0);
}

TEST(PlanRepair, DetourStartKeepsMinimumLegAndStaysBeforeTheUnsafePart) {
  const std::vector<Vec3> plan = test::straight_reference();
  const PlanPosition at = locate_on_leg(plan, {2500, 0, 300}, 0);  // 1.5 km into leg 1 -> 3 km
  std::string why;
  // Lead 200 m lands 300 m before the waypoint at 3 km: the leg from 1 km keeps l_min.
  auto start = choose_detour_start(plan, at, 200.0, 50.0, 1000.0, 12000.0, why);
  ASSERT_TRUE(start);
  EXPECT_NEAR(start->point.x(), 2700.0, 1e-6);
  EXPECT_FALSE(start->at_waypoint);
  // Lead 1 km lands at 3.5 km, only 500 m past the waypoint at 3 km: the start moves on
  // to 4 km, l_min after it.
  start = choose_detour_start(plan, at, 1000.0, 50.0, 1000.0, 12000.0, why);
  ASSERT_TRUE(start);
  EXPECT_NEAR(start->point.x(), 4000.0, 1e-6);
  EXPECT_GE((start->point - start->approach_from).norm(), 1000.0 - 1e-6);
  // Unsafe part 400 m ahead of a vehicle 100 m into the first leg: no start keeps l_min
  // before it, so the start is on the line, and the join is judged from the vehicle.
  const PlanPosition early = locate_on_leg(plan, {1100, 0, 300}, 0);
  start = choose_detour_start(plan, early, 200.0, 50.0, 1000.0, early.s_m + 400.0, why);
  ASSERT_TRUE(start);
  EXPECT_TRUE(start->short_leg);
  EXPECT_NEAR(start->point.x(), 1300.0, 1e-6);
  EXPECT_NEAR((horizontal(start->approach_from) - Vec2(1100.0, 0.0)).norm(), 0.0, 1e-6);
  // Unsafe part 30 m ahead: no room.
  EXPECT_FALSE(choose_detour_start(plan, at, 200.0, 50.0, 1000.0, at.s_m + 30.0, why));
  EXPECT_NE(why.find("no room"), std::string::npos);
}

}  // namespace
}  // namespace uavplan
