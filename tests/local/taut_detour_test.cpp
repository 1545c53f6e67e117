// A certified detour pulled taut (taut_detour.hpp, DeLocalReplannerOptions::taut_pull):
// the safety of what the pull returns is measured here with the tests' own arithmetic
// (distance to the zone along the flown legs and fillets, height over the flat ground),
// not by the validator that decided to keep it.
#include "uavplan/local/taut_detour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../support/circle_zone.hpp"
#include "local_test_worlds.hpp"
#include "uavplan/local/de_local_replanner.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

/// A no-fly zone of 1 km radius on the reference at (10 km, 10 km), from the ground up,
/// over flat ground at 0 m.
constexpr double zone_x = 10000.0, zone_y = 10000.0, zone_r = 1000.0;

LocalWorld zone_world() {
  MapSpec spec = test::flat_20km();
  spec.no_fly_zones.push_back(test_support::circle_zone("zone", zone_x, zone_y, zone_r));
  return LocalWorld(spec, VehicleLimits{});
}

/// A detour as a lattice leaves one: a staircase round the zone's north side on headings
/// 0 and 26.6 degrees, 1-1.1 km legs, at 200 m (the reference's altitude).
std::vector<Vec3> staircase() {
  const double xy[][2] = {{4000, 10000},  {5000, 10500},  {6000, 10500},  {7000, 11000},
                          {8000, 11000},  {9000, 11500},  {11000, 11500}, {12000, 11000},
                          {13000, 11000}, {14000, 10500}, {15000, 10500}, {16000, 10000}};
  std::vector<Vec3> d;
  for (const auto& p : xy) d.emplace_back(p[0], p[1], 200.0);
  return d;
}

/// `detour` as a replanner's success, with the verdict and cost a replanner reports.
LocalResult success_of(const LocalProblem& p, std::vector<Vec3> detour) {
  LocalResult r;
  r.status = LocalStatus::Success;
  r.detour = std::move(detour);
  std::vector<Vec3> joined{p.approach_from};
  joined.insert(joined.end(), r.detour.begin(), r.detour.end());
  joined.push_back(p.depart_to);
  const double fixed = (p.local_start - p.approach_from).norm() + (p.depart_to - p.local_goal).norm();
  r.verdict = p.validator.validate(joined, ValidationScope::detour(p.max_length_m + fixed));
  r.cost = p.cost.evaluate(r.detour);
  return r;
}

double length_m(const std::vector<Vec3>& q) {
  double l = 0.0;
  for (std::size_t k = 1; k < q.size(); ++k) l += (q[k] - q[k - 1]).norm();
  return l;
}

/// Horizontal distance from the zone's centre to the segment a-b.
double centre_to_segment_m(const Vec2& a, const Vec2& b) {
  const Vec2 c(zone_x, zone_y), ab = b - a;
  const double t = std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - c).norm();
}

/// Least horizontal distance from the zone's edge to the flown path: each corner of
/// approach_from + detour + depart_to rounded by a circular arc of the vehicle's turn
/// radius tangent to both legs, the legs straight in between. Sampled every metre or so
/// on the arcs; exact on the straight parts.
double zone_distance_m(const LocalProblem& p, const std::vector<Vec3>& detour) {
  std::vector<Vec2> q{horizontal(p.approach_from)};
  for (const Vec3& v : detour) q.push_back(horizontal(v));
  q.push_back(horizontal(p.depart_to));
  const double radius = p.vehicle.turn_radii().horizontal_m;
  std::vector<Vec2> in(q.size()), out(q.size());  // where each leg's straight part ends
  in.front() = q.front();
  out.back() = q.back();
  double least = 1e18;
  const Vec2 c(zone_x, zone_y);
  for (std::size_t k = 1; k + 1 < q.size(); ++k) {
    const Vec2 u1 = (q[k] - q[k - 1]).normalized(), u2 = (q[k + 1] - q[k]).normalized();
    const double turn = std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));
    const double tangent = radius * std::tan(0.5 * turn);
    out[k] = q[k] - tangent * u1;
    in[k] = q[k] + tangent * u2;
    if (turn < 1e-9) continue;
    const double side = u1.x() * u2.y() - u1.y() * u2.x() > 0.0 ? 1.0 : -1.0;  // left turn: centre on the left
    const Vec2 centre = out[k] + side * radius * Vec2(-u1.y(), u1.x());
    const int samples = std::max(2, int(radius * turn));
    for (int s = 0; s <= samples; ++s) {
      const double a = side * turn * double(s) / double(samples);
      const Vec2 r = out[k] - centre;
      const Vec2 on(centre.x() + std::cos(a) * r.x() - std::sin(a) * r.y(),
                    centre.y() + std::sin(a) * r.x() + std::cos(a) * r.y());
      least = std::min(least, (on - c).norm() - zone_r);
    }
  }
  out.front() = q.front();
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    least = std::min(least, centre_to_segment_m(k == 0 ? q.front() : in[k], out[k + 1]) - zone_r);
  }
  return least;
}

/// The lowest height over the flat ground at 0 m: every point of a leg, and of a fillet
/// (inside the triangle of its corner), is at least as high as the lowest waypoint.
double lowest_height_m(const std::vector<Vec3>& detour) {
  double h = 1e18;
  for (const Vec3& v : detour) h = std::min(h, v.z());
  return h;
}

