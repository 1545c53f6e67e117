uavplan_component(facade
  PUBLIC_COMPONENTS core cost local map planners scenario sim vehicle
  PRIVATE_COMPONENTS formats plot scenario_io
  SOURCES
    mission.cpp
)
