// Decisions in time (docs/simulation.md, issue 34): a replan decision is given
// min(cap, fraction x time to contact) of simulated time, the vehicle flies on along its
// plan meanwhile, and the decision is made from where the vehicle is then. Measured here
// on a straight flight at constant speed, where the arithmetic is the test's own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_test_support.hpp"
#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {
namespace {

using test::SidestepReplanner;

struct Scene {
  EquivalentDigitalMap map{test::flat_spec(), test::test_vehicle().certified_lateral_margin_m()};
  VehicleLimits vehicle = test::test_vehicle();
  CostWeights weights{};
};

// A broadcast zone across the straight reference (y = 0, from x = 1 km), known at 60 s.
constexpr double zone_x = 25000.0, zone_r = 1200.0, appear_s = 60.0;

std::vector<PopUpEvent> zone() {
  return {test::zone_event("atc", zone_x, 0.0, zone_r, appear_s, PopUpEvent::Detection::Broadcast)};
}

std::size_t column(const Trajectory& t, std::string_view name) {
  const auto it = std::find(t.extra_columns.begin(), t.extra_columns.end(), name);
  return static_cast<std::size_t>(it - t.extra_columns.begin());
}

double time_of(const Trajectory& t, std::size_t i) { return t.extra(i, column(t, "t")); }

/// The index of the flown sample at time `s` (within 1e-9), or the sample count.
std::size_t sample_at(const Trajectory& t, double s) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::abs(time_of(t, i) - s) <= 1e-9) return i;
  }
  return t.size();
}

SimulationResult fly(const Scene& scene, SimulationOptions options, SidestepReplanner& local,
                     std::span<const PopUpEvent> events, std::uint64_t seed = 5) {
  const FlightSimulator sim(scene.map, scene.vehicle, scene.weights, options);
  return sim.run(test::straight_reference(), events, &local, nullptr, seed);
}

/// Where the straight plan first comes within the zone's inflated radius, flight time
/// from x: the zone's edge less the map's lateral margin, at constant speed.
double contact_s_from(const Scene& scene, double x) {
  return (zone_x - zone_r - scene.vehicle.certified_lateral_margin_m() - x) / scene.vehicle.speed_mps;
}

TEST(DecisionTime, TheBudgetIsTheLesserOfTheCapAndAFractionOfTheTimeToContact) {
  const Scene scene;
  const std::vector<PopUpEvent> events = zone();
  SimulationOptions options;
  options.decision_time_cap_s = 100.0;  // the fraction decides
  options.decision_time_fraction = 0.1;
  SidestepReplanner local;
  const SimulationResult r = fly(scene, options, local, events);
  ASSERT_EQ(r.replans.size(), 1u);
  const ReplanRecord& rec = r.replans[0];
  EXPECT_NEAR(rec.asked_s, appear_s, 1e-9);
  const std::size_t asked = sample_at(r.flown, rec.asked_s);
  ASSERT_LT(asked, r.flown.size());
  const double expected_contact = contact_s_from(scene, r.flown.points[asked].x());
  // The plan is checked in pieces: its first unsafe point is found within a few metres.
  EXPECT_NEAR(rec.contact_s, expected_contact, 20.0 / scene.vehicle.speed_mps);
  EXPECT_GT(rec.contact_s, 300.0);  // the zone is far ahead: the fraction, not the cap, binds
  // Never later than the straight line to the zone's edge allows.
  ASSERT_EQ(r.detections.size(), 1u);
  // ... less the certified margin, which the vehicle must not enter while it decides.
  EXPECT_LE(rec.contact_s,
            (r.detections[0].distance_m - scene.vehicle.certified_lateral_margin_m()) / scene.vehicle.speed_mps + 1e-9);
  EXPECT_NEAR(rec.budget_s, 0.1 * rec.contact_s, 1e-9);
  EXPECT_NEAR(rec.time_s, rec.asked_s + rec.budget_s, 1e-9);
  EXPECT_TRUE(rec.accepted) << rec.reason;
  EXPECT_TRUE(r.success()) << r.reason;

  // The default: 1 s (a tenth of the time to contact is far more).
  SidestepReplanner again;
  const SimulationResult d = fly(scene, SimulationOptions{}, again, events);
  ASSERT_EQ(d.replans.size(), 1u);
  EXPECT_NEAR(d.replans[0].budget_s, 1.0, 1e-9);
  EXPECT_NEAR(d.replans[0].contact_s, rec.contact_s, 1e-9);
  EXPECT_TRUE(d.success()) << d.reason;

  // Either option zero: decided at once, where it was asked for.
  SimulationOptions at_once;
  at_once.decision_time_cap_s = 0.0;
  SidestepReplanner third;
  const SimulationResult z = fly(scene, at_once, third, events);
  ASSERT_EQ(z.replans.size(), 1u);
  EXPECT_EQ(z.replans[0].budget_s, 0.0);
  EXPECT_NEAR(z.replans[0].time_s, z.replans[0].asked_s, 1e-9);
  EXPECT_TRUE(z.success()) << z.reason;
}

