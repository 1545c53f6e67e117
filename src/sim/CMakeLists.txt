target_sources(uavplan PRIVATE
  escape_manoeuvre.cpp
  event_monitor.cpp
  flight_simulator.cpp
  flown_track_judge.cpp
  mission_runner.cpp
  campaign.cpp
  contingency.cpp
  hold_exits.cpp
  least_harm.cpp
  plan_repair.cpp
  replan_action.cpp
  point_mass.cpp
  replanning.cpp
  path_guidance.cpp)
