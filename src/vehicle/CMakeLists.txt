uavplan_component(vehicle
  PUBLIC_COMPONENTS core map path
  SOURCES
    flown_dynamics.cpp
    point_refusal.cpp
    trajectory_validator.cpp
    violation.cpp
)
