#include "uavplan/planners/planner_factory.hpp"

#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/grid_astar.hpp"
#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace uavplan {

std::vector<std::string> global_planner_names() {
  return {"sparse-astar", "improved-sparse-astar", "refined-sparse-astar", "grid-astar"};
}

std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name) {
  if (name == "sparse-astar") return std::make_unique<SparseAStar>();
  if (name == "improved-sparse-astar") return std::make_unique<ImprovedSparseAStar>();
  if (name == "refined-sparse-astar") return std::make_unique<RefinedSparseAStar>();
  if (name == "grid-astar") return std::make_unique<GridAStar>();
  std::string valid;
  for (const auto& n : global_planner_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "planner", "unknown planner '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace uavplan
