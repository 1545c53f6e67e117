// The paper's DE (`--local de-paper`, paper_de_options): Algorithm 1 with Table 1 and none
// of our additions, and the names of the ablation that puts them back one at a time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "local_test_worlds.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/detour_objective.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

/// The paper's 20,000 generations take seconds per replan; a test that asserts on the
/// absence of a step, not on where the search ends, needs far fewer, and then never
/// meets the clock, so that its result is the same under any load.
DeLocalReplannerOptions paper_for_tests(DeAdditions additions = {}) {
  DeLocalReplannerOptions o = paper_de_options(additions);
  o.de.max_generations = 60;
  return o;
}

TEST(PaperDe, IsAlgorithmOneWithTableOne) {
  const DeLocalReplannerOptions o = paper_de_options();
  EXPECT_EQ(o.de.strategy, DeStrategy::RandOneBin);
  EXPECT_EQ(o.de.population, 40u);
  EXPECT_EQ(o.de.scale_factor, 0.6);
  EXPECT_EQ(o.de.crossover_rate, 0.2);
  EXPECT_EQ(o.de.tolerance, 0.01);  // Table 1's error target
  EXPECT_EQ(o.de.max_generations, 20'000u);
  EXPECT_EQ(o.de.stall_generations, 0u);  // the spread and the generation limit alone
  EXPECT_EQ(o.give_up_generations, 0u);   // nor our give-up of a frame with nothing feasible
  EXPECT_FALSE(o.de.archive);
  EXPECT_EQ(o.initial_population, DeInitialPopulation::Uniform);
  EXPECT_EQ(o.waypoints, 10u);
  EXPECT_EQ(o.polish_evaluations, 0u);
  EXPECT_EQ(o.lattice_frame_budget_fraction, 0.0);
  EXPECT_EQ(o.sparse_astar_seed_budget_fraction, 0.0);
  EXPECT_EQ(o.finalists, 0u);  // "return the best": the winner alone is judged
  EXPECT_FALSE(o.taut_pull);   // its detour as evolution left it
  EXPECT_EQ(DeLocalReplanner(o).name(), "de-paper");

  // D = 20 on a chord long enough for all ten waypoints.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const DetourSearchSpace space(w.problem(), o);
  EXPECT_EQ(space.lower().size(), 20u);
}

TEST(PaperDe, AllOurAdditionsTogetherAreDe) {
  const DeAdditions all{
      .seeding = true, .polish = true, .shade = true, .rescue = true, .finalists = true, .stall = true, .taut = true};
  const DeLocalReplannerOptions o = paper_de_options(all);
  const DeLocalReplannerOptions ours;
  EXPECT_EQ(o.de.strategy, ours.de.strategy);
  EXPECT_EQ(o.de.stall_generations, ours.de.stall_generations);
  EXPECT_EQ(o.de.max_generations, ours.de.max_generations);
  EXPECT_EQ(o.give_up_generations, ours.give_up_generations);
  EXPECT_EQ(o.initial_population, ours.initial_population);
  EXPECT_EQ(o.polish_evaluations, ours.polish_evaluations);
  EXPECT_EQ(o.lattice_frame_budget_fraction, ours.lattice_frame_budget_fraction);
  EXPECT_EQ(o.lattice_use, ours.lattice_use);
  EXPECT_EQ(o.finalists, ours.finalists);
  EXPECT_EQ(o.taut_pull, ours.taut_pull);
  EXPECT_EQ(o.name, "de-paper+seed+polish+shade+rescue+finalists+stall+taut");
  // And it searches as `de` does: the same detour from the same evaluations (SHADE's
  // stall stop ends both long before the clock).
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalResult a = DeLocalReplanner(o).replan(w.problem(30.0, 4));
  const LocalResult b = DeLocalReplanner(ours).replan(w.problem(30.0, 4));
  ASSERT_EQ(b.status, LocalStatus::Success) << b.reason;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.detour, b.detour);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(PaperDe, ItsEvaluationsAreTheGenerationsAloneWithNoPolish) {
  // Every objective call of the paper's DE is a member of a generation: NP for the start,
  // NP per generation; a polish step or a rescue would add calls beyond them.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const DeLocalReplannerOptions o = paper_for_tests();
  const LocalResult r = DeLocalReplanner(o).replan(w.problem(30.0, 2));
  EXPECT_EQ(r.stop_reason, "generation limit");
  EXPECT_EQ(r.iterations, 60u);
  EXPECT_EQ(r.evaluations, o.de.population * (r.iterations + 1));
  const LocalResult polished = DeLocalReplanner(paper_for_tests({.polish = true})).replan(w.problem(30.0, 2));
  EXPECT_EQ(polished.iterations, r.iterations);
  EXPECT_GT(polished.evaluations, r.evaluations);
}

TEST(PaperDe, StartsUniformNotFromTheChord) {
  // On a clear chord the seeded start holds the chord itself, the best detour there is;
  // Algorithm 1's uniform start does not, so with no generations its winner is longer.
  const LocalWorld w(test::flat_20km(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions paper = paper_de_options();
  paper.de.max_generations = 0;
  DeLocalReplannerOptions seeded = paper_de_options({.seeding = true});
  seeded.de.max_generations = 0;
  const LocalResult u = DeLocalReplanner(paper).replan(p);
  const LocalResult s = DeLocalReplanner(seeded).replan(p);
  EXPECT_EQ(u.evaluations, paper.de.population);
  EXPECT_NEAR(s.cost.length_m, (p.local_goal - p.local_start).norm(), 1e-6);
  EXPECT_GT(u.cost.length_m, s.cost.length_m + 1.0);
}

TEST(PaperDe, SameSeedSameResultAndTheSeedMatters) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalResult a = DeLocalReplanner(paper_for_tests()).replan(w.problem(30.0, 7));
  const LocalResult b = DeLocalReplanner(paper_for_tests()).replan(w.problem(30.0, 7));
  const LocalResult c = DeLocalReplanner(paper_for_tests()).replan(w.problem(30.0, 8));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.detour, b.detour);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.cost.total, b.cost.total);
  EXPECT_NE(a.detour, c.detour);
}

