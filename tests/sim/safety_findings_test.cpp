// The scenarios of ../shared/data/safety-findings (issues 28, 35, 36), flown as `uavplan run`
// flies them and judged by the test's own arithmetic (tests/support/independent_judge):
// never by the validator the flights are meant to satisfy. Beside each file, cases of our
// own of the same class (other sizes, places, times).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "independent_escape.hpp"
#include "independent_judge.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;
using test_support::JudgeReport;

// Under the sanitizers every flight costs ~10x: the cases of our own are thinned there
// (the files themselves are all flown in both builds).
#ifdef UAVPLAN_SANITIZED
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

fs::path finding(const std::string& name) { return fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings" / name; }

struct Flight {
  Scenario scenario;
  MissionRun run;
  JudgeReport judged;
  std::vector<double> times;
};

/// Plans and flies the scenario as `uavplan run` does (its defaults), and judges it.
Flight fly_and_judge(Scenario scenario, MissionConfig config = {}) {
  // Budgets that never decide unless a test sets its own: the searches stop on their node
  // budgets and DE on its own rules, so a flight is the same on a slow build (the
  // sanitizers') as on a fast one, and two flights of a test agree up to where they differ
  // by their events (issue 31 item 4).
  const MissionConfig defaults;
  if (config.simulation.local_time_budget_s == defaults.simulation.local_time_budget_s) {
    config.simulation.local_time_budget_s = 600.0;
  }
  if (config.simulation.global_fallback_options.time_budget_s ==
      defaults.simulation.global_fallback_options.time_budget_s) {
    config.simulation.global_fallback_options.time_budget_s = 600.0;
  }
  Flight f;
  f.scenario = std::move(scenario);
  f.run = run_mission(f.scenario, config);
  EXPECT_TRUE(f.run.global.found()) << f.run.global.reason;
  if (!f.run.flight) return f;
  const Trajectory& flown = f.run.flight->flown;
  for (std::size_t i = 0; i < flown.points.size(); ++i) f.times.push_back(flown.extra(i, 0));
  f.judged = test_support::judge_independently(f.scenario, flown.points, f.times, f.run.flight->max_range_m);
  return f;
}

Flight fly_finding(const std::string& name, MissionConfig config = {}) {
  return fly_and_judge(load_scenario_file(finding(name)), config);
}

std::string summary(const Flight& f) {
  if (!f.run.flight) return "no flight";
  const SimulationResult& r = *f.run.flight;
  std::string s = std::string(to_string(r.status)) + ": " + r.reason + "; judge: " + f.judged.describe(0.5);
  for (const ContingencyRecord& c : r.contingencies)
    s += "\n  " + std::string(to_string(c.action)) + " at " + std::to_string(c.time_s) + ": " + c.reason;
  for (const ReplanRecord& p : r.replans) {
    s += "\n  replan at " + std::to_string(p.time_s) + (p.accepted ? " accepted: " : " refused: ") + p.reason;
  }
  s += std::string("\n  the program's own flown verdict: ") + (r.flown_verdict.feasible() ? "feasible" : "infeasible");
  return s;
}

// A flight that reached the goal, or ended safely without it, and that the judge finds
// within every limit.
void expect_safe(const Flight& f) {
  ASSERT_TRUE(f.run.flight.has_value());
  EXPECT_TRUE(f.judged.safe(0.5)) << summary(f);
  EXPECT_NE(f.run.flight->status, MissionStatus::Crashed) << summary(f);
}

TEST(SafetyFindingsJudge, TheJudgesOwnArithmeticSeesAKnownViolation) {
  // A track straight through the middle of a zone, and one beside it: the judge must see
  // the first and not the second, or every safe verdict below means nothing.
  Scenario s = load_scenario_file(finding("C-flat.yaml"));
  NoFlyZone z;
  z.name = "box";
  z.shape = NoFlyZone::Shape::Polygon;
  z.polygon = {{4000, 4000}, {6000, 4000}, {6000, 5000}, {4000, 5000}};
  s.map.no_fly_zones.push_back(z);
  const std::vector<Vec3> through{{3000, 4500, 400}, {7000, 4500, 400}};
  const std::vector<Vec3> beside{{3000, 5030, 400}, {7000, 5030, 400}};
  const std::vector<double> t{0.0, 100.0};
  const JudgeReport a = test_support::judge_independently(s, through, t, 0.0);
  const JudgeReport b = test_support::judge_independently(s, beside, t, 0.0);
  EXPECT_NEAR(a.zone_depth.amount_m, 500.0, 2.0);
  EXPECT_FALSE(a.safe(0.5));
  EXPECT_LT(b.zone_depth.amount_m, -29.0);
  EXPECT_TRUE(b.safe(0.5)) << b.describe(0.5);
  // 10 m beside: inside the 20 m lateral margin by 10 m.
  const std::vector<Vec3> near{{3000, 5010, 400}, {7000, 5010, 400}};
  EXPECT_NEAR(test_support::judge_independently(s, near, t, 0.0).zone_margin.amount_m, 10.0, 0.1);
  // Over the hill's top (eq. 9: 100 m at (3000, 3000)) at 130 m: 10 m below h_min.
  const std::vector<Vec3> over{{2000, 3000, 130}, {4000, 3000, 130}};
  EXPECT_NEAR(test_support::judge_independently(s, over, t, 0.0).below_clearance.amount_m, 10.0, 0.01);
  // 8 m beside the tower's wall (x = 6050) at 200 m, below its 300 m roof: 12 m inside.
  const std::vector<Vec3> wall{{6058, 2000, 200}, {6058, 4000, 200}};
  EXPECT_NEAR(test_support::judge_independently(s, wall, t, 0.0).lateral.amount_m, 12.0, 0.01);
  // The range: 2000 m flown against 1500 m.
  EXPECT_FALSE(test_support::judge_independently(s, wall, t, 1500.0).safe(0.5));
}

TEST(SafetyFindingsJudge, NonzeroWindingEnclosesARingListedTwiceAndAPentagram) {
  const std::vector<Vec2> twice{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_TRUE(test_support::encloses(twice, {5, 5}));
  EXPECT_FALSE(test_support::encloses(twice, {15, 5}));
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) {
    const double a = M_PI / 2 + k * 4 * M_PI / 5;
    star.emplace_back(10 * std::cos(a), 10 * std::sin(a));
  }
  EXPECT_TRUE(test_support::encloses(star, {0, 0}));  // the pentagon in the middle
  EXPECT_TRUE(test_support::encloses(star, {0, 7}));  // a point of the star
}

// ---- sensing by the nearest part (issue 28, class 2): cases of our own ----

fs::path scene(const char* name) { return fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / name; }

/// The point at `fraction` of the scenario's reference plan, and the plan's direction there.
struct OnReference {
  Vec2 point, along, across;
};
OnReference on_reference(const Scenario& s, double fraction) {
  Scenario quiet = s;
  quiet.events.clear();
  MissionConfig plan_only;
  plan_only.local_replanner = "none";
  const PlanResult ref = run_mission(quiet, plan_only).global;
  EXPECT_TRUE(ref.found()) << ref.reason;
  const std::vector<Vec3>& w = ref.trajectory.points;
  double total = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) total += (horizontal(w[i]) - horizontal(w[i - 1])).norm();
  double at = fraction * total;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Vec2 a = horizontal(w[i - 1]), b = horizontal(w[i]);
    const double len = (b - a).norm();
    if (at <= len || i + 1 == w.size()) {
      const Vec2 along = (b - a) / len;
      return {a + std::min(at, len) * along, along, Vec2(-along.y(), along.x())};
    }
    at -= len;
  }
  return {};
}

