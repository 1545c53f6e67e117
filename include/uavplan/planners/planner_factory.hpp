#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

/// A global planner by its command-line name ("sparse-astar", "improved-sparse-astar",
/// "refined-sparse-astar", "grid-astar"), with default options. Throws InputError naming the valid names otherwise.
std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name);

/// Every name make_global_planner accepts, in a stable order.
std::vector<std::string> global_planner_names();

}  // namespace uavplan
