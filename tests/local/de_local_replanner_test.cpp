#include "uavplan/local/de_local_replanner.hpp"

#include <gtest/gtest.h>

#include <atomic>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../support/circle_zone.hpp"
#include "local_test_worlds.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/local/detour_objective.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

/// Replanner options for tests: the stop never depends on the clock (a generous budget
/// and a generation limit), so the result is the same under any sanitizer or load.
DeLocalReplannerOptions test_options() {
  DeLocalReplannerOptions o;
  o.de.max_generations = 150;
  return o;
}

/// test_options() with the lattice frame off: the chord frame alone.
DeLocalReplannerOptions chord_frame_only() {
  DeLocalReplannerOptions o = test_options();
  o.lattice_frame_budget_fraction = 0.0;
  return o;
}

/// `o` with the chord frame boxed in against the tower world's tower (a few metres
/// sideways, ten up) and stopped after 20 generations: no chord-frame member is feasible.
DeLocalReplannerOptions boxed_in(DeLocalReplannerOptions o) {
  o.de.max_generations = 20;
  o.lateral_bound_m = 5.0;
  o.climb_bound_m = 10.0;
  return o;
}

/// The detour joined to the reference at both ends passes the validator.
void expect_valid_join(const LocalProblem& p, const LocalResult& r) {
  ASSERT_GE(r.detour.size(), 2u);
  EXPECT_EQ(r.detour.front(), p.local_start);
  EXPECT_EQ(r.detour.back(), p.local_goal);
  std::vector<Vec3> all{p.approach_from};
  all.insert(all.end(), r.detour.begin(), r.detour.end());
  all.push_back(p.depart_to);
  const ValidationReport report = p.validator.validate(all, std::nullopt);
  EXPECT_TRUE(report.feasible()) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_LE(polyline_length_m(r.detour), p.max_length_m + 1e-6);
  EXPECT_NEAR(r.cost.total, p.cost.evaluate(r.detour).total, 1e-9);
}

double max_lateral_m(const LocalResult& r) {
  double m = 0.0;
  for (const Vec3& q : r.detour) m = std::max(m, std::abs(q.y() - 10000.0));
  return m;
}

double max_altitude_m(const LocalResult& r) {
  double m = 0.0;
  for (const Vec3& q : r.detour) m = std::max(m, q.z());
  return m;
}

TEST(DeLocalReplanner, StatusNames) {
  EXPECT_EQ(to_string(LocalStatus::Success), "success");
  EXPECT_EQ(to_string(LocalStatus::Infeasible), "infeasible");
  EXPECT_EQ(to_string(LocalStatus::Budget), "budget");
  // One spelling in metrics.json and the peers JSON alike (issue 32).
  EXPECT_EQ(to_string(LocalStatus::InvalidProblem), "invalid-problem");
}

TEST(DeLocalReplanner, ClearChordIsKeptNearlyStraight) {
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  // The chord itself is among the starting members, and nothing beats it.
  EXPECT_NEAR(r.cost.length_m, (p.local_goal - p.local_start).norm(), 1e-6);
}

TEST(DeLocalReplanner, ClimbsOverALowWideRidge) {
  const LocalWorld w(test::ridge_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  ASSERT_FALSE(p.validator.segment_ok(p.local_start, p.local_goal));
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  EXPECT_GE(max_altitude_m(r), 300.0 + 40.0);
  EXPECT_LE(max_altitude_m(r), 1000.0);
  // Going over costs a few hundred metres of climb, not a long way round.
  EXPECT_LT(r.cost.length_m, 1.1 * (p.local_goal - p.local_start).norm());
}

TEST(DeLocalReplanner, GoesAroundATowerAboveTheCeiling) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  EXPECT_GT(max_lateral_m(r), 850.0);
}

TEST(DeLocalReplanner, ADetourItCannotFindComesWithTheFullVerdict) {
  // Boxed in (a few metres sideways, ten up) against a tower above the ceiling, no member
  // is feasible: the winner must carry validate()'s whole report, every violation with its
  // amount and place, not the screen that only decided it was rejected.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = boxed_in(test_options());
  o.lattice_frame_budget_fraction = 0.0;  // the chord frame alone (the lattice would rescue it)
  ASSERT_GT(o.finalists, 0u);
  const LocalResult r = DeLocalReplanner(o).replan(p);
  ASSERT_NE(r.status, LocalStatus::Success);
  const ValidationReport full = judge_local_detour(p, r.detour);
  ASSERT_FALSE(full.feasible());
  ASSERT_EQ(r.verdict.violations.size(), full.violations.size());
  for (std::size_t k = 0; k < full.violations.size(); ++k) {
    EXPECT_EQ(r.verdict.violations[k].kind, full.violations[k].kind);
    EXPECT_EQ(r.verdict.violations[k].segment, full.violations[k].segment);
    EXPECT_EQ(r.verdict.violations[k].amount, full.violations[k].amount);
    EXPECT_EQ(r.verdict.violations[k].where, full.violations[k].where);
  }
  EXPECT_EQ(r.verdict.min_clearance_m, full.min_clearance_m);
}

// Boxed in against the tower no chord-frame candidate is feasible: the frame ends after
// give_up_generations generations, without the polish (the starting members and 20
// generations of 40 trials), and its answer is reported as unsolved, not as a budget cut.
TEST(DeLocalReplanner, AFrameWithNothingFeasibleIsGivenUpAfterItsGenerations) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = boxed_in(test_options());
  o.lattice_frame_budget_fraction = 0.0;  // the chord frame alone (the lattice would rescue it)
  o.de.max_generations = 150;
  ASSERT_EQ(o.give_up_generations, 20u);  // the default
  const LocalResult r = DeLocalReplanner(o).replan(p);
  EXPECT_EQ(r.status, LocalStatus::Infeasible) << r.reason;
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_FALSE(judge_local_detour(p, r.detour).feasible());
  EXPECT_EQ(r.stop_reason, "gave up");
  EXPECT_EQ(r.iterations, 20u);
  EXPECT_EQ(r.evaluations, o.de.population * 21);
  // Without the give-up the same frame evolves on, and still finds nothing.
  DeLocalReplannerOptions on = o;
  on.give_up_generations = 0;
  const LocalResult longer = DeLocalReplanner(on).replan(p);
  EXPECT_NE(longer.status, LocalStatus::Success);
  EXPECT_GT(longer.iterations, 20u);
  EXPECT_NE(longer.stop_reason, "gave up");
}

