uavplan_component(planners
  PUBLIC_COMPONENTS core cost map path search vehicle
  SOURCES
    cost_to_go_grid.cpp
    grid_astar.cpp
    improved_sparse_astar.cpp
    path_relaxation.cpp
    plan_status.cpp
    planner_factory.cpp
    planner_support.cpp
    refined_sparse_astar.cpp
    sparse_astar.cpp
)
