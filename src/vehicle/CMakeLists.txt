target_sources(uavplan PRIVATE
  trajectory_validator.cpp
  violation.cpp)
