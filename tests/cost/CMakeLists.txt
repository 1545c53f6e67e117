uavplan_add_test(uavplan_cost_tests
  cost_model_test.cpp)
