target_sources(uavplan PRIVATE
  airspace_file.cpp
  atomic_file.cpp
  elevation_raster.cpp
  geodetic_csv_export.cpp
  geojson_export.cpp
  geotiff_map_export.cpp
  kml_export.cpp
  local_geodetic_frame.cpp
  mission.cpp
  mission_export.cpp
  moving_ai.cpp
  qgc_plan_export.cpp
  qgc_plan_reader.cpp
  wpl_export.cpp
  wpl_reader.cpp
  report_json.cpp
  scenario_loader.cpp
  simulation_json.cpp
  trajectory_csv.cpp)

# The built-in scene is compiled from scenarios/paper-mountain.yaml so that the file stays
# the single source of truth; editing it re-runs the configure step.
set(uavplan_paper_mountain_yaml ${PROJECT_SOURCE_DIR}/scenarios/paper-mountain.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${uavplan_paper_mountain_yaml})
file(READ ${uavplan_paper_mountain_yaml} UAVPLAN_PAPER_MOUNTAIN_YAML)
if(UAVPLAN_PAPER_MOUNTAIN_YAML MATCHES "\\)uavplan_yaml")
  message(FATAL_ERROR "paper-mountain.yaml contains the raw-string delimiter used to embed it")
endif()
configure_file(builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)
target_sources(uavplan PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
