// Issue 11: sparse and improved sparse A* against a reference optimum on small seeded
// worlds. The reference is the test's own lazy A* on a lattice over the RELAXATION of the
// planners' problem, pulled taut off the lattice (tests/support/relaxed_reference.hpp);
// J is measured by the test's own arithmetic on what each planner returns. Per world and
// planner:
//   w1 |start - goal|  <=  J  <=  factor x J_reference   and   J >= (1 - gap) x J_reference.
// docs/robustness.md ("Reference optimum") has the measured ratios the bounds come from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "random_world.hpp"
#include "relaxed_reference.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"

#ifndef UAVPLAN_REFERENCE_WORLDS
#define UAVPLAN_REFERENCE_WORLDS 10
#endif

namespace uavplan {
namespace {

using test::RandomWorld;

/// Worlds compared; UAVPLAN_REFERENCE_WORLDS_COUNT in the environment compares another
/// number (the measurement in the docs asked for 40).
const int world_count = [] {
  const char* env = std::getenv("UAVPLAN_REFERENCE_WORLDS_COUNT");
  return env != nullptr ? std::max(1, std::atoi(env)) : UAVPLAN_REFERENCE_WORLDS;
}();
/// Small worlds from this seed on, easy and cluttered in turn (walled-in ones have no path).
constexpr std::uint64_t first_seed = 7000;

/// The bounds on J / J_reference of each planner: on every world, and on the median over
/// the worlds. The planners keep the turn limit, l_min and the fillets that the reference
/// drops, so where the gaps are tight they pay for it: over 36 worlds
/// (docs/robustness.md) the ratio reached 1.13 (improved) and 1.17 (sparse A*) on two
/// cluttered ones, with medians of 1.010 and 1.034; the refined planner reached 1.091 with
/// a median of 1.0002 (and came 0.85 % below the reference once). The per-world factors leave room above
/// those; the medians catch what they cannot: J 20 % (even 5 %) higher than today's on
/// most worlds breaks them.
struct Bound {
  const char* planner;
  double per_world;
  double median;
};
constexpr Bound bounds[] = {
    {"sparse-astar", 1.25, 1.06}, {"improved-sparse-astar", 1.20, 1.03}, {"refined-sparse-astar", 1.15, 1.01}};
/// How far below the reference a planner may come. The planners solve a harder problem than
/// the reference, so only the reference's own distance above the relaxation's optimum lets
/// them: between the 100 m and 50 m lattices the better one was up to 6.4 % lower than the
/// other (seed 7034); after taking the better of the two, no planner came below it (the
/// lowest ratio, 1.0000, on a world whose optimum is the straight line). 2 % is the margin; a path further below cuts
/// through something the relaxation cannot pass either.
constexpr double reference_gap = 0.02;

/// Budgets where the clock never decides (speed is not what is tested): the node budget is
/// 25x what the largest of these worlds needs, the time cap only bounds a runaway.
PlannerOptions options() {
  PlannerOptions o;
  o.time_budget_s = 600.0;
  o.node_budget = 400'000;
  return o;
}

RandomWorld make_world(std::uint64_t index) {
  return test::make_random_world(first_seed + index, test::WorldSize::Small,
                                 index % 2 == 0 ? test::WorldKind::Easy : test::WorldKind::Cluttered);
}

std::string label(const RandomWorld& w) {
  return "world seed " + std::to_string(w.seed) + " (used " + std::to_string(w.used_seed) + ", " +
         std::string(test::to_string(w.kind)) + ")";
}

/// J by the test's own arithmetic: the sum of chord lengths over samples at most 2 m apart
/// and the trapezoid rule on the threat probability at them (the map's p, the cost's w).
struct MeasuredCost {
  double length_m = 0.0;
  double exposure_m = 0.0;
  double total = 0.0;
};
constexpr double sample_step_m = 2.0;
MeasuredCost measure(const MapQuery& map, const CostWeights& w, const std::vector<Vec3>& samples) {
  MeasuredCost c;
  double p_prev = map.threat_probability(samples.front());
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double d = (samples[k] - samples[k - 1]).norm();
    const double p = map.threat_probability(samples[k]);
    c.length_m += d;
    c.exposure_m += 0.5 * (p + p_prev) * d;
    p_prev = p;
  }
  c.total = w.length * c.length_m + w.exposure * c.exposure_m;
  return c;
}

/// The lattice with cell_m cells (UAVPLAN_REFERENCE_CELL_M in the environment for one
/// other size instead of the two the test uses). The altitude band runs from the lowest floor plus the clearance to the
/// highest obstacle plus the clearance and two levels: no path gains by flying higher (the threat probability does not
/// depend on altitude, climbing only adds length); an above-datum ceiling caps it.
test::RelaxedLattice lattice_for(const Scenario& s, const EquivalentDigitalMap& map, const TrajectoryValidator& v,
                                 double cell_m) {
  const HeightGrid& floor = map.floor_grid();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t j = 0; j < floor.rows(); ++j) {
    for (std::size_t i = 0; i < floor.columns(); ++i) {
      lo = std::min(lo, floor.at(i, j));
      hi = std::max(hi, floor.at(i, j));
    }
  }
  for (const Building& b : s.map.buildings) hi = std::max(hi, b.height_m);
  test::RelaxedLattice l;
  l.horizontal_cell_m = cell_m;
  l.min_altitude_m = lo + v.required_clearance_m();
  l.max_altitude_m = hi + v.required_clearance_m() + 2.0 * l.max_vertical_cell_m;
  if (s.vehicle.ceiling.reference == Ceiling::Reference::AboveDatum)
    l.max_altitude_m = std::min(l.max_altitude_m, s.vehicle.ceiling.value_m);
  return l;
}

