#pragma once
#include <cstddef>
#include <string_view>

#include "uavplan/local/local_replanner.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace uavplan {

struct SparseAStarLocalReplannerOptions {
  SparseAStarOptions search{};
  std::size_t node_budget = 2'000'000;
};

/// The baseline local replanner of Table 2: the sparse A* global planner run from
/// local_start to local_goal with approach_from / depart_to (so both join turns are
/// limited), max_length_m as its range bound and the problem's time budget. The detour is
/// judged exactly like the DE replanner's (approach_from + detour + depart_to).
class SparseAStarLocalReplanner final : public LocalReplanner {
 public:
  explicit SparseAStarLocalReplanner(SparseAStarLocalReplannerOptions options = {});

  std::string_view name() const override { return "sparse-astar"; }
  LocalResult replan(const LocalProblem& problem) override;

 private:
  SparseAStarLocalReplannerOptions options_;
  SparseAStar planner_;
};

}  // namespace uavplan
