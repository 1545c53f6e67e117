uavplan_component(local
  PUBLIC_COMPONENTS core cost map planners vehicle
  SOURCES
    de_local_replanner.cpp
    detour_objective.cpp
    differential_evolution.cpp
    local_replan_support.cpp
    local_replanner_factory.cpp
    local_seed_summary.cpp
    local_status.cpp
    sparse_astar_local_replanner.cpp
    taut_detour.cpp
    threat_probability_grid.cpp
)
