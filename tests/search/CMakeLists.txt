uavplan_add_test(uavplan_search_tests
  moving_ai_test.cpp
  voxel_astar_test.cpp
  search_stop_test.cpp
  flat_node_index_test.cpp)
