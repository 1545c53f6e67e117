uavplan_component(scenario
  PUBLIC_COMPONENTS core cost map path vehicle
  SOURCES
    pop_up_event.cpp
    random_endpoints.cpp
    trajectory_check.cpp
)
