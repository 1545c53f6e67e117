// SPEC §4.1 "certify what is flown", measured on flights with their own arithmetic: how
// far the flown track strays from the certified path, how close it comes to walls and
// zones, and what the vehicle does when no detour exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "sim_test_support.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/planners/sparse_astar.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/campaign.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;

/// Largest horizontal and vertical distance from the flown samples to a polyline through
/// the certified path densified at 0.5 m (nearest point, own arithmetic).
struct Deviation {
  double horizontal_m = 0.0;
  double vertical_m = 0.0;
};

Deviation deviation(const std::vector<Vec3>& flown, const std::vector<Vec3>& path) {
  Deviation d;
  std::size_t hint = 0;
  for (const Vec3& p : flown) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = hint;
    // The path is followed in order: search a window ahead of the last match.
    for (std::size_t k = hint; k < path.size() && k < hint + 4000; ++k) {
      const double h = (horizontal(path[k]) - horizontal(p)).norm();
      if (h < best) {
        best = h;
        best_k = k;
      }
    }
    hint = best_k;
    d.horizontal_m = std::max(d.horizontal_m, best);
    d.vertical_m = std::max(d.vertical_m, std::abs(path[best_k].z() - p.z()));
  }
  return d;
}

TEST(CertifiedFlight, FlownTrackStaysWithinTheTrackingToleranceOfTheCertifiedPath) {
  for (const char* name : {"paper-mountain.yaml", "paper-urban.yaml"}) {
    const Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / name);
    const std::string ref_name = std::string(name).substr(0, std::string(name).size() - 5) + "-reference.csv";
    const Trajectory reference = read_trajectory_csv(fs::path(UAVPLAN_TEST_DATA_DIR) / ref_name);
    const EquivalentDigitalMap map = planning_map(scenario);
    const FlightSimulator sim(map, scenario.vehicle, scenario.cost);
    const SimulationResult r = sim.run(reference.points, {}, nullptr, nullptr, 1);
    ASSERT_EQ(r.status, MissionStatus::GoalReached) << name << ": " << r.reason;
    const FlyablePath certified = make_flyable_path(reference.points, scenario.vehicle.turn_radii());
    const Deviation d = deviation(r.flown.points, certified.densify(0.5));
    RecordProperty(std::string(name) + "_cross_track_m", std::to_string(d.horizontal_m));
    RecordProperty(std::string(name) + "_vertical_m", std::to_string(d.vertical_m));
    // Sampling the path every 0.5 m adds at most 0.25 m to the measured distance.
    EXPECT_LT(d.horizontal_m, scenario.vehicle.tracking_tolerance_m) << name;
    EXPECT_LT(d.vertical_m, scenario.vehicle.tracking_tolerance_m) << name;
    EXPECT_LT(r.max_cross_track_m, scenario.vehicle.tracking_tolerance_m) << name;
    EXPECT_TRUE(r.flown_verdict.feasible()) << name;
  }
}

/// Horizontal distance from p to an axis-aligned box footprint (own arithmetic).
double box_distance(const Building& b, const Vec2& p) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& v : b.footprint) {
    x0 = std::min(x0, v.x());
    x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
  }
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

TEST(CertifiedFlight, UrbanFlightsKeepTheLateralMarginFromEveryWall) {
  // Both Table 2 methods fly the city with its no-fly zone. Every metre of the flown
  // track is checked against every building that rises to within h_min below the vehicle:
  // its walls must be at least min_lateral_clearance_m away horizontally.
  const Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / "paper-urban.yaml");
  const double margin = scenario.vehicle.min_lateral_clearance_m;
  ASSERT_GT(margin, 0.0);
  for (const char* local : {"de", "sparse-astar"}) {
    MissionConfig config;
    config.global_planner = std::string(local) == "de" ? "improved-sparse-astar" : "sparse-astar";
    config.local_replanner = local;
    // The clock never decides the flight (what is tested is the margin): the replanners
    // stop on their own rules, the cap only bounds a runaway.
    config.simulation.local_time_budget_s = 120.0;
    const MissionRun run = run_mission(scenario, config);
    ASSERT_TRUE(run.flight) << local;
    ASSERT_EQ(run.flight->status, MissionStatus::GoalReached) << local << ": " << run.flight->reason;
    const auto& flown = run.flight->flown.points;
    double closest = std::numeric_limits<double>::infinity();
    std::size_t checked = 0;
    for (std::size_t i = 1; i < flown.size(); ++i) {
      const double len = (flown[i] - flown[i - 1]).norm();
      const auto steps = static_cast<std::size_t>(std::ceil(len));
      for (std::size_t k = 0; k < steps; ++k) {
        const Vec3 p = flown[i - 1] + (double(k) / double(steps)) * (flown[i] - flown[i - 1]);
        for (const Building& b : scenario.map.buildings) {
          if (b.height_m <= p.z() - scenario.vehicle.min_clearance_m) continue;  // far below
          closest = std::min(closest, box_distance(b, horizontal(p)));
          ++checked;
        }
      }
    }
    RecordProperty(std::string(local) + "_closest_wall_m", std::to_string(closest));
    EXPECT_GT(checked, 1000u) << local;
    EXPECT_GE(closest, margin) << local << ": a wall " << closest << " m from the flown track";
  }
}

