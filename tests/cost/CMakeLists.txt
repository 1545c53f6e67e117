uavplan_add_test(uavplan_cost_tests
  cost_comparison_test.cpp
  cost_model_test.cpp
  threat_grid_exposure_test.cpp)
