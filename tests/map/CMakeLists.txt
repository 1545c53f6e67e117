uavplan_add_test(uavplan_map_tests
  analytic_terrain_test.cpp
  conservative_map_property_test.cpp
  ellipse_distance_test.cpp
  equivalent_digital_map_test.cpp
  exact_check_property_test.cpp
  floor_build_test.cpp
  flyable_path_test.cpp
  footprint_ground_test.cpp
  lazy_dilated_grid_test.cpp
  lazy_fused_layer_test.cpp
  lazy_ground_test.cpp
  map_copies_threads_test.cpp
  polygon_test.cpp
  threat_grid_test.cpp)
uavplan_optimise_test_sources(exact_check_property_test.cpp ellipse_distance_test.cpp
                               conservative_map_property_test.cpp)
