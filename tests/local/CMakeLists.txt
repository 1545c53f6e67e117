uavplan_add_test(uavplan_local_tests
  de_local_replanner_test.cpp
  differential_evolution_test.cpp
  sparse_astar_local_replanner_test.cpp
  local_seed_summary_test.cpp
  local_stop_test.cpp
  paper_de_test.cpp
  taut_detour_test.cpp)