PopUpEvent sensed_zone(std::string name, NoFlyZone zone) {
  PopUpEvent e;
  e.name = name;
  e.appear_time_s = 0.0;
  e.detection = PopUpEvent::Detection::Sensor;
  zone.name = std::move(name);
  e.no_fly_zone = std::move(zone);
  return e;
}

void expect_detected_and_safe(const Flight& f, const std::string& event) {
  expect_safe(f);
  ASSERT_TRUE(f.run.flight.has_value());
  bool seen = false;
  for (const DetectionRecord& d : f.run.flight->detections) seen = seen || d.name == event;
  EXPECT_TRUE(seen) << event << " was never detected: " << summary(f);
}

TEST(SensingByTheNearestPart, AZoneWiderThanTheSensorRangeIsSeenByItsEdge) {
  Scenario s = load_scenario_file(scene("paper-urban.yaml"));
  s.events.clear();
  const OnReference at = on_reference(s, 0.45);
  const double radius = 3.0 * s.vehicle.sensor_range_m;
  NoFlyZone z;
  z.shape = NoFlyZone::Shape::Circle;
  z.radius_m = radius;
  z.centre = at.point + (radius - 60.0) * at.across;  // the reference passes 60 m inside it
  s.events.push_back(sensed_zone("wide", z));
  expect_detected_and_safe(fly_and_judge(s), "wide");
}

