target_sources(uavplan PRIVATE
  airspace_file.cpp
  atomic_file.cpp
  elevation_raster.cpp
  geodetic_csv_export.cpp
  geojson_export.cpp
  geotiff_map_export.cpp
  gdal_library.cpp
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
  scenario_overrides.cpp
  scenario_with_events.cpp
  simulation_json.cpp
  trajectory_csv.cpp)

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
target_sources(uavplan PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)

# The soname of the GDAL found at configure time, the name gdal_library.cpp opens at run
# time: the dynamic loader then finds it as it would a linked library.
# CMake's FindGDAL sets GDAL_LIBRARY; GDAL's own package config sets the imported location.
set(uavplan_gdal_file ${GDAL_LIBRARY})
foreach(property IMPORTED_LOCATION IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_NONE)
  if(NOT uavplan_gdal_file)
    get_target_property(uavplan_gdal_file GDAL::GDAL ${property})
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${uavplan_gdal_file}
                OUTPUT_VARIABLE uavplan_gdal_headers RESULT_VARIABLE uavplan_objdump_result)
if(NOT uavplan_objdump_result EQUAL 0 OR NOT uavplan_gdal_headers MATCHES "SONAME +([^ \n]+)")
  message(FATAL_ERROR "cannot read the soname of GDAL's library '${uavplan_gdal_file}' with "
                      "'${CMAKE_OBJDUMP} -p' (binutils)")
endif()
set(UAVPLAN_GDAL_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "soname of libgdal, opened on first use")
# Without the library's precompiled header, which was built without this definition.
set_source_files_properties(gdal_library.cpp TARGET_DIRECTORY uavplan PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "UAVPLAN_GDAL_SONAME=\"${UAVPLAN_GDAL_SONAME}\"")
