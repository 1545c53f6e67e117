uavplan_add_test(uavplan_core_tests
  deadline_test.cpp
  sample_quantile_test.cpp)