TEST(SensingByTheNearestPart, AThinPolygonAcrossThePathIsSeenWhereItCrosses) {
  Scenario s = load_scenario_file(scene("paper-urban.yaml"));
  s.events.clear();
  const OnReference at = on_reference(s, 0.55);
  // 30 m thick, 1.8 km long across the path, the path crossing it 700 m from its middle.
  const Vec2 mid = at.point - 700.0 * at.across;
  const Vec2 l = 900.0 * at.across, w = 15.0 * at.along;
  NoFlyZone z;
  z.shape = NoFlyZone::Shape::Polygon;
  z.polygon = {mid - l - w, mid + l - w, mid + l + w, mid - l + w};
  s.events.push_back(sensed_zone("thin", z));
  expect_detected_and_safe(fly_and_judge(s), "thin");
}

TEST(SensingByTheNearestPart, AnElongatedThreatIsSeenByItsLongReach) {
  Scenario s = load_scenario_file(scene("paper-mountain.yaml"));
  s.events.clear();
  const OnReference at = on_reference(s, 0.5);
  PopUpEvent e;
  e.name = "long-threat";
  e.detection = PopUpEvent::Detection::Sensor;
  Threat t;
  t.name = e.name;
  // Long along y (d small), its centre 1.5 sensor ranges north of the reference.
  t.x_m = at.point.x();
  t.y_m = at.point.y() + 1.5 * s.vehicle.sensor_range_m;
  t.alpha = 2000.0;
  t.b = 1.0;
  t.c = 2.0;
  t.d = 0.01;
  t.n = 1.0;
  e.threat = t;
  s.events.push_back(e);
  expect_detected_and_safe(fly_and_judge(s), "long-threat");
}

// ---- unavoidable by construction: the vehicle was already past a limit when it learnt ----

/// The test's own escape search from the flown state at the first sample at or after t_s.
test_support::EscapeSearchResult own_escapes_at(const Flight& f, double t_s) {
  std::size_t i = 0;
  while (i + 1 < f.times.size() && f.times[i] < t_s) ++i;
  const Trajectory& flown = f.run.flight->flown;
  const test_support::EscapeState state{flown.points[i], flown.extra(i, 1), flown.extra(i, 2), f.times[i]};
  return test_support::search_escapes(f.scenario, state);
}

/// Safe by the judge, or, where the test's own escape search from the moment the event
/// appeared finds nothing clear, past a limit by no more than the least that search
/// leaves (its kinematics are not the simulator's: 2 m of slack).
void expect_safe_or_least_harm(const Flight& f, double appear_s) {
  ASSERT_TRUE(f.run.flight.has_value());
  const test_support::EscapeSearchResult own = own_escapes_at(f, appear_s);
  if (own.least_worst_m <= 0.5) {
    expect_safe(f);
    return;
  }
  EXPECT_LE(test_support::worst_excess(f.judged), own.least_worst_m + 2.0)
      << "the test's own best escape (" << own.best << ") leaves " << own.least_worst_m << " m; " << summary(f);
  EXPECT_LE(f.judged.length_m, f.judged.max_range_m + 0.5) << summary(f);
}

