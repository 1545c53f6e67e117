uavplan_component(sim
  PUBLIC_COMPONENTS core cost local map path planners scenario vehicle
  PRIVATE_LIBRARIES Threads::Threads
  SOURCES
    campaign.cpp
    contingency.cpp
    escape_manoeuvre.cpp
    event_monitor.cpp
    flight_simulator.cpp
    flown_track_judge.cpp
    hold_exits.cpp
    least_harm.cpp
    mission_runner.cpp
    path_guidance.cpp
    plan_repair.cpp
    point_mass.cpp
    replan_action.cpp
    replan_statistics.cpp
    replanning.cpp
)