// A retry from a hold asks for more work (LocalProblem::work_scale): the generations and
// the give-up scale with it, so a frame cut at 10 generations in flight evolves 30.
TEST(DeLocalReplanner, AWorkScaleMultipliesTheCounts) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  DeLocalReplannerOptions o = boxed_in(test_options());
  o.lattice_frame_budget_fraction = 0.0;  // the chord frame alone
  o.de.max_generations = 10;
  o.give_up_generations = 0;
  LocalProblem p = w.problem();
  const LocalResult in_flight = DeLocalReplanner(o).replan(p);
  p.work_scale = 3.0;
  const LocalResult from_a_hold = DeLocalReplanner(o).replan(p);
  EXPECT_EQ(in_flight.stop_reason, "generation limit");
  EXPECT_EQ(in_flight.iterations, 10u);
  EXPECT_EQ(from_a_hold.stop_reason, "generation limit");
  EXPECT_EQ(from_a_hold.iterations, 30u);
  p.work_scale = 0.5;  // below 1 reads as 1
  EXPECT_EQ(DeLocalReplanner(o).replan(p).iterations, 10u);
}

// A frame that finds a feasible candidate is never given up: the tower's detour, found
// with and without the give-up, is the same from the same work.
TEST(DeLocalReplanner, AFrameThatFindsAFeasibleCandidateIsNotGivenUp) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions off = test_options();
  off.give_up_generations = 0;
  const LocalResult with = DeLocalReplanner(test_options()).replan(p);
  const LocalResult without = DeLocalReplanner(off).replan(p);
  ASSERT_EQ(with.status, LocalStatus::Success) << with.reason;
  expect_valid_join(p, with);
  EXPECT_NE(with.stop_reason, "gave up");
  EXPECT_EQ(with.detour, without.detour);
  EXPECT_EQ(with.evaluations, without.evaluations);
}

TEST(DeLocalReplanner, JoinTurnsAreJudged) {
  // The reference arrives from the south-west at 45 deg and leaves to the south-east: the
  // first and last legs of the detour must bend within 60 deg of those headings.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  LocalProblem p = w.problem();
  p.approach_from = Vec3(2500, 8500, 200);
  p.depart_to = Vec3(17500, 8500, 200);
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
}

TEST(DeLocalReplanner, StartInsideANewThreatFailsClearly) {
  const LocalWorld w(test::threat_on_start_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  ASSERT_FALSE(p.validator.point_ok(p.local_start));
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  EXPECT_EQ(r.status, LocalStatus::Infeasible);
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_NE(r.reason.find("local_start"), std::string::npos) << r.reason;
  // The least-violating escape is still handed back, start and goal in place.
  ASSERT_GE(r.detour.size(), 2u);
  EXPECT_EQ(r.detour.front(), p.local_start);
  EXPECT_EQ(r.detour.back(), p.local_goal);
}

TEST(DeLocalReplanner, InvalidProblems) {
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  DeLocalReplanner de(test_options());
  LocalProblem same = w.problem();
  same.local_goal = same.local_start;
  EXPECT_EQ(de.replan(same).status, LocalStatus::InvalidProblem);
  LocalProblem nan = w.problem();
  nan.local_start.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(de.replan(nan).status, LocalStatus::InvalidProblem);
  LocalProblem no_range = w.problem();
  no_range.max_length_m = 0.0;
  const LocalResult r = de.replan(no_range);
  EXPECT_EQ(r.status, LocalStatus::InvalidProblem);
  EXPECT_FALSE(r.reason.empty());
  // A refusal never carries a verdict that reads as feasible.
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_FALSE(de.replan(same).verdict.feasible());
}

TEST(DeLocalReplanner, BadWorkBoundsAreRefusedNamingTheOption) {
  auto refusal = [](DeLocalReplannerOptions o) -> std::string {
    try {
      DeLocalReplanner de(o);
    } catch (const std::invalid_argument& e) { return e.what(); }
    return {};
  };
  DeLocalReplannerOptions no_expansions;
  no_expansions.lattice_search.node_budget = 0;
  EXPECT_NE(refusal(no_expansions).find("lattice_search.node_budget"), std::string::npos) << refusal(no_expansions);
  DeLocalReplannerOptions chord_only = no_expansions;  // no lattice search: its budget is never used
  chord_only.lattice_frame_budget_fraction = 0.0;
  EXPECT_EQ(refusal(chord_only), "");
  DeLocalReplannerOptions over_one;
  over_one.lattice_frame_budget_fraction = 1.5;
  EXPECT_NE(refusal(over_one).find("lattice_frame_budget_fraction"), std::string::npos) << refusal(over_one);
  DeLocalReplannerOptions small_population;
  small_population.de.population = 3;
  EXPECT_NE(refusal(small_population).find("population"), std::string::npos) << refusal(small_population);
  DeLocalReplannerOptions no_gain_bound;
  no_gain_bound.give_up_improvement = -0.1;
  EXPECT_NE(refusal(no_gain_bound).find("give_up_improvement"), std::string::npos) << refusal(no_gain_bound);
  EXPECT_EQ(refusal(DeLocalReplannerOptions{}), "");
}

TEST(DeLocalReplanner, TheDefaultsWorkIsBoundedByCountsNotTheClock) {
  // The defaults' own counts end every stage (DeLocalReplannerOptions): a budget a
  // thousand times larger gives the same detour from the same work, so a loaded machine
  // (on which the clock would have cut a stage earlier) gives it too. The tower with a
  // threat beside it makes the chord frame work; the boxed-in chord frame makes the
  // lattice frame's rescue (its search, then its evolution) run as well.
  const LocalWorld tower(test::tower_world(), test::ceiling_1000());
  DeLocalReplannerOptions boxed = boxed_in(DeLocalReplannerOptions{});
  boxed.de.max_generations = DeLocalReplannerOptions{}.de.max_generations;
  for (const DeLocalReplannerOptions& o : {DeLocalReplannerOptions{}, boxed}) {
    DeLocalReplanner de(o);
    const LocalResult normal = de.replan(tower.problem(1.0, 3));
    const LocalResult huge = de.replan(tower.problem(1000.0, 3));
    ASSERT_EQ(normal.status, LocalStatus::Success) << normal.reason;
    expect_valid_join(tower.problem(1.0, 3), normal);
    EXPECT_NE(normal.stop_reason, "time budget");
    EXPECT_EQ(normal.detour, huge.detour);
    EXPECT_EQ(normal.evaluations, huge.evaluations);
    EXPECT_EQ(normal.iterations, huge.iterations);
    EXPECT_LE(normal.iterations, 2 * (o.de.max_generations));  // two frames at most
  }
}

TEST(DeLocalReplanner, RangeTooShortIsReportedNotHidden) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  LocalProblem p = w.problem();
  p.max_length_m = (p.local_goal - p.local_start).norm() + 10.0;  // no room to go around
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  EXPECT_NE(r.status, LocalStatus::Success);
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_FALSE(r.reason.empty());
}