TEST(TautDetour, AStaircaseRoundAZoneIsPulledTautAndStaysClear) {
  const LocalWorld w = zone_world();
  const LocalProblem p = w.problem();
  LocalResult r = success_of(p, staircase());
  ASSERT_TRUE(r.verdict.feasible());  // the staircase itself is a certified detour
  const double before_m = length_m(r.detour);
  ASSERT_GT(zone_distance_m(p, r.detour), w.vehicle.min_lateral_clearance_m);

  ASSERT_TRUE(pull_detour_taut(p, r, std::chrono::steady_clock::time_point::max()));
  EXPECT_EQ(r.status, LocalStatus::Success);
  ASSERT_GE(r.detour.size(), 2u);
  EXPECT_EQ(r.detour.front(), p.local_start);
  EXPECT_EQ(r.detour.back(), p.local_goal);
  EXPECT_LT(r.detour.size(), staircase().size());  // corners of the staircase gone
  const double after_m = length_m(r.detour);
  EXPECT_LT(after_m, before_m - 100.0) << before_m << " -> " << after_m;
  EXPECT_NEAR(r.cost.length_m, after_m, 1e-6);  // the result's cost is the returned detour's
  EXPECT_TRUE(r.verdict.feasible());
  // Still clear, by the flown path's own geometry: the lateral margin from the zone's
  // edge, and h_min over the ground.
  EXPECT_GE(zone_distance_m(p, r.detour), w.vehicle.min_lateral_clearance_m);
  EXPECT_GE(lowest_height_m(r.detour), w.vehicle.min_clearance_m);
  // Taut means near the zone: the staircase kept 500 m from it, the pulled detour much less.
  EXPECT_LT(zone_distance_m(p, r.detour), 250.0);
}

TEST(TautDetour, ACutThroughTheZoneIsRefusedAndDesAnswerStands) {
  const LocalWorld w = zone_world();
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o;
  o.de.max_generations = 150;  // the stop never depends on the clock
  o.taut_pull = false;         // DE's answer as it was, to compare with
  const LocalResult de = DeLocalReplanner(o).replan(p);
  ASSERT_EQ(de.status, LocalStatus::Success) << de.reason;
  ASSERT_GE(de.detour.size(), 3u);
  // The pull's most tempting candidate: DE's corners cut, straight from local_start to
  // local_goal, through the zone (by the test's own arithmetic) and far cheaper.
  const std::vector<Vec3> cut{p.local_start, p.local_goal};
  ASSERT_LT(zone_distance_m(p, cut), -zone_r + 1.0);
  ASSERT_LT(p.cost.evaluate(cut).total, de.cost.total - 100.0);
  LocalResult r = de;
  EXPECT_FALSE(adopt_if_certified_and_cheaper(p, cut, r));
  EXPECT_EQ(r.status, LocalStatus::Success);
  EXPECT_EQ(r.detour, de.detour);
  EXPECT_EQ(r.cost.total, de.cost.total);
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_GE(zone_distance_m(p, r.detour), w.vehicle.min_lateral_clearance_m);
  // A candidate that leaves the reference elsewhere is no detour of it, certified or not.
  std::vector<Vec3> elsewhere = de.detour;
  elsewhere.front() += Vec3(0.0, 0.0, 10.0);
  EXPECT_FALSE(adopt_if_certified_and_cheaper(p, elsewhere, r));
  EXPECT_EQ(r.detour, de.detour);
}

TEST(TautDetour, TheReplannerReturnsItsPulledDetourWithItsOwnVerdictAndCost) {
  const LocalWorld w = zone_world();
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o;
  o.de.max_generations = 150;
  const LocalResult taut = DeLocalReplanner(o).replan(p);
  o.taut_pull = false;
  const LocalResult slack = DeLocalReplanner(o).replan(p);
  ASSERT_EQ(taut.status, LocalStatus::Success) << taut.reason;
  ASSERT_EQ(slack.status, LocalStatus::Success) << slack.reason;
  // The same evolution (same seed) before the pull: the pull was taken, so it is cheaper.
  EXPECT_NE(taut.reason.find("pulled taut"), std::string::npos) << taut.reason;
  EXPECT_EQ(slack.reason.find("pulled taut"), std::string::npos) << slack.reason;
  EXPECT_LT(taut.cost.total, slack.cost.total);
  EXPECT_NE(taut.detour, slack.detour);
  EXPECT_NEAR(taut.cost.total, p.cost.evaluate(taut.detour).total, 1e-9);
  EXPECT_TRUE(taut.verdict.feasible());
  EXPECT_GE(zone_distance_m(p, taut.detour), w.vehicle.min_lateral_clearance_m);
  EXPECT_GE(lowest_height_m(taut.detour), w.vehicle.min_clearance_m);
  EXPECT_EQ(DeLocalReplanner(o).name(), "de-slack");  // no CLI name passes for it
}

TEST(TautDetour, NothingIsPulledAfterAStopOrPastTheDeadline) {
  const LocalWorld w = zone_world();
  LocalProblem p = w.problem();
  const LocalResult staircase_result = success_of(p, staircase());
  ASSERT_TRUE(staircase_result.verdict.feasible());
  LocalResult late = staircase_result;
  EXPECT_FALSE(pull_detour_taut(p, late, std::chrono::steady_clock::now()));
  EXPECT_EQ(late.detour, staircase_result.detour);
  std::atomic<int> stop{1};
  p.stop = StopToken(&stop);
  LocalResult stopped = staircase_result;
  EXPECT_FALSE(pull_detour_taut(p, stopped, std::chrono::steady_clock::time_point::max()));
  EXPECT_EQ(stopped.detour, staircase_result.detour);
  EXPECT_EQ(stopped.status, LocalStatus::Success);
}

}  // namespace
}  // namespace uavplan
