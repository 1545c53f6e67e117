#include "uavplan/planners/planner_factory.hpp"

#include <gtest/gtest.h>

#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

TEST(PlannerFactory, EveryListedNameBuildsThePlannerOfThatName) {
  const auto names = global_planner_names();
  ASSERT_EQ(names.size(), 3u);
  for (const auto& name : names) {
    const auto planner = make_global_planner(name);
    ASSERT_NE(planner, nullptr);
    EXPECT_EQ(planner->name(), name);
    EXPECT_FALSE(planner->parameters().empty());
  }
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