TEST(DeLocalReplanner, TinyBudgetStillAnswersHonestly) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem(1e-4);
  DeLocalReplanner de;  // default options: the clock decides
  const LocalResult r = de.replan(p);
  // The 0.1 ms budget is honoured: a bound (scaled for slow builds), not a speed target.
  EXPECT_LT(r.wall_time_s, 0.5 * UAVPLAN_TEST_TIME_SCALE);
  // Either outcome is legitimate here, the clock decides; each must be the honest one.
  EXPECT_EQ(r.status == LocalStatus::Success, r.verdict.feasible()) << r.reason;
  ASSERT_TRUE(r.status == LocalStatus::Success || r.status == LocalStatus::Budget) << r.reason;
  if (r.status == LocalStatus::Success) {
    expect_valid_join(p, r);
  } else {
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST(DeLocalReplanner, SameSeedSameDetour) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  DeLocalReplanner a(test_options()), b(test_options());
  const LocalResult ra = a.replan(w.problem(30.0, 9));
  const LocalResult rb = b.replan(w.problem(30.0, 9));
  EXPECT_EQ(ra.detour, rb.detour);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
}

TEST(DeLocalReplanner, AvoidsExposureWhenItIsCheap) {
  // A tower on the reference and a static threat field on its north side: going round
  // by the south is both feasible and unexposed.
  MapSpec spec = test::tower_world();
  spec.threats.push_back(Threat{"sam", 10000, 12500, 100.0, 1.0, 2.0, 2.0, 1.0});
  const LocalWorld w(spec, test::ceiling_1000(), CostWeights{1.0, 5.0});
  const LocalProblem p = w.problem();
  DeLocalReplanner de(test_options());
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  double mean_dy = 0.0;
  for (const Vec3& q : r.detour) mean_dy += q.y() - 10000.0;
  EXPECT_LT(mean_dy, 0.0);
}

/// The ablation's options: the start and the strategy, generations on or off, no polish
/// (so what is compared is the start and the evolution alone), no clock in the stop.
DeLocalReplannerOptions ablation(DeInitialPopulation start, DeStrategy strategy, std::size_t generations) {
  DeLocalReplannerOptions o = test_options();
  o.initial_population = start;
  o.de.strategy = strategy;
  o.de.max_generations = generations;
  o.polish_evaluations = 0;
  // The chord frame's evolution alone, its answer in its own encoding: no lattice frame
  // (which evolves when the chord frame's detour is dearer than the lattice search's), no pull.
  o.lattice_frame_budget_fraction = 0.0;
  o.taut_pull = false;
  return o;
}

TEST(DeLocalReplanner, UniformStartIgnoresTheStructuredSeeds) {
  // On a clear chord the chord itself is the first seed and nothing beats it: a seeded
  // start with no generations returns it; Algorithm 1's uniform start cannot.
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  const LocalResult seeded =
      DeLocalReplanner(ablation(DeInitialPopulation::Seeded, DeStrategy::RandOneBin, 0)).replan(p);
  ASSERT_EQ(seeded.status, LocalStatus::Success) << seeded.reason;
  EXPECT_NEAR(seeded.cost.length_m, (p.local_goal - p.local_start).norm(), 1e-6);
  const DeLocalReplannerOptions uniform_options = ablation(DeInitialPopulation::Uniform, DeStrategy::RandOneBin, 0);
  const LocalResult uniform = DeLocalReplanner(uniform_options).replan(p);
  const DetourSearchSpace space(p, uniform_options);
  const std::vector<double> x = space.encoding().encode(uniform.detour);
  for (const std::vector<double>& seed : space.initial_members(uniform_options.de.population, p.seed)) {
    double farthest = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) farthest = std::max(farthest, std::abs(x[j] - seed[j]));
    EXPECT_GT(farthest, 1.0);  // not one of the seeds
  }
  EXPECT_GT(uniform.cost.length_m, seeded.cost.length_m + 1.0);
}

TEST(DeLocalReplanner, SeededEvolutionNeverEndsWorseThanItsSeeds) {
  // Greedy selection keeps the best member, so the winner's fitness is at most the best
  // seed's, for every strategy and seed; and the generations do change the answer. Not on
  // every seed: jDE's self-adapted F and CR stall at the best seed on some seeds of this
  // world (2 and 3, and since the map bounds the tower over its cells, 1), so each
  // strategy must beat its seeds on at least one of five.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  LocalProblem p = w.problem();
  for (DeStrategy strategy : {DeStrategy::RandOneBin, DeStrategy::JDE, DeStrategy::Shade}) {
    SCOPED_TRACE(std::string(to_string(strategy)));
    const DeLocalReplannerOptions o = ablation(DeInitialPopulation::Seeded, strategy, 60);
    double best_gain = -std::numeric_limits<double>::infinity();
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
      p.seed = seed;
      const LocalResult r = DeLocalReplanner(o).replan(p);
      ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
      expect_valid_join(p, r);
      const DetourSearchSpace space(p, o);
      DetourObjective fitness(p, space.encoding(), o);
      const double inf = std::numeric_limits<double>::infinity();
      double best_seed = inf;
      for (const std::vector<double>& member : space.initial_members(o.de.population, p.seed)) {
        best_seed = std::min(best_seed, fitness(member, inf));
      }
      const double winner = fitness(space.encoding().encode(r.detour), inf);
      EXPECT_LE(winner, best_seed + 1e-9) << "seed " << seed;
      best_gain = std::max(best_gain, best_seed - winner);
    }
    EXPECT_GT(best_gain, 1.0);  // 60 generations improve on the seeds here
  }
}

