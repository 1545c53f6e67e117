// Planners by name with parameters by name: each name reaches its option (parameters()
// reports it back), the refined planner starts from its own configuration, and a wrong
// name or value is refused naming it.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/planner_factory.hpp"

namespace uavplan {
namespace {

std::map<std::string, double> reported(const GlobalPlanner& p) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : p.parameters()) out[name] = value;
  return out;
}

TEST(PlannerParameters, EveryReportedParameterCanBeSetAndIsReportedBack) {
  for (const std::string& name : global_planner_names()) {
    const auto defaults = reported(*make_global_planner(name));
    ASSERT_FALSE(defaults.empty()) << name;
    for (const auto& [parameter, value] : defaults) {
      // A value beside the default that every parameter's range admits: switches flip,
      // counts and lengths move by one step.
      double other = value == 0.0 ? 1.0 : value == 1.0 ? 0.0 : value + 1.0;
      if (parameter == "heading_branches" || parameter == "climb_branches" ||
          parameter == "exhausted_retry_climb_branches") {
        other = value + 2.0;  // odd counts
      }
      if (parameter == "heuristic_weight") other = 1.5;
      if (parameter == "relaxation_initial_step_fraction" || parameter == "relaxation_min_step_fraction") {
        other = value / 2.0;
      }
      const PlannerParameter set[] = {{parameter, other}};
      const auto planner = make_global_planner(name, set);
      EXPECT_EQ(reported(*planner).at(parameter), other) << name << " " << parameter;
    }
  }
}

TEST(PlannerParameters, TheRefinedPlannerStartsFromItsOwnConfiguration) {
  const auto refined = reported(*make_global_planner("refined-sparse-astar"));
  const PlannerParameter one[] = {{"shortcut", 1.0}};
  const auto changed = reported(*make_global_planner("refined-sparse-astar", one));
  EXPECT_EQ(changed.at("heuristic_weight"), refined.at("heuristic_weight"));
  EXPECT_EQ(changed.at("climb_branches"), refined.at("climb_branches"));
  EXPECT_NE(refined.at("heuristic_weight"),
            reported(*make_global_planner("improved-sparse-astar")).at("heuristic_weight"));
  EXPECT_EQ(make_global_planner("refined-sparse-astar", one)->name(), "refined-sparse-astar");
}

TEST(PlannerParameters, AWrongNameOrValueIsRefusedNamingIt) {
  auto refused = [](const std::string& planner, PlannerParameter p) -> std::string {
    const PlannerParameter set[] = {p};
    try {
      (void)make_global_planner(planner, set);
    } catch (const InputError& e) { return e.field() + ": " + e.reason(); }
    return "accepted";
  };
  EXPECT_NE(refused("sparse-astar", {"heading_branch", 3}).find("valid: heading_branches"), std::string::npos);
  EXPECT_EQ(refused("sparse-astar", {"heading_branches", 2.5}).rfind("heading_branches: must be a whole number", 0),
            0u);
  EXPECT_EQ(refused("improved-sparse-astar", {"shortcut", 2}).rfind("shortcut: must be 0 or 1", 0), 0u);
  EXPECT_EQ(refused("grid-astar", {"horizontal_cell_m", -1}).rfind("horizontal_cell_m: must not be negative", 0), 0u);
  EXPECT_EQ(refused("grid-astar", {"heading_branches", 3}).rfind("heading_branches: not a parameter of grid-astar", 0),
            0u);
  EXPECT_EQ(refused("sparse-astar", {"heuristic_weight", 0.5}).find("accepted"), std::string::npos);
}

}  // namespace
}  // namespace uavplan
