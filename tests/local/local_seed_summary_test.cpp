#include "uavplan/local/local_seed_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace uavplan {
namespace {

LocalOutcome ok(double j, std::size_t evaluations = 100) { return {true, j, evaluations}; }
LocalOutcome failed(std::size_t evaluations = 100) { return {false, 1.0, evaluations}; }

TEST(LocalSeedSummary, CountsWinsAndTakesMediansOverTheSeeds) {
  // Rows: ours, peer A, peer B. Four seeds, worked out by hand:
  //   seed 0: ours 100, A 110, B 90     -> ratio 100/90, ours not cheapest
  //   seed 1: ours 100, A 100, B fails  -> ratio 1, a tie is no win
  //   seed 2: ours 95,  A fails, B 120  -> ratio 95/120, cheapest
  //   seed 3: ours fails, A 80, B 85    -> no ratio, no win, A and B not beaten
  const std::vector<std::vector<LocalOutcome>> seeds{
      {ok(100.0, 10), ok(110.0, 12), ok(90.0, 14)},
      {ok(100.0, 20), ok(100.0, 22), failed(24)},
      {ok(95.0, 30), failed(32), ok(120.0, 34)},
      {failed(40), ok(80.0, 42), ok(85.0, 44)},
  };
  const LocalSeedSummary s = summarise_local_seeds(seeds);
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_EQ(s.rows[0].feasible, 3u);
  EXPECT_EQ(s.rows[1].feasible, 3u);
  EXPECT_EQ(s.rows[2].feasible, 3u);
  // Medians with the infeasible seed as +infinity: ours {95, 100, 100, inf} -> 100;
  // A {80, 100, 110, inf} -> 105; B {85, 90, 120, inf} -> 105.
  EXPECT_DOUBLE_EQ(s.rows[0].median_j, 100.0);
  EXPECT_DOUBLE_EQ(s.rows[1].median_j, 105.0);
  EXPECT_DOUBLE_EQ(s.rows[2].median_j, 105.0);
  EXPECT_DOUBLE_EQ(s.rows[0].evaluations_p50, 25.0);
  EXPECT_DOUBLE_EQ(s.rows[2].evaluations_p50, 29.0);
  // Ours cheaper than A: seed 0 (100 < 110) and seed 2 (A failed); not the tie, not seed 3.
  EXPECT_EQ(s.rows[1].ours_cheaper, 2u);
  // Than B: seed 1 (B failed) and seed 2 (95 < 120).
  EXPECT_EQ(s.rows[2].ours_cheaper, 2u);
  ASSERT_EQ(s.ratios.size(), 3u);
  EXPECT_DOUBLE_EQ(s.ratios[0], 100.0 / 90.0);
  EXPECT_DOUBLE_EQ(s.ratios[1], 1.0);
  EXPECT_DOUBLE_EQ(s.ratios[2], 95.0 / 120.0);
  EXPECT_DOUBLE_EQ(s.ratio_median, 1.0);
  EXPECT_DOUBLE_EQ(s.ratio_worst, 100.0 / 90.0);
  EXPECT_EQ(s.ours_cheapest, 1u);
}

TEST(LocalSeedSummary, MedianIsInfiniteWhenHalfTheSeedsFail) {
  const std::vector<std::vector<LocalOutcome>> seeds{{ok(10.0), failed()}, {failed(), failed()}};
  const LocalSeedSummary s = summarise_local_seeds(seeds);
  EXPECT_TRUE(std::isinf(s.rows[0].median_j));
  EXPECT_EQ(s.rows[1].ours_cheaper, 1u);
  EXPECT_EQ(s.ours_cheapest, 1u);  // no peer found one
  EXPECT_TRUE(s.ratios.empty());
  EXPECT_TRUE(std::isnan(s.ratio_median));
}

TEST(LocalSeedSummary, AJWithinRoundingOfAnotherIsATie) {
  // The same detour reached two ways differs in J by parts in 10^10: no win either way.
  // A part in 10^8 is a real difference, and counts.
  const double j = 21322.8;
  const std::vector<std::vector<LocalOutcome>> seeds{
      {ok(j * (1.0 - 5e-10)), ok(j)},  // ours lower by rounding: a tie
      {ok(j), ok(j * (1.0 - 5e-10))},  // the peer lower by rounding: a tie, ours not cheaper
      {ok(j * (1.0 - 1e-8)), ok(j)},   // ours lower by more: a win
  };
  const LocalSeedSummary s = summarise_local_seeds(seeds);
  EXPECT_EQ(s.rows[1].ours_cheaper, 1u);
  EXPECT_EQ(s.ours_cheapest, 1u);
  ASSERT_EQ(s.ratios.size(), 3u);
  EXPECT_LT(s.ratios[0], 1.0);  // the ratios are the plain quotients
}

TEST(LocalSeedSummary, RejectsNoSeedsAndRaggedRows) {
  EXPECT_THROW(summarise_local_seeds({}), std::invalid_argument);
  const std::vector<std::vector<LocalOutcome>> ragged{{ok(1.0), ok(2.0)}, {ok(1.0)}};
  EXPECT_THROW(summarise_local_seeds(ragged), std::invalid_argument);
  const std::vector<std::vector<LocalOutcome>> empty_rows{{}};
  EXPECT_THROW(summarise_local_seeds(empty_rows), std::invalid_argument);
}

}  // namespace
}  // namespace uavplan