TEST(DecisionTime, TheVehicleFliesOnItsPlanForTheBudgetAndTheDetourStartsAheadOfWhereItIsThen) {
  const Scene scene;
  const std::vector<PopUpEvent> events = zone();
  SimulationOptions options;
  options.decision_time_cap_s = 100.0;
  SidestepReplanner local;
  const SimulationResult r = fly(scene, options, local, events);
  ASSERT_EQ(r.replans.size(), 1u);
  const ReplanRecord& rec = r.replans[0];
  ASSERT_TRUE(rec.accepted) << rec.reason;
  ASSERT_GT(rec.budget_s, 10.0);
  const std::size_t asked = sample_at(r.flown, rec.asked_s);
  const std::size_t ready = sample_at(r.flown, rec.asked_s + rec.budget_s);
  ASSERT_LT(asked, r.flown.size());
  ASSERT_LT(ready, r.flown.size()) << "no flown sample when the decision was ready";
  // Meanwhile it flew straight on along y = 0 at its speed: no turn before the decision.
  const double v = scene.vehicle.speed_mps;
  for (std::size_t i = asked; i <= ready; ++i) {
    EXPECT_NEAR(r.flown.points[i].y(), 0.0, 1.0) << "sample " << i;
    EXPECT_NEAR(r.flown.points[i].x(), r.flown.points[asked].x() + v * (time_of(r.flown, i) - rec.asked_s), 1.0);
  }
  // The decision was made from there, and its detour starts ahead of it (at least the
  // two steps of the shortest lead), not behind.
  EXPECT_LT((rec.position - r.flown.points[ready]).norm(), 1e-9);
  EXPECT_GE(rec.local_start.x(), r.flown.points[ready].x() + 2.0 * v * options.time_step_s - 1.0);
  // The same flight without the zone is the same up to then: the zone changed nothing
  // before the decision was ready.
  SidestepReplanner unused;
  const SimulationResult calm = fly(scene, options, unused, {});
  for (std::size_t i = 0; i < ready; ++i) {
    ASSERT_LT(i, calm.flown.size());
    EXPECT_EQ(r.flown.points[i], calm.flown.points[i]) << "sample " << i;
  }
  EXPECT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(r.flown_verdict.count(ViolationKind::NoFlyZone), 0u);
}

TEST(DecisionTime, WithTheDefaultBudgetTheLeadIsCountedFromWhereTheDecisionWasAskedFor) {
  const Scene scene;
  const std::vector<PopUpEvent> events = zone();
  SidestepReplanner local;
  const SimulationOptions options;
  const SimulationResult r = fly(scene, options, local, events);
  ASSERT_EQ(r.replans.size(), 1u);
  const ReplanRecord& rec = r.replans[0];
  ASSERT_TRUE(rec.accepted) << rec.reason;
  const std::size_t asked = sample_at(r.flown, rec.asked_s);
  ASSERT_LT(asked, r.flown.size());
  EXPECT_GE(rec.local_start.x(),
            r.flown.points[asked].x() + scene.vehicle.speed_mps * options.replan_lead_time_s - 1.0);
  // And it is still a step's flight ahead of where the vehicle was when it decided.
  EXPECT_GE(rec.local_start.x(), rec.position.x() + scene.vehicle.speed_mps * options.time_step_s);
}

TEST(DecisionTime, TheSameSeedFliesTheSameFlightWithADecisionBudget) {
  const Scene scene;
  const std::vector<PopUpEvent> events = zone();
  SimulationOptions options;
  options.decision_time_cap_s = 100.0;
  SidestepReplanner a, b;
  const SimulationResult ra = fly(scene, options, a, events, 9);
  const SimulationResult rb = fly(scene, options, b, events, 9);
  ASSERT_EQ(ra.replans.size(), 1u);
  ASSERT_EQ(rb.replans.size(), 1u);
  EXPECT_EQ(ra.flown.points, rb.flown.points);
  EXPECT_EQ(ra.flown.extra_values, rb.flown.extra_values);
  EXPECT_EQ(ra.final_waypoints, rb.final_waypoints);
  EXPECT_EQ(ra.replans[0].budget_s, rb.replans[0].budget_s);
  EXPECT_EQ(a.seeds, b.seeds);
}