TEST(DeLocalReplanner, TheFitnessPenalisesADetourJustInsideTheClearance) {
  // Over flat ground at the datum the clearance floor is 0 m: a detour flown 2 m inside the
  // required clearance (plus the objective's coarse margin) must carry the penalty, one
  // 2 m outside it none, while their lengths differ by about a metre. (The objective
  // settles a leg with one floor bound over its box when it is clear: this is the case
  // where the bound must not settle it.)
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace space(p, o);
  DetourObjective fitness(p, space.encoding(), o);
  const double needed = p.validator.required_clearance_m() + o.coarse_clearance_margin_m;
  auto level_detour = [&](double z) {
    std::vector<Vec3> path{p.local_start};
    for (double x = 5000; x <= 15000; x += 1000) path.push_back({x, 10000, z});
    path.push_back(p.local_goal);
    return path;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3> inside = level_detour(needed - 2.0), outside = level_detour(needed + 2.0);
  const double f_inside = fitness(space.encoding().sample(inside), inf);
  const double f_outside = fitness(space.encoding().sample(outside), inf);
  EXPECT_LT(std::abs(polyline_length_m(inside) - polyline_length_m(outside)), 2.0);
  EXPECT_GT(f_inside, f_outside + 0.5 * (p.local_goal - p.local_start).norm());  // the offset is the chord
  EXPECT_LT(f_outside, 2.0 * polyline_length_m(outside));                        // no penalty: about its length

  // High above the ground, but through a no-fly zone: the floor bound settles the
  // clearance, never the zone.
  MapSpec zoned = test::flat_20km();
  NoFlyZone zone;
  zone.name = "zone";
  zone.shape = NoFlyZone::Shape::Circle;
  zone.centre = {10000, 10000};
  zone.radius_m = 400;
  zone.floor_m = 0;
  zone.ceiling_m = 2000;
  zoned.no_fly_zones = {zone};
  const LocalWorld wz(zoned, test::ceiling_1000());
  const LocalProblem pz = wz.problem();
  const DetourSearchSpace zspace(pz, o);
  DetourObjective zfitness(pz, zspace.encoding(), o);
  const std::vector<Vec3> high = level_detour(needed + 300.0);
  const double f_free = fitness(space.encoding().sample(high), inf);
  const double f_zoned = zfitness(zspace.encoding().sample(high), inf);
  EXPECT_LT(f_free, 2.0 * polyline_length_m(high));
  EXPECT_GT(f_zoned, f_free + 0.5 * (pz.local_goal - pz.local_start).norm());
}

TEST(DeLocalReplanner, TheFitnessKeepsThePlansDistanceFromTheMapEdge) {
  // A reference 10 m inside the northern edge of the map: a detour 3 m from the edge is
  // inside the map but not the tracking tolerance (5 m) inside it, which the validator
  // refuses (a plan stays that far in, docs/safety.md), so the fitness must penalise it
  // too; one 7 m from the edge (3 m off the chord, a few centimetres shorter) carries no
  // penalty.
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const double edge = w.map->bounds().y_max_m;
  const double tolerance = w.vehicle.tracking_tolerance_m;
  ASSERT_EQ(tolerance, 5.0);
  const double y = edge - 10.0;
  const Vec3 a(2000, y, 200), s(4000, y, 200), g(16000, y, 200), d(18000, y, 200);
  const LocalProblem p{*w.map, w.vehicle, *w.validator, *w.cost, a, s, g, d, 1.5 * (g - s).norm(), 30.0, 1};
  DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace space(p, o);
  DetourObjective fitness(p, space.encoding(), o);
  auto along = [&](double from_edge) {
    std::vector<Vec3> path{s};
    for (double x = 5000; x <= 15000; x += 1000) path.push_back({x, edge - from_edge, 200});
    path.push_back(g);
    return path;
  };
  const std::vector<Vec3> hugging = along(3.0), inside = along(7.0);
  const auto judged = [&](const std::vector<Vec3>& detour) { return judge_local_detour(p, detour); };
  const ValidationReport refused = judged(hugging);
  EXPECT_FALSE(refused.feasible());
  EXPECT_TRUE(std::any_of(refused.violations.begin(), refused.violations.end(),
                          [](const Violation& v) { return v.kind == ViolationKind::OutOfBounds; }));
  EXPECT_TRUE(judged(inside).feasible());
  const double inf = std::numeric_limits<double>::infinity();
  const double f_hugging = fitness(space.encoding().sample(hugging), inf);
  const double f_inside = fitness(space.encoding().sample(inside), inf);
  // A violation adds penalty_offset_m, which defaults to the chord's length.
  EXPECT_GT(f_hugging, f_inside + 0.5 * (g - s).norm());
  EXPECT_LT(f_inside, 2.0 * polyline_length_m(inside));  // no penalty: about its length
}

TEST(DeLocalReplanner, NoOffsetTheFramesCanReachLeavesTheMapLessTheTrackingTolerance) {
  // A slanted chord 400-1,400 m inside the northern edge, whose automatic lateral bound
  // (0.6 of the 12 km chord, 6 km) reaches far past it: every waypoint at either end of
  // its box must stay the tolerance inside the map (measured here from the map's corners),
  // the edge side must still reach to within a metre of that line (not clipped short),
  // and the far side keeps the whole bound.
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const MapBounds map = w.map->bounds();
  const double tolerance = w.vehicle.tracking_tolerance_m;
  ASSERT_EQ(tolerance, 5.0);
  const auto inside = [&](const Vec3& q) {
    return q.x() >= map.x_min_m + tolerance - 1e-6 && q.x() <= map.x_max_m - tolerance + 1e-6 &&
           q.y() >= map.y_min_m + tolerance - 1e-6 && q.y() <= map.y_max_m - tolerance + 1e-6;
  };
  const Vec3 a(2000, 19500, 200), s(4000, 19600, 200), g(16000, 18600, 200), d(18000, 18500, 200);
  const LocalProblem p{*w.map, w.vehicle, *w.validator, *w.cost, a, s, g, d, 1.5 * (g - s).norm(), 30.0, 1};
  const DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace chord(p, o);
  const DetourEncoding& e = chord.encoding();
  ASSERT_GE(e.waypoints, 3u);
  const double lateral = std::clamp(0.6 * (horizontal(g) - horizontal(s)).norm(), 1000.0, 6000.0);
  for (std::size_t k = 0; k < e.waypoints; ++k) {
    std::vector<double> low(e.dimension(), 0.0), high(e.dimension(), 0.0);
    low[2 * k] = chord.lower()[2 * k];
    high[2 * k] = chord.upper()[2 * k];
    const Vec3 left = e.waypoint(high, k), right = e.waypoint(low, k);
    EXPECT_TRUE(inside(left)) << "waypoint " << k << " at its upper bound: " << left.transpose();
    EXPECT_TRUE(inside(right)) << "waypoint " << k << " at its lower bound: " << right.transpose();
    // The normal points left of the chord (north-east here): the upper bound meets the
    // northern line y_max - tolerance; the lower bound runs south the whole bound.
    ASSERT_GT(e.normal.y(), 0.0);
    EXPECT_NEAR(left.y(), map.y_max_m - tolerance, 1.0) << "waypoint " << k;
    EXPECT_DOUBLE_EQ(chord.lower()[2 * k], -lateral) << "waypoint " << k;
  }
  // The lattice frame round a detour that runs 50 m inside the edge: half its legs
  // (1-2 km) would reach past the map; they too stop the tolerance inside it.
  const std::vector<Vec3> hugging{s, Vec3(7000, map.y_max_m - 50, 200), Vec3(12000, map.y_max_m - 50, 200), g};
  const DetourSearchSpace lattice(p, o, hugging);
  const DetourEncoding& l = lattice.encoding();
  ASSERT_EQ(l.waypoints, 2u);
  for (std::size_t k = 0; k < l.waypoints; ++k) {
    for (const auto& bound : {lattice.lower(), lattice.upper()}) {
      std::vector<double> x(l.dimension(), 0.0);
      x[2 * k] = bound[2 * k];
      EXPECT_TRUE(inside(l.waypoint(x, k))) << "lattice waypoint " << k << ": " << l.waypoint(x, k).transpose();
    }
    EXPECT_LT(lattice.lower()[2 * k], -1000.0) << "the side away from the edge keeps its reach";
  }
}

TEST(DeLocalReplanner, TheFitnessPenalisesAClimbJustOverTheLimit) {
  // A plateau reached by a first leg (and left by a last one) a hair steeper than the
  // climb limit carries the violation penalty; a hair under it, none. (The
  // objective takes atan2 only for legs that may exceed the limit: this is where it must.)
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace space(p, o);
  DetourObjective fitness(p, space.encoding(), o);
  const std::size_t k = space.encoding().waypoints;
  ASSERT_GE(k, 3u);
  const double leg = (p.local_goal - p.local_start).norm() / double(k + 1);
  const double limit = p.validator.limits().max_climb_rad;
  auto plateau = [&](double angle) {
    std::vector<double> x(space.encoding().dimension(), 0.0);
    for (std::size_t i = 0; i < k; ++i) x[2 * i + 1] = leg * std::tan(angle);
    return x;
  };
  // A microradian either side: the skip's grade is a part in a thousand under the limit.
  const std::vector<double> under = plateau(limit - 1e-6), over = plateau(limit + 1e-6);
  // The plateau's altitude, measured here: both stay under the ceiling.
  ASSERT_LT(p.local_start.z() + over[1], 1000.0 - p.validator.band_allowance_m());
  const double inf = std::numeric_limits<double>::infinity();
  const double f_under = fitness(under, inf), f_over = fitness(over, inf);
  const double length_under = polyline_length_m(space.encoding().decode(under));
  EXPECT_NEAR(f_under, length_under, 0.1 * length_under);                    // no penalty: about its length
  EXPECT_GT(f_over, f_under + 0.5 * (p.local_goal - p.local_start).norm());  // the offset is the chord
}

TEST(DeLocalReplanner, TheFitnessOfANonFiniteCandidateIsInfinite) {
  // Another optimiser may hand the objective a NaN or infinite offset: it must lose at
  // once (its legs' sample counts would be ceil(NaN)), not loop.
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace space(p, o);
  DetourObjective fitness(p, space.encoding(), o);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> x(space.encoding().dimension(), 0.0);
  EXPECT_LT(fitness(x, inf), inf);
  x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fitness(x, inf), inf);
  x[0] = 0.0;
  x.back() = -inf;
  EXPECT_EQ(fitness(x, inf), inf);
}

