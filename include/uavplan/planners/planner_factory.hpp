#pragma once
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

/// A global planner by its command-line name ("sparse-astar", "improved-sparse-astar",
/// "refined-sparse-astar", "grid-astar"), with default options. Throws InputError naming the valid names otherwise.
std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name);
/// The same with some of its parameters set, by the names parameters() reports (0 for a
/// length or bin count means the planner's derived default, 0/1 for a switch). Throws
/// InputError naming the parameter when a name is not the planner's or a value is out of
/// its range. The refined planner's parameters start from its refined configuration.
std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name, std::span<const PlannerParameter> parameters);

/// Every name make_global_planner accepts, in a stable order.
std::vector<std::string> global_planner_names();

}  // namespace uavplan
