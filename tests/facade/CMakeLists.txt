uavplan_add_test(uavplan_facade_tests
  mission_test.cpp
  floor_build_exactness_test.cpp
  planner_parameters_test.cpp)