TEST(DeLocalReplanner, TheFitnessCountsAVoidInTheGroundAsNoClearance) {
  // A DEM void (NaN heights) under the chord: the straight detour over it must carry the
  // violation penalty, as if it were too low, and not pass as clear ground.
  class VoidSource final : public TerrainSource {
   public:
    double height_m(double x, double y) const override {
      return std::hypot(x - 10000.0, y - 10000.0) < 800.0 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }
  };
  const VehicleLimits v = test::ceiling_1000();
  const EquivalentDigitalMap map(test::flat_20km(), VoidSource{}, v.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, v);
  const CostModel cost(map, CostWeights{});
  const LocalWorld flat(test::flat_20km(), v);
  const LocalProblem clear = flat.problem();
  const LocalProblem over_void{map,
                               v,
                               validator,
                               cost,
                               clear.approach_from,
                               clear.local_start,
                               clear.local_goal,
                               clear.depart_to,
                               clear.max_length_m,
                               30.0,
                               1};
  DeLocalReplannerOptions o = test_options();
  const DetourSearchSpace space(clear, o), void_space(over_void, o);
  DetourObjective f_clear(clear, space.encoding(), o), f_void(over_void, void_space.encoding(), o);
  const std::vector<double> chord(space.encoding().dimension(), 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double chord_m = (clear.local_goal - clear.local_start).norm();
  EXPECT_LT(f_clear(chord, inf), 1.1 * chord_m);                       // flat ground: about its length
  EXPECT_GT(f_void(chord, inf), f_clear(chord, inf) + 0.5 * chord_m);  // the offset is the chord
}

TEST(DeLocalReplanner, EveryStrategyAndStartIsReproducible) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  for (DeInitialPopulation start : {DeInitialPopulation::Seeded, DeInitialPopulation::Uniform}) {
    for (DeStrategy strategy : {DeStrategy::RandOneBin, DeStrategy::JDE, DeStrategy::Shade}) {
      SCOPED_TRACE(std::string(to_string(start)) + " " + std::string(to_string(strategy)));
      DeLocalReplannerOptions o = test_options();
      o.initial_population = start;
      o.de.strategy = strategy;
      const LocalResult a = DeLocalReplanner(o).replan(w.problem(30.0, 5));
      const LocalResult b = DeLocalReplanner(o).replan(w.problem(30.0, 5));
      EXPECT_EQ(a.detour, b.detour);
      EXPECT_EQ(a.evaluations, b.evaluations);
      EXPECT_EQ(a.status, b.status);
    }
  }
}

