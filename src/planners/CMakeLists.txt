target_sources(uavplan PRIVATE plan_status.cpp)
target_sources(uavplan PRIVATE
  improved_sparse_astar.cpp
  planner_factory.cpp
  planner_support.cpp
  sparse_astar.cpp)
target_sources(uavplan PRIVATE grid_astar.cpp)
