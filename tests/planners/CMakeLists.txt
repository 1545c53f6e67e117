uavplan_add_test(uavplan_planners_tests
  grid_astar_test.cpp
  sparse_astar_test.cpp
  improved_sparse_astar_test.cpp
  loose_range_test.cpp
  cost_to_go_grid_test.cpp
  path_relaxation_test.cpp
  planner_factory_test.cpp
  stop_request_test.cpp)

# Issue 11: the sparse planners against the test's own reference optimum (a fine-lattice
# A* over the relaxed problem) on small seeded worlds; fewer worlds under the sanitizers.
uavplan_add_test(uavplan_reference_optimum_tests
  reference_optimum_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/random_world.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/relaxed_reference.cpp)
target_include_directories(uavplan_reference_optimum_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_reference_optimum_tests PRIVATE UAVPLAN_REFERENCE_WORLDS=2)
else()
  target_compile_definitions(uavplan_reference_optimum_tests PRIVATE UAVPLAN_REFERENCE_WORLDS=10)
endif()
uavplan_optimise_test_sources(reference_optimum_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/relaxed_reference.cpp)

# Issue 30 item 1: wherever the test certified a path, every sparse planner finds one.
uavplan_add_test(uavplan_planner_completeness_tests planner_completeness_property_test.cpp)
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_planner_completeness_tests PRIVATE UAVPLAN_SANITIZED)
endif()

# Issue 34 decision 3: the random mountain pairs the paper's planner left unsolved while
# another planner found a certified path; the plans judged by the test's own arithmetic.
uavplan_add_test(uavplan_random_pair_completeness_tests random_pair_completeness_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp)
target_include_directories(uavplan_random_pair_completeness_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
