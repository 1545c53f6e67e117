// The peers go through our one judge: an OMPL path and a pagmo result carry the
// TrajectoryValidator's verdict on exactly what they return, and the pagmo problem is the
// DE replanner's own objective.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "../local/local_test_worlds.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/detour_objective.hpp"
#include "uavplan/local/differential_evolution.hpp"
#include "uavplan/peers/ompl_global_planner.hpp"
#include "uavplan/peers/pagmo_local_peers.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

LocalWorld tower() { return LocalWorld(test::tower_world(), test::ceiling_1000()); }

PlanningProblem global_problem(const LocalWorld& w) {
  const Vec3 s(4000, 10000, 200), g(16000, 10000, 200);
  return {*w.map, w.vehicle, *w.validator, *w.cost, s, g, 1.5 * (g - s).norm()};
}

class OmplPeer : public ::testing::TestWithParam<OmplPlannerKind> {};

TEST_P(OmplPeer, PathCarriesTheValidatorsVerdict) {
  set_ompl_seed(7);
  const LocalWorld w = tower();
  const PlanningProblem pb = global_problem(w);
  OmplGlobalPlanner planner({.kind = GetParam()});
  const PlanResult r = planner.plan(pb, {.time_budget_s = 0.5});
  ASSERT_TRUE(r.found()) << r.reason;
  ASSERT_GE(r.trajectory.size(), 2u);
  EXPECT_EQ(r.trajectory.points.front(), pb.start);
  EXPECT_EQ(r.trajectory.points.back(), pb.goal);
  // The verdict is the validator's on the returned points, whatever it says.
  EXPECT_TRUE(r.verdict.validated);
  const ValidationReport again = w.validator->validate(w.validator->path_of(r.trajectory.points), pb.max_range_m);
  EXPECT_EQ(r.verdict.feasible(), again.feasible());
  EXPECT_EQ(r.verdict.violations.size(), again.violations.size());
  // Every leg passed the motion validator: the validator's own leg checks.
  const auto& p = r.trajectory.points;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    EXPECT_TRUE(w.validator->segment_ok(p[i], p[i + 1])) << "leg " << i;
    EXPECT_TRUE(w.validator->climb_ok(p[i], p[i + 1])) << "leg " << i;
  }
  // The history is in time order and ends with the returned path; J never rises.
  const auto& h = planner.history();
  ASSERT_FALSE(h.empty());
  for (std::size_t i = 1; i < h.size(); ++i) {
    EXPECT_LE(h[i - 1].time_s, h[i].time_s);
    EXPECT_LE(h[i].ompl_cost, h[i - 1].ompl_cost + 1e-9);
  }
  const PlanResult judged = judge_waypoints(pb, h.back().points);
  EXPECT_NEAR(judged.cost.total, r.cost.total, 1e-6 * r.cost.total);
}

INSTANTIATE_TEST_SUITE_P(Planners, OmplPeer,
                         ::testing::Values(OmplPlannerKind::RrtStar, OmplPlannerKind::InformedRrtStar,
                                           OmplPlannerKind::BitStar, OmplPlannerKind::RrtConnect));

TEST(OmplPeerTest, InfeasibleStartIsReportedNotPlanned) {
  const LocalWorld w = tower();
  PlanningProblem pb = global_problem(w);
  pb.start = Vec3(10000, 10000, 200);  // inside the tower
  OmplGlobalPlanner planner({.kind = OmplPlannerKind::RrtConnect});
  const PlanResult r = planner.plan(pb, {.time_budget_s = 0.1});
  EXPECT_EQ(r.status, PlanStatus::StartInfeasible);
  EXPECT_FALSE(r.feasible());
}

TEST(OmplPeerTest, FactoryBuildsEveryNamedPlanner) {
  for (const std::string& n : ompl_planner_names()) EXPECT_EQ(make_ompl_planner(n)->name(), n);
  EXPECT_THROW(make_ompl_planner("ompl-prm"), InputError);
}

TEST(PagmoPeerTest, ObjectiveIsTheDeReplannersObjective) {
  const LocalWorld w = tower();
  const LocalProblem p = w.problem();
  const DeLocalReplannerOptions o;
  const DetourSearchSpace space(p, o);
  DetourObjective ours(p, space.encoding(), o);
  std::vector<std::vector<double>> xs = space.initial_members(40, 3);
  DeRandom rng(11);
  for (int i = 0; i < 20; ++i) {
    std::vector<double> x(space.lower().size());
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = rng.uniform(space.lower()[j], space.upper()[j]);
    xs.push_back(x);
  }
  for (const auto& x : xs) {
    const double a = ours(x, std::numeric_limits<double>::infinity());
    EXPECT_EQ(a, pagmo_detour_fitness(p, o, x));  // bit for bit
  }
}

class PagmoPeer : public ::testing::TestWithParam<PagmoAlgorithm> {};

TEST_P(PagmoPeer, ResultCarriesTheValidatorsVerdict) {
  const LocalWorld w = tower();
  const LocalProblem p = w.problem();
  PagmoLocalOptions o;
  o.algorithm = GetParam();
  o.evaluations = 400;
  const LocalResult r = run_pagmo_local(p, o);
  ASSERT_EQ(r.detour.size(), DetourSearchSpace(p, o.replanner).encoding().waypoints + 2);
  EXPECT_EQ(r.detour.front(), p.local_start);
  EXPECT_EQ(r.detour.back(), p.local_goal);
  EXPECT_TRUE(r.verdict.validated);
  const ValidationReport again = judge_local_detour(p, r.detour);
  EXPECT_EQ(r.verdict.feasible(), again.feasible());
  EXPECT_EQ(r.status == LocalStatus::Success, again.feasible());
  EXPECT_GT(r.evaluations, 0u);
  EXPECT_LE(r.evaluations, o.evaluations + o.population);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, PagmoPeer, ::testing::ValuesIn(pagmo_algorithms()));

// `bench peers --taut-pull all`: a peer's certified detour pulled taut by our replanner's
// own step, so that ours and the peers get the same work beyond the evaluations.
TEST(PagmoPeerTest, TautPullAdoptsOnlyACertifiedCheaperDetourAfterTheSameEvolution) {
  const LocalWorld w = tower();
  const LocalProblem p = w.problem();
  PagmoLocalOptions o;
  o.algorithm = PagmoAlgorithm::Cmaes;
  o.evaluations = 400;
  const LocalResult slack = run_pagmo_local(p, o);
  o.taut_pull = true;
  const LocalResult taut = run_pagmo_local(p, o);
  ASSERT_EQ(slack.status, LocalStatus::Success) << slack.reason;
  ASSERT_EQ(taut.status, LocalStatus::Success) << taut.reason;
  // The same seed, so the same evolution and count: the pull is not an evaluation.
  EXPECT_EQ(taut.evaluations, slack.evaluations);
  EXPECT_EQ(slack.reason.find("pulled taut"), std::string::npos) << slack.reason;
  ASSERT_NE(taut.reason.find("pulled taut"), std::string::npos) << taut.reason;
  EXPECT_LT(taut.cost.total, slack.cost.total);
  EXPECT_NE(taut.detour, slack.detour);
  EXPECT_EQ(taut.detour.front(), p.local_start);
  EXPECT_EQ(taut.detour.back(), p.local_goal);
  // Its verdict and cost are the pulled detour's own.
  EXPECT_NEAR(taut.cost.total, p.cost.evaluate(taut.detour).total, 1e-9);
  EXPECT_TRUE(taut.verdict.feasible());
  EXPECT_TRUE(judge_local_detour(p, taut.detour).feasible());
}

}  // namespace
}  // namespace uavplan
