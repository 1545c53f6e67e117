#include "uavplan/local/sparse_astar_local_replanner.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "local_test_worlds.hpp"
#include "uavplan/local/de_local_replanner.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

void expect_feasible_join(const LocalProblem& p, const LocalResult& r) {
  ASSERT_GE(r.detour.size(), 2u);
  EXPECT_EQ(r.detour.front(), p.local_start);
  EXPECT_EQ(r.detour.back(), p.local_goal);
  std::vector<Vec3> all{p.approach_from};
  all.insert(all.end(), r.detour.begin(), r.detour.end());
  all.push_back(p.depart_to);
  EXPECT_TRUE(p.validator.validate(all, std::nullopt).feasible()) << r.reason;
}

TEST(SparseAStarLocalReplanner, SuccessMeansTheValidatorAgrees) {
  // Both worlds leave a way over (the ridge) or round (the tower) within the range: the
  // baseline must find it, and the validator must accept what it found.
  for (const MapSpec& spec : {test::ridge_world(), test::tower_world()}) {
    const LocalWorld w(spec, test::ceiling_1000());
    const LocalProblem p = w.problem();
    SparseAStarLocalReplanner astar;
    const LocalResult r = astar.replan(p);
    ASSERT_EQ(r.status, LocalStatus::Success) << r.reason;
    EXPECT_TRUE(r.verdict.feasible());
    expect_feasible_join(p, r);
  }
}

TEST(SparseAStarLocalReplanner, StartInsideANewThreatFailsClearly) {
  const LocalWorld w(test::threat_on_start_world(), test::ceiling_1000());
  SparseAStarLocalReplanner astar;
  const LocalResult r = astar.replan(w.problem());
  EXPECT_NE(r.status, LocalStatus::Success);
  EXPECT_FALSE(r.reason.empty());
}

TEST(SparseAStarLocalReplanner, InvalidProblem) {
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  LocalProblem p = w.problem();
  p.local_goal = p.local_start;
  SparseAStarLocalReplanner astar;
  const LocalResult r = astar.replan(p);
  EXPECT_EQ(r.status, LocalStatus::InvalidProblem);
  EXPECT_FALSE(r.verdict.feasible());  // no detour is never reported as a feasible one
}

// DE against the baseline on the same problem: both must succeed (each world leaves a way
// through within the range and the 30 s budget never decides), both detours must be
// feasible, and DE's must not cost more (within 1 %). The costs are recorded as test
// properties (--gtest_output=json) for docs/local-replanning.md.
void compare_on(const char* name, MapSpec spec, CostWeights weights) {
  const LocalWorld w(std::move(spec), test::ceiling_1000(), weights);
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o;
  o.de.max_generations = 150;
  DeLocalReplanner de(o);
  SparseAStarLocalReplanner astar;
  const LocalResult rd = de.replan(p);
  const LocalResult ra = astar.replan(p);
  const std::string n = name;
  ::testing::Test::RecordProperty(n + "_de_cost", std::to_string(rd.cost.total));
  ::testing::Test::RecordProperty(n + "_astar_cost", std::to_string(ra.cost.total));
  ::testing::Test::RecordProperty(n + "_astar_status", std::string(to_string(ra.status)));
  ASSERT_EQ(rd.status, LocalStatus::Success) << name << ": " << rd.reason;
  ASSERT_EQ(ra.status, LocalStatus::Success) << name << ": " << ra.reason;
  {
    SCOPED_TRACE(n + ", DE");
    expect_feasible_join(p, rd);
  }
  {
    SCOPED_TRACE(n + ", sparse A*");
    expect_feasible_join(p, ra);
  }
  EXPECT_LE(rd.cost.total, 1.01 * ra.cost.total) << name;
}

TEST(LocalReplannerComparison, RidgeDeMatchesOrBeatsSparseAStar) { compare_on("ridge", test::ridge_world(), {}); }

TEST(LocalReplannerComparison, TowerDeMatchesOrBeatsSparseAStar) { compare_on("tower", test::tower_world(), {}); }

TEST(LocalReplannerComparison, TowerWithThreatDeMatchesOrBeatsSparseAStar) {
  MapSpec exposed = test::tower_world();
  exposed.threats.push_back(Threat{"sam", 10000, 12500, 100.0, 1.0, 2.0, 2.0, 1.0});
  compare_on("tower_threat", std::move(exposed), {1.0, 5.0});
}

}  // namespace
}  // namespace uavplan
