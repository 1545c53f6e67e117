uavplan_add_test(uavplan_vehicle_tests
  flown_dynamics_test.cpp
  trajectory_validator_test.cpp)
