target_sources(uavplan PRIVATE plan_status.cpp)
target_sources(uavplan PRIVATE
  cost_to_go_grid.cpp
  improved_sparse_astar.cpp
  path_relaxation.cpp
  planner_factory.cpp
  planner_support.cpp
  refined_sparse_astar.cpp
  sparse_astar.cpp)
target_sources(uavplan PRIVATE grid_astar.cpp)
