uavplan_add_test(uavplan_planners_tests
  grid_astar_test.cpp
  sparse_astar_test.cpp
  improved_sparse_astar_test.cpp
  cost_to_go_grid_test.cpp
  path_relaxation_test.cpp
  planner_factory_test.cpp
  stop_request_test.cpp)