TEST(PaperDe, ADetourTheValidatorRejectsIsReportedNotHidden) {
  // Boxed in (a few metres sideways, ten up) against a tower above the ceiling, no detour
  // is feasible: the paper's DE still ends with its best, and says it is not certified;
  // no rescue of ours steps in.
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  const LocalProblem p = w.problem();
  DeLocalReplannerOptions o = paper_for_tests();
  o.lateral_bound_m = 5.0;
  o.climb_bound_m = 10.0;
  const LocalResult r = DeLocalReplanner(o).replan(p);
  EXPECT_EQ(r.status, LocalStatus::Infeasible);
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_FALSE(r.verdict.violations.empty());
  EXPECT_NE(r.reason.find("no feasible detour found"), std::string::npos) << r.reason;
  ASSERT_GE(r.detour.size(), 2u);
  EXPECT_FALSE(judge_local_detour(p, r.detour).feasible());
  EXPECT_EQ(r.evaluations, o.de.population * (r.iterations + 1));  // nothing ran after DE
}

TEST(PaperDe, NamesSpellTheirAdditionsAndReadBack) {
  for (unsigned bits = 0; bits < 128; ++bits) {
    const DeAdditions a{.seeding = (bits & 1) != 0,
                        .polish = (bits & 2) != 0,
                        .shade = (bits & 4) != 0,
                        .rescue = (bits & 8) != 0,
                        .finalists = (bits & 16) != 0,
                        .stall = (bits & 32) != 0,
                        .taut = (bits & 64) != 0};
    const DeLocalReplannerOptions o = paper_de_options(a);
    SCOPED_TRACE(o.name);
    const std::optional<DeAdditions> back = parse_paper_de_name(o.name);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->seeding, a.seeding);
    EXPECT_EQ(back->polish, a.polish);
    EXPECT_EQ(back->shade, a.shade);
    EXPECT_EQ(back->rescue, a.rescue);
    EXPECT_EQ(back->finalists, a.finalists);
    EXPECT_EQ(back->stall, a.stall);
    EXPECT_EQ(back->taut, a.taut);
    EXPECT_EQ(DeLocalReplanner(o).name(), o.name);
  }
  // Any order is read; the name reported is the canonical one.
  const std::optional<DeAdditions> swapped = parse_paper_de_name("de-paper+polish+seed");
  ASSERT_TRUE(swapped);
  EXPECT_EQ(paper_de_options(*swapped).name, "de-paper+seed+polish");
  for (const char* bad : {"de", "de-chord", "de-paper+", "de-paper+seed+seed", "de-paper+seedling", "de-paperx",
                          "de-paper+foo", "de-paper++seed", "paper"}) {
    EXPECT_FALSE(parse_paper_de_name(bad)) << bad;
  }
}

}  // namespace
}  // namespace uavplan
