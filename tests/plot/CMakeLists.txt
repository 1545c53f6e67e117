uavplan_add_test(uavplan_plot_tests
  altitude_profile_test.cpp
  axis_ticks_test.cpp
  marching_squares_test.cpp
  perspective_camera_test.cpp
  plot_test_environment.cpp
  run_directory_plot_test.cpp
  run_figures_test.cpp
  terrain_colour_map_test.cpp)
# The tests decode the PNGs they produce; cairo is private to the library.
target_link_libraries(uavplan_plot_tests PRIVATE PkgConfig::CAIRO)
