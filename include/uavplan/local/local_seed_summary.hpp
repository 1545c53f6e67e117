#pragma once
// A comparison of local replanners summarised over its seeds (`bench peers --local-seeds
// N`): one seed is one draw of every stochastic optimiser, so what a comparison says is
// how often and by how much, not one run's J.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace uavplan {

/// One replanner's result on one seed.
struct LocalOutcome {
  bool feasible = false;
  double j = std::numeric_limits<double>::infinity();  ///< J of the detour (read when feasible)
  std::size_t evaluations = 0;
};

struct LocalRowSummary {
  std::size_t feasible = 0;
  /// Median over the seeds with an infeasible seed counted as +infinity, so it is a
  /// feasible J only when more than half the seeds found one.
  double median_j = std::numeric_limits<double>::infinity();
  double evaluations_p50 = 0.0;
  /// Seeds where ours (row 0) was feasible and this row either was not or had a higher J
  /// (beyond rounding: cheaper_beyond_rounding, cost/cost_comparison.hpp).
  std::size_t ours_cheaper = 0;
};

struct LocalSeedSummary {
  std::vector<LocalRowSummary> rows;  ///< row 0 is ours
  /// Per seed where ours and some peer (rows 1..) are feasible: ours J / the cheapest
  /// feasible peer's J, in seed order.
  std::vector<double> ratios;
  double ratio_median = std::numeric_limits<double>::quiet_NaN();
  double ratio_worst = std::numeric_limits<double>::quiet_NaN();
  /// Seeds where ours was feasible and no peer was feasible at or below its J (within
  /// rounding).
  std::size_t ours_cheapest = 0;
};

/// seeds[s][r]: row r's result on seed s; every seed has the same rows, ours first.
/// Throws std::invalid_argument when there is no seed, no row, or the seeds' rows differ
/// in number.
LocalSeedSummary summarise_local_seeds(std::span<const std::vector<LocalOutcome>> seeds);

}  // namespace uavplan
