uavplan_component(vehicle
  PUBLIC_COMPONENTS core map path
  SOURCES
    flown_dynamics.cpp
    trajectory_validator.cpp
    violation.cpp
)