TEST(DecisionTime, OnTheMeasuredClockTheBudgetIsTheDecisionsDeadlineAndOnTheSimulatedOneItIsNot) {
  const Scene scene;
  const std::vector<PopUpEvent> events = zone();
  SimulationOptions options;
  options.decision_time_cap_s = 1e-9;  // spent before the first call
  options.decision_clock = DecisionClock::Measured;
  SidestepReplanner cut;
  const SimulationResult m = fly(scene, options, cut, events);
  ASSERT_EQ(m.replans.size(), 1u);
  // No call of the replan started (the hold's retries later are decisions of their own,
  // with no budget of the flight's).
  EXPECT_TRUE(m.replans[0].attempts.empty());
  EXPECT_FALSE(m.replans[0].accepted);
  EXPECT_NE(m.replans[0].reason.find("budget ran out"), std::string::npos) << m.replans[0].reason;
  EXPECT_TRUE(m.replans[0].late);
  // The contingency answered, and kept clear of the zone.
  EXPECT_FALSE(m.contingencies.empty());
  EXPECT_EQ(m.flown_verdict.count(ViolationKind::NoFlyZone), 0u);

  options.decision_clock = DecisionClock::Simulated;
  SidestepReplanner free;
  const SimulationResult s = fly(scene, options, free, events);
  ASSERT_EQ(s.replans.size(), 1u);
  EXPECT_FALSE(s.replans[0].attempts.empty());
  EXPECT_TRUE(s.replans[0].accepted) << s.replans[0].reason;
  EXPECT_TRUE(s.success()) << s.reason;
}

// Found by review: a nearer event broadcast while a decision is pending must bring the
// decision forward. It used to keep the first event's (later) time, and the vehicle flew on
// through the second zone meanwhile.
TEST(DecisionTime, ANearerEventFoundWhileADecisionIsPendingBringsItForward) {
  const Scene scene;
  SimulationOptions options;
  options.decision_time_cap_s = 100.0;  // the far zone alone leaves about 40 s
  const double v = scene.vehicle.speed_mps;

  SidestepReplanner first;
  const std::vector<PopUpEvent> far = zone();
  const SimulationResult alone = fly(scene, options, first, far);
  ASSERT_EQ(alone.replans.size(), 1u);
  const double far_due_s = alone.replans[0].time_s;
  const double near_s = appear_s + 5.0;
  ASSERT_GT(far_due_s, near_s + 20.0);
  const std::size_t at_near = sample_at(alone.flown, near_s);
  ASSERT_LT(at_near, alone.flown.size());
  // Where the vehicle is when the second zone is broadcast (the flight is the same up to
  // then), and the zone 1.2 km ahead of it: 18 s away, less the margin.
  const Vec3 there = alone.flown.points[at_near];
  const double near_x = there.x() + 1200.0, near_r = 300.0;
  std::vector<PopUpEvent> both = far;
  both.push_back(test::zone_event("near", near_x, 0.0, near_r, near_s, PopUpEvent::Detection::Broadcast));

  SidestepReplanner second;
  const SimulationResult r = fly(scene, options, second, both);
  ASSERT_FALSE(r.replans.empty());
  const double contact_s = (near_x - near_r - scene.vehicle.certified_lateral_margin_m() - there.x()) / v;
  // Decided no later than a tenth of the near zone's time to contact after it was found
  // (one 0.5 s poll of slack for when it is found).
  EXPECT_LE(r.replans[0].time_s, near_s + 0.5 + 0.1 * contact_s + 1e-6);
  EXPECT_LT(r.replans[0].time_s, far_due_s);
  // The test's own distance: the flown track never comes within the bare lateral clearance
  // of the near zone's circle, whatever the decision answered.
  double least_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.flown.size(); ++i) {
    const double d = std::hypot(r.flown.points[i].x() - near_x, r.flown.points[i].y()) - near_r;
    least_m = std::min(least_m, d);
  }
  EXPECT_GE(least_m, scene.vehicle.min_lateral_clearance_m) << r.reason;
}

TEST(DecisionTime, ClocksAreNamed) {
  EXPECT_EQ(decision_clock_named("simulated"), DecisionClock::Simulated);
  EXPECT_EQ(decision_clock_named("measured"), DecisionClock::Measured);
  EXPECT_FALSE(decision_clock_named("wall").has_value());
  EXPECT_EQ(to_string(DecisionClock::Measured), "measured");
  EXPECT_EQ(to_string(DecisionClock::Simulated), "simulated");
}

}  // namespace
}  // namespace uavplan
