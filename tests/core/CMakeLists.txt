uavplan_add_test(uavplan_core_tests
  sample_quantile_test.cpp)