// A corridor between two walls taller than anything the vehicle may fly, along the whole
// map: a no-fly zone declared across it leaves no way on.
MapSpec corridor_spec() {
  MapSpec spec = test::flat_spec();
  spec.buildings.push_back({"north wall", {{0, 1500}, {40000, 1500}, {40000, 1600}, {0, 1600}}, 5000.0});
  spec.buildings.push_back({"south wall", {{0, -1600}, {40000, -1600}, {40000, -1500}, {0, -1500}}, 5000.0});
  return spec;
}

/// The test vehicle under a 1 km ceiling, so that the walls cannot be overflown.
VehicleLimits corridor_vehicle() {
  VehicleLimits v = test::test_vehicle();
  v.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  return v;
}

PopUpEvent closing_zone() {
  return test::zone_event("closure", 20000, 0, 2000, 60.0, PopUpEvent::Detection::Broadcast);
}

TEST(CertifiedFlight, NoDetourMeansAValidatedHoldThenTheWayBackNeverTheZone) {
  const VehicleLimits vehicle = corridor_vehicle();
  const EquivalentDigitalMap map(corridor_spec(), vehicle.certified_lateral_margin_m());
  const FlightSimulator sim(map, vehicle, CostWeights{});
  test::SidestepReplanner local;
  SparseAStar fallback;
  const std::vector<PopUpEvent> events{closing_zone()};
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, &fallback, 1);

  ASSERT_FALSE(r.replans.empty());
  EXPECT_FALSE(r.replans.front().accepted);
  std::vector<std::string> actions;
  for (const ContingencyRecord& c : r.contingencies) actions.push_back(std::string(to_string(c.action)));
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(actions.front(), "hold") << r.contingencies.front().reason;
  EXPECT_NE(std::find(actions.begin(), actions.end(), "return"), actions.end());
  EXPECT_EQ(r.status, MissionStatus::ReturnedToStart) << r.reason;
  EXPECT_TRUE(r.safe());
  EXPECT_TRUE(r.flown_verdict.feasible());
  EXPECT_FALSE(r.had_unavoidable_event());
  // Own arithmetic: after the zone appeared, no flown sample came within the lateral
  // margin of its circle, nor of a wall.
  const PopUpEvent zone = closing_zone();
  for (std::size_t i = 0; i < r.flown.size(); ++i) {
    const Vec2 p = horizontal(r.flown.points[i]);
    EXPECT_LE(std::abs(p.y()), 1500.0 - vehicle.min_lateral_clearance_m) << "sample " << i;
    if (r.flown.extra(i, 0) < zone.appear_time_s) continue;
    EXPECT_GE((p - zone.no_fly_zone->centre).norm() - zone.no_fly_zone->radius_m, vehicle.min_lateral_clearance_m)
        << "sample " << i;
  }
}

