#include "uavplan/planners/planner_factory.hpp"

#include <gtest/gtest.h>

#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

TEST(PlannerFactory, EveryListedNameBuildsThePlannerOfThatName) {
  const auto names = global_planner_names();
  ASSERT_EQ(names.size(), 4u);
  for (const auto& name : names) {
    const auto planner = make_global_planner(name);
    ASSERT_NE(planner, nullptr);
    EXPECT_EQ(planner->name(), name);
    EXPECT_FALSE(planner->parameters().empty());
  }
}

TEST(PlannerFactory, TheRefinedPlannerReportsTheStagesItSwitchesOn) {
  const auto planner = make_global_planner("refined-sparse-astar");
  auto value = [&](std::string_view key) {
    for (const auto& [name, v] : planner->parameters()) {
      if (name == key) return v;
    }
    ADD_FAILURE() << "no parameter " << key;
    return -1.0;
  };
  EXPECT_EQ(value("obstacle_aware_heuristic"), 1.0);
  EXPECT_EQ(value("heuristic_weight"), 1.1);
  EXPECT_EQ(value("climb_branches"), 9.0);
  EXPECT_EQ(value("shortcut"), 1.0);
  EXPECT_EQ(value("relax_waypoints"), 1.0);
  // The paper's planner keeps the paper's search.
  const auto paper = make_global_planner("improved-sparse-astar");
  int checked = 0;
  for (const auto& [name, v] : paper->parameters()) {
    if (name == "heuristic_weight" || name == "shortcut") {
      EXPECT_EQ(v, name == "heuristic_weight" ? 1.0 : 0.0) << name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);
}

TEST(PlannerFactory, AnUnknownNameIsAnInputErrorListingTheValidOnes) {
  try {
    (void)make_global_planner("rrt-star");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rrt-star"), std::string::npos) << what;
    for (const auto& name : global_planner_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace uavplan