TEST(DeLocalReplanner, StartNames) {
  EXPECT_EQ(to_string(DeInitialPopulation::Seeded), "seeded");
  EXPECT_EQ(to_string(DeInitialPopulation::Uniform), "uniform");
}

TEST(DetourEncoding, EncodeInvertsDecode) {
  const DetourEncoding e(Vec3(1000, 2000, 300), Vec3(9000, 5000, 700), 4);
  const std::vector<double> x{120.0, -40.0, -300.0, 15.0, 0.0, 0.0, 800.0, -250.0};
  const std::vector<double> back = e.encode(e.decode(x));
  ASSERT_EQ(back.size(), x.size());
  for (std::size_t j = 0; j < x.size(); ++j) EXPECT_NEAR(back[j], x[j], 1e-9);
}

TEST(DetourEncoding, SampleReadsAnyPathAtTheStations) {
  const DetourEncoding e(Vec3(0, 0, 300), Vec3(5000, 0, 300), 4);  // stations at x = 1000 .. 4000
  // A path with its own corners between the stations: at x = 1000 it is halfway up its
  // first leg (0, 0, 300) -> (2000, 600, 500), i.e. 300 m left and 100 m up.
  const std::vector<Vec3> path{{0, 0, 300}, {2000, 600, 500}, {2500, 600, 500}, {5000, 0, 300}};
  const std::vector<double> x = e.sample(path);
  ASSERT_EQ(x.size(), 8u);
  EXPECT_NEAR(x[0], 300.0, 1e-9);
  EXPECT_NEAR(x[1], 100.0, 1e-9);
  EXPECT_NEAR(x[2], 600.0, 1e-9);  // x = 2000: the corner itself
  EXPECT_NEAR(x[3], 200.0, 1e-9);
  EXPECT_NEAR(x[4], 600.0 * 2.0 / 2.5, 1e-9);  // x = 3000 on the last leg, 1/5 of the way down
  EXPECT_NEAR(x[5], 200.0 * 2.0 / 2.5, 1e-9);
  // A detour decode produced reads back as itself.
  const std::vector<double> y{120.0, -40.0, -300.0, 15.0, 0.0, 0.0, 800.0, -250.0};
  const std::vector<double> back = e.sample(e.decode(y));
  for (std::size_t j = 0; j < y.size(); ++j) EXPECT_NEAR(back[j], y[j], 1e-9);
}

// The sparse A* seed option: the lattice detour joins the starting members, the answer is
// still DE's own, feasible and joined like any other, and reproducible.
TEST(DeLocalReplanner, ASparseAStarSeedLeavesTheAnswerToTheEvolution) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();  // 30 s: the lattice search is never cut short here
  LocalProblem first = p;
  first.time_budget_s = 0.3 * p.time_budget_s;
  ASSERT_EQ(SparseAStarLocalReplanner().replan(first).status, LocalStatus::Success);  // there is a seed
  DeLocalReplannerOptions o = test_options();
  o.sparse_astar_seed_budget_fraction = 0.3;
  o.taut_pull = false;  // the evolution's own answer, in its encoding (checked below)
  DeLocalReplanner de(o);
  const LocalResult r = de.replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  EXPECT_GT(max_lateral_m(r), 850.0);
  EXPECT_EQ(r.detour, DeLocalReplanner(o).replan(p).detour);
  // The detour is in DE's encoding (K stations), not the lattice's waypoints.
  EXPECT_EQ(r.detour.size(), o.waypoints + 2);
}

/// A lattice-frame answer on the tower world: feasible, joined, no dearer than the
/// lattice detour, round the tower (from its own points), and reproducible.
void expect_round_the_tower_no_dearer_than(const LocalProblem& p, const DeLocalReplannerOptions& o,
                                           const LocalResult& lattice) {
  const LocalResult r = DeLocalReplanner(o).replan(p);
  ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
  expect_valid_join(p, r);
  EXPECT_LE(r.cost.total, lattice.cost.total + 1e-9);
  EXPECT_GT(max_lateral_m(r), 850.0);
  EXPECT_EQ(r.detour, DeLocalReplanner(o).replan(p).detour);
}

