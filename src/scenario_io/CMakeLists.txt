# The scenario loader: scenario files (YAML), their overrides and their pop-up events, and
# the built-in scenes.
uavplan_component(scenario_io
  PUBLIC_COMPONENTS map scenario
  PRIVATE_COMPONENTS core geo vehicle
  PRIVATE_LIBRARIES yaml-cpp
  SOURCES
    scenario_loader.cpp
    scenario_overrides.cpp
    scenario_with_events.cpp
)

# The built-in scenes are compiled from scenarios/paper-*.yaml so that the files stay the
# single source of truth; editing one re-runs the configure step.
foreach(scene mountain urban)
  string(TOUPPER ${scene} scene_upper)
  set(scene_yaml ${PROJECT_SOURCE_DIR}/scenarios/paper-${scene}.yaml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene_yaml})
  file(READ ${scene_yaml} UAVPLAN_PAPER_${scene_upper}_YAML)
  if(UAVPLAN_PAPER_${scene_upper}_YAML MATCHES "\\)uavplan_yaml")
    message(FATAL_ERROR "paper-${scene}.yaml contains the raw-string delimiter used to embed it")
  endif()
endforeach()
configure_file(builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)
target_sources(uavplan_scenario_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