/// The worst excess (zone depth plus margin, or lateral) the judge finds on the track's
/// first sample at or after t_s: how far the event put the vehicle past a limit at once.
double excess_at(const Flight& f, double t_s) {
  std::size_t i = 0;
  while (i + 1 < f.times.size() && f.times[i] < t_s) ++i;
  const std::vector<Vec3> one{f.run.flight->flown.points[i], f.run.flight->flown.points[i]};
  const std::vector<double> t{f.times[i], f.times[i]};
  const JudgeReport r = test_support::judge_independently(f.scenario, one, t, 0.0);
  return std::max({r.zone_margin.amount_m, r.lateral.amount_m, r.below_clearance.amount_m});
}

TEST(UnavoidableLeastHarm, AZoneAppearingAroundTheVehicleIsLeftNoDeeperAndTheRangeHolds) {
  // R1a: since sensing by the nearest part, the detour flown before differs and the zone
  // broadcast at 630 s appeared with the vehicle 51 m inside it: unavoidable. The least
  // harm must not take it deeper, and the whole flight stays within its range. The detour
  // moves with the map (since the map bounds the ground over its cells the file's zone
  // appears 122 m away), so the zone is put where the vehicle is at 630 s: beside its
  // track, on the left, the vehicle 51 m inside its 500 m circle.
  Scenario s = load_scenario_file(finding("R1a-range-after-hold-exit.yaml"));
  Scenario until = s;
  std::erase_if(until.events, [](const PopUpEvent& e) { return e.appear_time_s >= 630.0; });
  const Flight before = fly_and_judge(until);
  ASSERT_TRUE(before.run.flight.has_value());
  std::size_t i = 0;
  while (i + 1 < before.times.size() && before.times[i] < 630.0) ++i;
  ASSERT_GT(i, 0u);
  const std::vector<Vec3>& track = before.run.flight->flown.points;
  const Vec2 at = horizontal(track[i]), heading = (at - horizontal(track[i - 1])).normalized();
  const Vec2 left(-heading.y(), heading.x());
  for (PopUpEvent& e : s.events) {
    if (e.name == "z-detour") e.no_fly_zone->centre = at + (e.no_fly_zone->radius_m - 51.0) * left;
  }
  const Flight f = fly_and_judge(s);
  ASSERT_TRUE(f.run.flight.has_value());
  const double at_once = excess_at(f, 630.0);
  EXPECT_GT(at_once, 20.0) << "the vehicle is inside the zone when it appears";
  EXPECT_LE(f.judged.zone_margin.amount_m, at_once + 0.5) << summary(f);
  EXPECT_LE(f.judged.length_m, f.judged.max_range_m + 0.5) << summary(f);
  EXPECT_LE(f.judged.below_clearance.amount_m, 0.5) << summary(f);
  EXPECT_LE(f.judged.lateral.amount_m, 0.5) << summary(f);
}

TEST(UnavoidableLeastHarm, AZoneJustInsideTheMarginIsNeverEnteredAndTheMarginNotLeftDeeper) {
  // F1d: zh appears with the holding vehicle 19.5 m from it, 0.5 m inside the 20 m margin;
  // a full-rate turn keeps it there, flying on went 52 m into the zone.
  const Flight f = fly_finding("F1d-urban-unavoidable-52m-inside.yaml");
  ASSERT_TRUE(f.run.flight.has_value());
  const double at_once = excess_at(f, 118.5);
  EXPECT_GT(at_once, 0.0);
  EXPECT_LT(at_once, 1.0);
  EXPECT_LE(f.judged.zone_depth.amount_m, 0.0) << summary(f);  // never inside the zone
  EXPECT_LE(f.judged.zone_margin.amount_m, at_once + 0.5) << summary(f);
  EXPECT_LE(f.judged.below_clearance.amount_m, 0.5) << summary(f);
  EXPECT_LE(f.judged.lateral.amount_m, 0.5) << summary(f);
  EXPECT_LE(f.judged.above_ceiling.amount_m, 0.5) << summary(f);
}