TEST(DetourEncoding, ALatticeFrameDecodesZeroAsItsWaypointsAndEncodeInvertsDecode) {
  const std::vector<Vec3> base{{2000, 1000, 300}, {4000, 3000, 500}, {6000, 3000, 400}};
  const std::vector<Vec3> normals{{0, 1, 0}, {-std::sqrt(0.5), std::sqrt(0.5), 0}, {0, 1, 0}};
  const DetourEncoding e(Vec3(0, 0, 300), Vec3(8000, 0, 300), base, normals);
  ASSERT_EQ(e.waypoints, 3u);
  const std::vector<Vec3> zero = e.decode(std::vector<double>(6, 0.0));
  ASSERT_EQ(zero.size(), 5u);
  for (std::size_t k = 0; k < base.size(); ++k) EXPECT_EQ(zero[k + 1], base[k]);
  const std::vector<double> x{120.0, -40.0, -300.0, 15.0, 55.0, 250.0};
  const std::vector<Vec3> moved = e.decode(x);
  // Own arithmetic: waypoint 2 moved 300 m against its normal and 15 m up.
  EXPECT_NEAR(moved[2].x(), 4000 + 300 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(moved[2].y(), 3000 - 300 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(moved[2].z(), 515.0, 1e-9);
  const std::vector<double> back = e.encode(moved);
  for (std::size_t j = 0; j < x.size(); ++j) EXPECT_NEAR(back[j], x[j], 1e-9);
}

// A lattice frame keeps the lattice detour's turns (not the points it flies straight
// through), moves each along the normal of its corner's bisector, by at most half its
// shorter leg (so the waypoints keep their order), and starts from the detour itself.
TEST(DetourSearchSpace, ALatticeFrameKeepsTheTurnsAndBoundsEachMoveByHalfItsShorterLeg) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();  // local_start (4000, 10000, 200), local_goal (16000, 10000, 200)
  // Straight through (6000, 10000) and (7000, 10500); turns at (8000, 11000) and (12000, 11000).
  const std::vector<Vec3> lattice{p.local_start,      {6000, 10000, 200},  {7000, 10500, 200},
                                  {8000, 11000, 200}, {12000, 11000, 300}, p.local_goal};
  const DetourSearchSpace space(p, test_options(), lattice);
  const DetourEncoding& e = space.encoding();
  ASSERT_EQ(e.waypoints, 3u);
  EXPECT_EQ(e.base_points[0], lattice[1]);  // where the detour turns left
  EXPECT_EQ(e.base_points[1], lattice[3]);
  EXPECT_EQ(e.base_points[2], lattice[4]);
  const std::vector<Vec3> zero = e.decode(space.initial_members(40, 1).front());
  ASSERT_EQ(zero.size(), 5u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(zero[k + 1], e.base_points[k]);
  const std::vector<Vec3> ends{p.local_start, e.base_points[0], e.base_points[1], e.base_points[2], p.local_goal};
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2 in = (horizontal(ends[k + 1]) - horizontal(ends[k])).normalized();
    const Vec2 out = (horizontal(ends[k + 2]) - horizontal(ends[k + 1])).normalized();
    const Vec3& n = e.normals[k];
    EXPECT_NEAR(n.z(), 0.0, 1e-12);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_NEAR(Vec2(n.x(), n.y()).dot(in + out), 0.0, 1e-9) << "normal " << k << " is not across the bisector";
    const double half = 0.5 * std::min((horizontal(ends[k + 1]) - horizontal(ends[k])).norm(),
                                       (horizontal(ends[k + 2]) - horizontal(ends[k + 1])).norm());
    EXPECT_NEAR(space.upper()[2 * k], half, 1e-9);
    EXPECT_NEAR(space.lower()[2 * k], -half, 1e-9);
  }
}

// With the lattice frame DE starts from the local sparse A*'s detour: its answer is
// feasible, joined like any other, never dearer than that detour, reproducible, and
// still goes round the tower (measured here from the detour's own points).
TEST(DeLocalReplanner, ALatticeFrameNeverEndsDearerThanTheLatticeDetour) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  LocalProblem first = p;
  first.time_budget_s = 0.3 * p.time_budget_s;
  const LocalResult lattice = SparseAStarLocalReplanner().replan(first);
  ASSERT_EQ(lattice.status, LocalStatus::Success) << lattice.reason;
  const std::pair<DeLatticeUse, const char*> uses[] = {{DeLatticeUse::Instead, "de-lattice-only"},
                                                       {DeLatticeUse::Beside, "de-lattice"},
                                                       {DeLatticeUse::WhenChordFailsOrDearer, "de"}};
  for (const auto& [use, name] : uses) {
    SCOPED_TRACE(name);
    DeLocalReplannerOptions o = test_options();
    o.lattice_frame_budget_fraction = 0.3;
    o.lattice_use = use;
    EXPECT_EQ(DeLocalReplanner(o).name(), name);
    expect_round_the_tower_no_dearer_than(p, o, lattice);
  }
}

// The default rescue: a chord frame boxed in against the tower (a few metres sideways)
// finds nothing feasible, and the lattice frame round the local sparse A*'s detour then
// answers, feasible, joined, no dearer than that detour, round the tower.
TEST(DeLocalReplanner, ABoxedInChordFrameIsRescuedByTheLatticeFrame) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  const DeLocalReplannerOptions o = boxed_in(test_options());
  ASSERT_EQ(o.lattice_use, DeLatticeUse::WhenChordFailsOrDearer);  // the default
  DeLocalReplannerOptions chord_only = o;
  chord_only.lattice_frame_budget_fraction = 0.0;
  ASSERT_NE(DeLocalReplanner(chord_only).replan(p).status, LocalStatus::Success);
  LocalProblem rest = p;
  rest.time_budget_s = 0.3 * 0.5 * p.time_budget_s;  // at most what the rescue's search gets
  const LocalResult lattice = SparseAStarLocalReplanner().replan(rest);
  ASSERT_EQ(lattice.status, LocalStatus::Success) << lattice.reason;
  EXPECT_EQ(DeLocalReplanner(o).name(), "de");
  expect_round_the_tower_no_dearer_than(p, o, lattice);
}