TEST(CertifiedFlight, ASpentDecisionBudgetStartsNoCallAndTheContingencyKeepsClearOfTheZone) {
  // In open country a detour round the zone exists (first flight); with a decision budget
  // spent before anything starts (a picosecond: no clock read can come before it), no
  // replanner is called, the decision fails as when every call fails, and the hold and
  // the way back answer, flown clear of the zone (own arithmetic).
  const VehicleLimits vehicle = corridor_vehicle();
  const EquivalentDigitalMap map(test::flat_spec(), vehicle.certified_lateral_margin_m());
  test::SidestepReplanner local;
  SparseAStar fallback;
  const std::vector<PopUpEvent> events{closing_zone()};
  const SimulationResult free =
      FlightSimulator(map, vehicle, CostWeights{}).run(test::straight_reference(), events, &local, &fallback, 1);
  ASSERT_FALSE(free.replans.empty());
  ASSERT_TRUE(free.replans.front().accepted) << free.replans.front().reason;
  ASSERT_EQ(free.status, MissionStatus::GoalReached) << free.reason;

  SimulationOptions options;
  options.decision_budget_s = 1e-12;
  const SimulationResult r = FlightSimulator(map, vehicle, CostWeights{}, options)
                                 .run(test::straight_reference(), events, &local, &fallback, 1);
  ASSERT_FALSE(r.replans.empty());
  for (const ReplanRecord& rec : r.replans) {
    EXPECT_TRUE(rec.attempts.empty()) << rec.reason;
    EXPECT_FALSE(rec.accepted);
    EXPECT_GT(rec.decision_s, 0.0);
  }
  EXPECT_NE(r.replans.front().reason.find("budget ran out"), std::string::npos) << r.replans.front().reason;
  ASSERT_FALSE(r.contingencies.empty());
  EXPECT_EQ(r.contingencies.front().action, ReplanAction::Hold) << r.contingencies.front().reason;
  // Each retry from the hold is a decision of its own, cut as short, and timed.
  std::size_t retries = 0;
  for (const ContingencyRecord& c : r.contingencies) {
    if (c.action != ReplanAction::HoldRetry) continue;
    ++retries;
    EXPECT_GT(c.decision_s, 0.0);
    EXPECT_NE(c.reason.find("budget ran out"), std::string::npos) << c.reason;
  }
  EXPECT_GT(retries, 0u);
  EXPECT_TRUE(r.status == MissionStatus::ReturnedToStart || r.status == MissionStatus::Holding) << r.reason;
  EXPECT_TRUE(r.safe());
  const PopUpEvent zone = closing_zone();
  std::size_t after = 0;
  for (std::size_t i = 0; i < r.flown.size(); ++i) {
    if (r.flown.extra(i, 0) < zone.appear_time_s) continue;
    ++after;
    const Vec2 p = horizontal(r.flown.points[i]);
    EXPECT_GE((p - zone.no_fly_zone->centre).norm() - zone.no_fly_zone->radius_m, vehicle.min_lateral_clearance_m)
        << "sample " << i;
  }
  EXPECT_GT(after, 100u);
}

TEST(CertifiedFlight, EveryCallGetsAtMostWhatIsLeftOfTheDecisionsBudget) {
  // Calls may have 30 s each, the decision 5 s: no call is offered more than 5 s, nor
  // nothing; the (fast) sidestep still finds its detour, and each decision's wall time
  // covers its calls'.
  const VehicleLimits vehicle = corridor_vehicle();
  const EquivalentDigitalMap map(test::flat_spec(), vehicle.certified_lateral_margin_m());
  SimulationOptions options;
  options.local_time_budget_s = 30.0;
  options.decision_budget_s = 5.0;
  test::SidestepReplanner local;
  SparseAStar fallback;
  const std::vector<PopUpEvent> events{closing_zone()};
  const SimulationResult r = FlightSimulator(map, vehicle, CostWeights{}, options)
                                 .run(test::straight_reference(), events, &local, &fallback, 1);
  ASSERT_FALSE(local.budgets.empty());
  for (const double b : local.budgets) {
    EXPECT_LE(b, 5.0);
    EXPECT_GT(b, 0.0);
  }
  ASSERT_FALSE(r.replans.empty());
  EXPECT_TRUE(r.replans.front().accepted) << r.replans.front().reason;
  for (const ReplanRecord& rec : r.replans) EXPECT_GE(rec.decision_s, rec.latency_s);
  EXPECT_EQ(r.status, MissionStatus::GoalReached) << r.reason;
}

TEST(CertifiedFlight, WithoutTheContingencyTheSameFlightEntersTheZone) {
  // The twin that shows the hold is what keeps it safe: the vehicle keeps the old plan.
  const VehicleLimits vehicle = corridor_vehicle();
  const EquivalentDigitalMap map(corridor_spec(), vehicle.certified_lateral_margin_m());
  SimulationOptions options;
  options.contingency = false;
  const FlightSimulator sim(map, vehicle, CostWeights{}, options);
  test::SidestepReplanner local;
  SparseAStar fallback;
  const std::vector<PopUpEvent> events{closing_zone()};
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, &fallback, 1);
  EXPECT_TRUE(r.contingencies.empty());
  EXPECT_FALSE(r.safe());
  EXPECT_GT(r.flown_verdict.count(ViolationKind::NoFlyZone), 0u);
}