/// A world is compared when the relaxation has a path whose length leaves 15 % of l_max
/// spare: the range bound is not part of the relaxation, and where the turn limit and the
/// fillets need a longer way round than the reference's, a tight l_max leaves the
/// planners nothing (seen at 5 % spare: seed 7037, no path within l_max for sparse A*).
bool comparable(const test::RelaxedReference& ref, double length_m, double l_max) {
  return ref.found && length_m <= 0.85 * l_max;
}

TEST(ReferenceOptimum, SparsePlannersStayWithinAStatedFactorOfTheRelaxedOptimum) {
  // UAVPLAN_REFERENCE_COMPARE_CELL_M=c also computes the reference on c-metre cells and
  // prints the two Js: how the measurement of the reference's own error was made.
  const char* compare_env = std::getenv("UAVPLAN_REFERENCE_COMPARE_CELL_M");
  std::map<std::string, std::vector<double>> ratios;
  int compared = 0, skipped = 0;
  for (std::uint64_t i = 0; compared < world_count && i < std::uint64_t(3 * world_count); ++i) {
    const RandomWorld w = make_world(i);
    const Scenario& s = w.scenario;
    const EquivalentDigitalMap map = planning_map(s);
    const TrajectoryValidator validator(map, s.vehicle);
    const CostModel cost(map, s.cost);
    const double l_max = s.vehicle.resolved_max_range_m(s.start, s.goal);
    const PlanningProblem problem{map, s.vehicle, validator, cost, s.start, s.goal, l_max};
    const std::string where = label(w);
    // The better of two lattices, 100 m and 50 m cells: each can miss a route the other
    // finds (a gap narrower than two cells; a bend the taut string pulls out better from
    // the coarser path), docs/robustness.md.
    const char* cell_env = std::getenv("UAVPLAN_REFERENCE_CELL_M");
    test::RelaxedReference ref;
    MeasuredCost j_ref;
    for (const double cell : {2.0 * s.map.resolution_m, s.map.resolution_m}) {
      const test::RelaxedReference r = test::relaxed_reference_optimum(
          problem, lattice_for(s, map, validator, cell_env != nullptr ? std::atof(cell_env) : cell));
      if (!r.found) continue;
      const MeasuredCost j = measure(map, s.cost, make_polyline_path(r.path).densify(sample_step_m));
      if (!ref.found || j.total < j_ref.total) {
        ref = r;
        j_ref = j;
      }
      if (cell_env != nullptr) break;
    }
    if (!comparable(ref, j_ref.length_m, l_max)) {
      ++skipped;
      std::printf("[ skipped ] %s: %s\n", where.c_str(), ref.found ? "reference longer than 0.85 l_max" : "no path");
      continue;
    }
    // The straight line is the continuous lower bound: no path is shorter, exposure >= 0.
    const double lower = s.cost.length * (s.goal - s.start).norm();
    EXPECT_GE(j_ref.total, lower * (1.0 - 1e-9)) << where << ": the reference beat the straight line";
    std::printf("[ world   ] %s: reference J %.1f (lattice %.1f, %zu expansions), straight line %.1f\n", where.c_str(),
                j_ref.total, ref.lattice_cost, ref.expansions, lower);
    if (compare_env != nullptr) {
      const test::RelaxedReference other =
          test::relaxed_reference_optimum(problem, lattice_for(s, map, validator, std::atof(compare_env)));
      const double j_other = measure(map, s.cost, make_polyline_path(other.path).densify(sample_step_m)).total;
      std::printf("[ compare ] %s m cells: J %.1f, J / J_reference %.4f\n", compare_env, j_other,
                  j_other / j_ref.total);
    }
    for (const Bound& b : bounds) {
      const PlanResult r = make_global_planner(b.planner)->plan(problem, options());
      const std::string at = where + ", " + b.planner;
      ASSERT_TRUE(r.feasible()) << at << ": status " << to_string(r.status) << ", " << r.reason;
      // Feasible by the validator run again on the returned waypoints, not by the planner's word.
      ASSERT_TRUE(validator.validate(r.trajectory.points, l_max).feasible()) << at;
      const MeasuredCost j = measure(map, s.cost, r.path.densify(sample_step_m));
      const double ratio = j.total / j_ref.total;
      ratios[b.planner].push_back(ratio);
      std::printf("[ planner ]   %-22s J %.1f, J / J_reference %.4f\n", b.planner, j.total, ratio);
      EXPECT_NEAR(j.total, r.cost.total, 2e-3 * j.total) << at << ": the reported J is not the path's";
      EXPECT_GE(j.total, lower * (1.0 - 1e-9)) << at << ": cheaper than the straight line";
      EXPECT_LE(ratio, b.per_world) << at << ": J " << j.total << " against the reference's " << j_ref.total;
      EXPECT_GE(ratio, 1.0 - reference_gap) << at << ": J " << j.total << " against the reference's " << j_ref.total;
    }
    ++compared;
  }
  for (const Bound& b : bounds) {
    std::vector<double>& r = ratios[b.planner];
    ASSERT_FALSE(r.empty()) << b.planner;
    std::sort(r.begin(), r.end());
    const std::string name = b.planner;
    EXPECT_LE(r[r.size() / 2], b.median) << name << ": the median J / J_reference";
    std::printf("[ ratios  ] %-22s J / J_reference: min %.4f, median %.4f, max %.4f over %zu worlds\n", name.c_str(),
                r.front(), r[r.size() / 2], r.back(), r.size());
    RecordProperty(name + "_max_ratio", std::to_string(r.back()));
  }
  std::printf("[ worlds  ] %d compared, %d skipped\n", compared, skipped);
  EXPECT_EQ(compared, world_count) << "too few comparable worlds among the first " << 3 * world_count << " seeds";
}

}  // namespace
}  // namespace uavplan