// The rescue's search is its own (DeLocalReplannerOptions::lattice_search), not the
// baseline's: a search allowed one node finds no detour to start from, so the boxed-in
// replan that the default rescues stays unsolved.
TEST(DeLocalReplanner, TheRescueSearchesWithItsOwnOptions) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  const DeLocalReplannerOptions o = boxed_in(test_options());
  ASSERT_EQ(DeLocalReplanner(o).replan(p).status, LocalStatus::Success);
  DeLocalReplannerOptions starved = o;
  starved.lattice_search.node_budget = 1;
  const LocalResult r = DeLocalReplanner(starved).replan(p);
  EXPECT_NE(r.status, LocalStatus::Success);
  EXPECT_FALSE(r.verdict.feasible());
}

// When the clock (or a stop request, which ends DE the same way) ended the evolution, an
// infeasible winner keeps its screen's report, which stops at the first violation, and
// is not judged in full again; a DE that stopped on its own is. (No time is measured:
// the stop request decides, before the first generation.)
TEST(DeLocalReplanner, AReplanTheClockStoppedGivesTheScreensVerdictOfItsWinner) {
  // The tower, and a no-fly zone on the chord before it: the winner breaks two constraints.
  MapSpec spec = test::tower_world();
  spec.no_fly_zones.push_back(test_support::circle_zone("before-the-tower", 6500, 10000, 500));
  const LocalWorld w(spec, test::ceiling_1000());
  DeLocalReplannerOptions o = boxed_in(test_options());
  o.lattice_frame_budget_fraction = 0.0;  // the chord frame alone: one winner to judge
  o.de.max_generations = 0;               // the same starting members either way
  o.polish_evaluations = 0;
  const LocalProblem free_run = w.problem();
  const LocalResult judged = DeLocalReplanner(o).replan(free_run);
  ASSERT_EQ(judged.stop_reason, "generation limit") << judged.reason;
  ASSERT_FALSE(judged.verdict.feasible());
  ASSERT_GE(judged.verdict.violations.size(), 2u) << judged.reason;  // a full report
  std::atomic<int> stop{1};
  LocalProblem stopped = free_run;
  stopped.stop = StopToken(&stop);
  DeLocalReplannerOptions unlimited = o;  // the stop, not the generation limit, ends it
  unlimited.de.max_generations = 150;
  const LocalResult screened = DeLocalReplanner(unlimited).replan(stopped);
  ASSERT_EQ(screened.stop_reason, "time budget") << screened.reason;
  EXPECT_EQ(screened.status, LocalStatus::Budget);
  EXPECT_EQ(screened.detour, judged.detour);  // the same winner, judged the cheaper way
  ASSERT_FALSE(screened.verdict.feasible());
  EXPECT_EQ(screened.verdict.violations.size(), 1u) << screened.reason;
  EXPECT_EQ(screened.verdict.violations.front().kind, judged.verdict.violations.front().kind);
}

// The rescue on failure alone leaves a replan that the chord frame solves as it was: the
// same detour as the chord frame alone (stall and generation stops, so no clock decides
// here).
TEST(DeLocalReplanner, TheRescueOnFailureLeavesASolvedReplanAsTheChordFrameAloneGivesIt) {
  for (const MapSpec& spec : {test::tower_world(), test::ridge_world()}) {
    const LocalWorld w(spec, test::ceiling_1000());
    const LocalProblem p = w.problem();
    const LocalResult alone = DeLocalReplanner(chord_frame_only()).replan(p);
    ASSERT_EQ(alone.status, LocalStatus::Success) << alone.reason;
    DeLocalReplannerOptions on_failure = test_options();
    on_failure.lattice_use = DeLatticeUse::WhenChordFails;
    EXPECT_EQ(DeLocalReplanner(on_failure).name(), "de-when-chord-fails");
    const LocalResult rescued = DeLocalReplanner(on_failure).replan(p);
    EXPECT_EQ(rescued.detour, alone.detour);
    EXPECT_EQ(rescued.evaluations, alone.evaluations);
  }
}

// The default also evolves the lattice frame when the chord frame's detour is dearer than
// the lattice search's: its answer is never dearer than either (the pull only lowers J).
TEST(DeLocalReplanner, TheDefaultIsNeverDearerThanTheChordFrameOrTheLatticeDetour) {
  for (const MapSpec& spec : {test::tower_world(), test::ridge_world()}) {
    const LocalWorld w(spec, test::ceiling_1000());
    const LocalProblem p = w.problem();
    const LocalResult alone = DeLocalReplanner(chord_frame_only()).replan(p);
    ASSERT_EQ(alone.status, LocalStatus::Success) << alone.reason;
    LocalProblem rest = p;
    rest.time_budget_s = 0.3 * p.time_budget_s;  // 9 s: the search is never cut short here
    const LocalResult lattice = SparseAStarLocalReplanner().replan(rest);
    ASSERT_EQ(lattice.status, LocalStatus::Success) << lattice.reason;
    const LocalResult r = DeLocalReplanner(test_options()).replan(p);
    ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
    expect_valid_join(p, r);
    EXPECT_LE(r.cost.total, std::min(alone.cost.total, lattice.cost.total) + 1e-9);
  }
}

// Budgets so small that the lattice search overruns its share (it reads the clock every
// 256 expansions) leave the rescue's evolution an instant, never a refusal: every replan
// answers, and says Success only with a feasible verdict.
TEST(DeLocalReplanner, ARescueWithNoTimeLeftStillAnswersHonestly) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  for (const double budget : {0.002, 0.005, 0.01, 0.02, 0.05}) {
    SCOPED_TRACE(budget);
    const LocalProblem p = w.problem(budget);
    // The chord frame cannot pass: the rescue runs when time is left.
    const DeLocalReplannerOptions o = boxed_in(DeLocalReplannerOptions{});
    LocalResult r;
    ASSERT_NO_THROW(r = DeLocalReplanner(o).replan(p));
    EXPECT_EQ(r.status == LocalStatus::Success, r.verdict.feasible()) << r.reason;
    EXPECT_FALSE(r.detour.empty());
  }
}

}  // namespace
}  // namespace uavplan
