target_sources(uavplan PRIVATE
  event_monitor.cpp
  flight_simulator.cpp
  mission_runner.cpp
  campaign.cpp
  plan_repair.cpp
  point_mass.cpp
  path_guidance.cpp)