// ---- the way back keeps answering under a decision budget (issue 35, item 2) ----

TEST(WayBackUnderADecisionBudget, AZoneOnTheWayBackIsAvoidedWhateverTheBudgetLeaves) {
  // R2b and its 1,000 m and 1,200 m circles: every decision may run out; the contingency
  // (not cut by the budget) must still keep the vehicle out. The outcome of each decision
  // depends on the machine's speed; safety must not.
  for (const double radius : {400.0, 1000.0, 1200.0}) {
    Scenario s = load_scenario_file(finding("R2b-way-back-zone-decision-budget.yaml"));
    for (PopUpEvent& e : s.events) {
      if (e.name == "z-back2") e.no_fly_zone->radius_m = radius;
    }
    MissionConfig config;
    config.simulation.local_time_budget_s = 0.01;
    config.simulation.decision_budget_s = 0.01;
    const Flight f = fly_and_judge(s, config);
    SCOPED_TRACE("circle of radius " + std::to_string(radius));
    expect_safe(f);
  }
}

// ---- events during a hold (issue 28, class 1): cases of our own ----

TEST(EventsDuringAHold, AZoneBroadcastOverTheHoldCircleAtEachPlaceAndSizeIsKeptClear) {
  // F1a's scene: z2 closes the goal, the vehicle holds near (1796, 717) radius 36 m; a zone
  // then appears beside the circle on each side, at sizes and times of our own.
  std::size_t cases = 0;
  for (const double angle_deg : {0.0, 90.0, 180.0, 270.0}) {
    for (const double radius : {60.0, 150.0}) {
      for (const double appear : {112.0, 125.0}) {
        if (sanitized && (radius > 100.0 || int(angle_deg) % 180 != 0)) continue;
        Scenario s = load_scenario_file(finding("F1a-urban-zone-over-hold-undetected.yaml"));
        for (PopUpEvent& e : s.events) {
          if (e.name != "zh") continue;
          const double a = angle_deg * M_PI / 180.0;
          // Its edge 45 m from the hold's centre: the circle (radius ~36 m) passes 9 m from it.
          e.no_fly_zone->centre = Vec2(1796.0, 717.0) + (radius + 45.0) * Vec2(std::cos(a), std::sin(a));
          e.no_fly_zone->radius_m = radius;
          e.appear_time_s = appear;
        }
        const Flight f = fly_and_judge(s);
        SCOPED_TRACE("zone at " + std::to_string(angle_deg) + " deg, radius " + std::to_string(radius) + ", at " +
                     std::to_string(appear) + " s");
        expect_safe_or_least_harm(f, appear);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, sanitized ? 4u : 16u);
}

TEST(EventsDuringAHold, AThreatOverTheHoldCircleOnTheMountainIsKeptClear) {
  // F1c's scene: the vehicle holds near (21174, 1237) from 300 s; a threat of our own
  // then rises over the hold at other places and heights.
  for (const double dx : {-300.0, 300.0}) {
    for (const double alpha : {900.0, 2000.0}) {
      Scenario s = load_scenario_file(finding("F1c-mountain-threat-over-hold.yaml"));
      for (PopUpEvent& e : s.events) {
        if (!e.threat || e.appear_time_s < 301.0) continue;
        e.threat->x_m += dx;
        e.threat->alpha = alpha;
      }
      const Flight f = fly_and_judge(s);
      SCOPED_TRACE("threat moved " + std::to_string(dx) + " m, alpha " + std::to_string(alpha));
      expect_safe_or_least_harm(f, 342.0);
    }
  }
}

// ---- a way back that exists, and the hold's endurance (issue 28, class 4) ----

TEST(WayBackAndEndurance, TheWayBackThatExistsIsTakenAlongTheWayTheVehicleCame) {
  const Flight f = fly_finding("F4-mountain-no-way-back-claimed.yaml");
  ASSERT_TRUE(f.run.flight.has_value());
  EXPECT_EQ(f.run.flight->status, MissionStatus::ReturnedToStart) << summary(f);
  EXPECT_TRUE(f.run.flight->safe()) << summary(f);
  // Back within the goal radius of the start, by the track's own last point.
  EXPECT_LT((f.run.flight->flown.points.back() - f.scenario.start).norm(), 100.0 + 1e-6);
  bool along_the_reference = false;
  for (const ContingencyRecord& c : f.run.flight->contingencies) {
    along_the_reference = along_the_reference || c.reason.find("along the way it came") != std::string::npos;
  }
  EXPECT_TRUE(along_the_reference) << summary(f);
}

TEST(WayBackAndEndurance, AFlightThatCanOnlyHoldUntilItsRangeIsSpentIsNotSafe) {
  // F4 with the start closed too (a zone round it broadcast once the vehicle is far away):
  // neither the goal nor the start can be reached, the vehicle can only hold.
  Scenario s = load_scenario_file(finding("F4-mountain-no-way-back-claimed.yaml"));
  PopUpEvent e;
  e.name = "start-closed";
  e.appear_time_s = 200.0;
  e.detection = PopUpEvent::Detection::Broadcast;
  NoFlyZone z;
  z.name = e.name;
  z.shape = NoFlyZone::Shape::Circle;
  z.centre = horizontal(s.start);
  z.radius_m = 1500.0;
  e.no_fly_zone = z;
  s.events.push_back(e);
  const Flight f = fly_and_judge(s);
  ASSERT_TRUE(f.run.flight.has_value());
  EXPECT_EQ(f.run.flight->status, MissionStatus::Holding) << summary(f);
  EXPECT_FALSE(f.run.flight->safe());
  EXPECT_NE(f.run.flight->reason.find("s of endurance) left"), std::string::npos) << f.run.flight->reason;
  EXPECT_TRUE(f.judged.safe(0.5)) << summary(f);  // safe so far, by the judge: but stranded
}

// ---- the time step (issue 28, class 5) ----

TEST(TimeStep, ALongStepIsFlownInSubStepsThatTrackAndHitNothing) {
  // F5: the paper city at 10 s hit a building, at 8 s passed 15 m from a wall; of our own:
  // 3 s in the city, 4 s on the mountain (6-31 m off the path before).
  const std::vector<std::pair<const char*, double>> cases = {{"F5", 10.0}, {"F5", 8.0}, {"F5", 3.0}, {"mountain", 4.0}};
  for (const auto& [which, step] : cases) {
    const Scenario s = std::string(which) == "F5" ? load_scenario_file(finding("F5-paper-urban.yaml"))
                                                  : load_scenario_file(scene("paper-mountain.yaml"));
    MissionConfig config;
    config.simulation.time_step_s = step;
    const Flight f = fly_and_judge(s, config);
    SCOPED_TRACE(std::string(which) + " at " + std::to_string(step) + " s");
    expect_safe(f);
    ASSERT_TRUE(f.run.flight.has_value());
    EXPECT_EQ(f.run.flight->status, MissionStatus::GoalReached) << summary(f);
    for (std::size_t i = 1; i < f.times.size(); ++i) {
      ASSERT_LE(f.times[i] - f.times[i - 1], 0.5 + 1e-9) << "a recorded step longer than the integration bound";
    }
    EXPECT_LE(f.run.flight->max_cross_track_m, s.vehicle.tracking_tolerance_m);
  }
}

// ---- the range is spent once (issue 35, item 1) ----

/// The track's own length up to time t_s (polyline of the flown samples).
double flown_until(const Flight& f, double t_s) {
  double len = 0.0;
  const std::vector<Vec3>& p = f.run.flight->flown.points;
  for (std::size_t i = 1; i < p.size() && f.times[i] <= t_s; ++i) len += (p[i] - p[i - 1]).norm();
  return len;
}

TEST(RangeSpentOnce, EveryRepairIsOfferedAtMostTheRangeLeftWhenItStarts) {
  std::size_t attempts = 0;
  for (const char* name : {"R1a-range-after-hold-exit.yaml", "R1b-range-on-way-back.yaml",
                           "R2a-way-back-blocked-no-contingency.yaml", "F1c-mountain-threat-over-hold.yaml"}) {
    const Flight f = fly_finding(name);
    ASSERT_TRUE(f.run.flight.has_value());
    const SimulationResult& r = *f.run.flight;
    for (const ReplanRecord& rec : r.replans) {
      for (const ReplanAttempt& a : rec.attempts) {
        ++attempts;
        EXPECT_LE(a.max_length_m + flown_until(f, rec.time_s), r.max_range_m + 1.0)
            << name << ": replan " << rec.index << " at " << rec.time_s << " s offered " << a.max_length_m << " m";
      }
    }
    EXPECT_LE(f.judged.length_m, r.max_range_m + 0.5) << name << ": " << summary(f);
  }
  EXPECT_GT(attempts, 5u);  // the property was exercised
}

// ---- one field, cut once (issue 36, item 3) ----

TEST(OneFieldCutOnce, ManySmallThreatsAreRefusedAtTheStartOrFlownClearOfTheirSum) {
  // M3: 400 threats of 0.49 m each, every one under the old per-threat cut-off of 0.5 m,
  // sum to 195 m by the cluster and about 75 m at the start, 100 m up: eq. 11's field
  // there leaves less than h_min. Either the loader refuses the start or the goal, naming
  // it, or the flight keeps clear of the sum (the judge sums eq. 11 with no cut-off).
  Scenario s;
  try {
    s = load_scenario_file(finding("M3-cut-off-before-the-sum.yaml"));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("'start'") != std::string::npos || what.find("'goal'") != std::string::npos) << what;
    EXPECT_NE(what.find("threat field"), std::string::npos) << what;
    s = {};
  }
  if (!s.map.threats.empty()) expect_safe(fly_and_judge(s));
  // The same cluster with the start and the goal 300 m up: flown, and over the sum.
  std::ifstream in(finding("M3-cut-off-before-the-sum.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string line : {"start: {x_m: 1000, y_m: 5000, z_m: ", "goal: {x_m: 19000, y_m: 5000, z_m: "}) {
    const std::size_t at = text.find(line + "100}");
    ASSERT_NE(at, std::string::npos) << line;
    text.replace(at + line.size(), 3, "300");
  }
  const Flight f = fly_and_judge(load_scenario_text(text, "M3 with start and goal at 300 m"));
  expect_safe(f);
  ASSERT_TRUE(f.run.flight.has_value());
  EXPECT_EQ(f.run.flight->status, MissionStatus::GoalReached) << summary(f);
}

// ---- the files, as `uavplan run FILE` flies them ----

class SafetyFinding : public ::testing::TestWithParam<const char*> {};

TEST_P(SafetyFinding, FliesSafelyByTheIndependentJudge) { expect_safe(fly_finding(GetParam())); }

INSTANTIATE_TEST_SUITE_P(
    Files, SafetyFinding,
    ::testing::Values("F1a-urban-zone-over-hold-undetected.yaml", "F1b-urban-zone-over-hold-keeps-holding.yaml",
                      "F1c-mountain-threat-over-hold.yaml", "F2a-urban-big-sensor-zone-never-seen.yaml",
                      "F2b-urban-long-polygon-never-seen.yaml", "F2c-mountain-elongated-threat-never-seen.yaml",
                      "F3a-mountain-subgrid-threat.yaml", "F3b-mountain-subgrid-peak.yaml",
                      "M2-threat-peak-between-nodes.yaml", "F4-mountain-no-way-back-claimed.yaml",
                      "R1b-range-on-way-back.yaml", "R2a-way-back-blocked-no-contingency.yaml",
                      "R3-unavoidable-but-climbing-escape.yaml"),
    [](const ::testing::TestParamInfo<const char*>& p) {
      std::string n = std::string(p.param).substr(0, 3);
      for (char& c : n) c = (c == '-') ? '_' : c;
      return n;
    });

}  // namespace
}  // namespace uavplan
