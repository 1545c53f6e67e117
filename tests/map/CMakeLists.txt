uavplan_add_test(uavplan_map_tests
  analytic_terrain_test.cpp
  equivalent_digital_map_test.cpp)
