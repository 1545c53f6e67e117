uavplan_add_test(uavplan_sim_tests
  flight_simulator_test.cpp
  point_mass_test.cpp)
