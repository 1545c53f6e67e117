uavplan_add_test(uavplan_sim_tests
  certified_flight_test.cpp
  flight_simulator_test.cpp
  paper_scenes_test.cpp
  point_mass_test.cpp
  simulation_stop_test.cpp)
uavplan_optimise_test_sources(certified_flight_test.cpp)