TEST(CertifiedFlight, ALateDetourStartJoinsWithATurnTheVehicleCanFly) {
  // Campaign event 183 (seed 1) on the paper mountain: a strong threat sensed 2.9 km
  // away, whose influence reaches the plan right ahead of the vehicle. The detour then has
  // to start on the leg being flown; it was judged with a virtual 1 km approach, so DE's
  // first turn did not fit the 103 m really left: the guidance strayed 31 m and the
  // flown track came 16 m from the threat's surface (unsafe). The join must be flyable.
  Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / "paper-mountain.yaml");
  PopUpEvent e;
  e.name = "campaign-183";
  e.appear_time_s = 185.50143430730043;
  e.detection = PopUpEvent::Detection::Sensor;
  Threat t;
  t.name = e.name;
  t.x_m = 15802.378908925391;
  t.y_m = 407.58790025719213;
  t.alpha = 3338.3284711690103;
  t.b = t.n = 1.0;
  t.c = t.d = 0.4814711767559014;
  e.threat = t;
  scenario.events = {e};
  // The paper's reference, and the refined planner's (another path past the same threat:
  // an earlier relaxed reference made this event fly 44 m off track, docs/safety.md).
  for (const char* global : {"improved-sparse-astar", "refined-sparse-astar"}) {
    SCOPED_TRACE(global);
    MissionConfig config;
    config.global_planner = global;
    config.local_replanner = "de";
    config.seed = 184;
    config.simulation.local_time_budget_s = 120.0;  // DE stops on stall, never on the clock
    const MissionRun run = run_mission(scenario, config);
    ASSERT_TRUE(run.flight);
    const SimulationResult& r = *run.flight;
    ASSERT_FALSE(r.detections.empty());
    ASSERT_FALSE(r.replans.empty());
    // The case under test: the detour had to start on the leg being flown, short of l_min.
    EXPECT_LT(r.replans.front().lead_distance_m, scenario.vehicle.min_leg_length_m);
    // Whatever the replanners then find, the flight must not be unsafe, nor stray from
    // what was certified.
    EXPECT_NE(classify_flight(r), CampaignOutcome::Unsafe) << r.reason;
    EXPECT_LE(r.max_cross_track_m, scenario.vehicle.tracking_tolerance_m);
  }
}

TEST(CertifiedFlight, AZoneAppearingAroundTheVehicleIsReportedAsUnavoidable) {
  const VehicleLimits vehicle = test::test_vehicle();
  const EquivalentDigitalMap map(test::flat_spec(), vehicle.certified_lateral_margin_m());
  const FlightSimulator sim(map, vehicle, CostWeights{});
  test::SidestepReplanner local;
  // At t = 100 s the vehicle is 5 km along the line, at (6000, 0): the zone is around it.
  const std::vector<PopUpEvent> events{
      test::zone_event("on top", 6000, 0, 1500, 100.0, PopUpEvent::Detection::Broadcast)};
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 1);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_TRUE(r.detections.front().no_reaction_distance);
  EXPECT_TRUE(r.had_unavoidable_event());
  EXPECT_FALSE(r.flown_verdict.feasible());
  // Samples before the zone appeared are judged without it: the violation starts after.
  for (const Violation& v : r.flown_verdict.violations) {
    if (v.kind == ViolationKind::NoFlyZone) { EXPECT_GE(r.flown.extra(v.segment + 1, 0), 100.0); }
  }
}

TEST(CertifiedFlight, AnEventFarAheadLeavesReactionDistance) {
  const VehicleLimits vehicle = test::test_vehicle();
  const EquivalentDigitalMap map(test::flat_spec(), vehicle.certified_lateral_margin_m());
  const FlightSimulator sim(map, vehicle, CostWeights{});
  test::SidestepReplanner local;
  const std::vector<PopUpEvent> events{
      test::zone_event("ahead", 20000, 0, 1000, 100.0, PopUpEvent::Detection::Broadcast)};
  const SimulationResult r = sim.run(test::straight_reference(), events, &local, nullptr, 1);
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_FALSE(r.detections.front().no_reaction_distance);
  EXPECT_TRUE(r.safe()) << r.reason;
  EXPECT_EQ(r.status, MissionStatus::GoalReached);
}

}  // namespace
}  // namespace uavplan
