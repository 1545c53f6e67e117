target_sources(uavplan PRIVATE
  flown_dynamics.cpp
  trajectory_validator.cpp
  violation.cpp)
