# GDAL is not linked: src/geo/gdal_library.cpp opens it on first use (dlopen), so that a
# run that reads no raster, KML or GeoTIFF never maps it (docs/architecture.md). Only its
# headers are needed to build (in GDAL's place among the dependencies, so that the
# compile commands, and with them ccache's keys, stay as they were).
add_library(uavplan_gdal_headers INTERFACE)
target_include_directories(uavplan_gdal_headers SYSTEM INTERFACE $<TARGET_PROPERTY:GDAL::GDAL,INTERFACE_INCLUDE_DIRECTORIES>)

add_library(uavplan)
add_library(uavplan::uavplan ALIAS uavplan)
set_target_properties(uavplan PROPERTIES EXPORT_NAME uavplan)
target_include_directories(uavplan PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Our warnings and sanitizers apply to our own targets only (BUILD_INTERFACE, linked
# explicitly by apps, tests and benchmarks), never to a project that consumes the package;
# consumers get just the language level.
target_compile_features(uavplan PUBLIC cxx_std_20)
target_link_libraries(uavplan
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:uavplan_compile_options> Threads::Threads yaml-cpp $<BUILD_INTERFACE:uavplan_gdal_headers>
          ${GeographicLib_LIBRARIES} PkgConfig::CAIRO ${CMAKE_DL_LIBS})
uavplan_precompile(uavplan)

# Each component lists its own sources (explicitly, no globs) in its folder.
set(uavplan_components core path map vehicle cost search planners local sim scenario io plot facade)
# The fuzz targets read files: they need the readers and what a scenario's checks use (the
# map, the validator), not the planners, the simulation or the figures. The library is a
# static archive, so leaving those out of the fuzz build costs nothing at link time (no
# reader's object refers to them) and saves compiling half the library a third time in CI.
if(UAVPLAN_FUZZ)
  list(REMOVE_ITEM uavplan_components search planners local sim plot facade)
endif()
foreach(component ${uavplan_components})
  add_subdirectory(${component})
endforeach()

# The files that read or write JSON compile as two units, readers and writers: each
# instantiated nlohmann-json's templates on its own (10-20 s per file at -O3, longer under
# the sanitizers, most of it that same code). Two, not one: a unit is one object in the
# archive, and the readers' object must not pull the writers' references to the planners
# and the simulation into a program that links only the readers (the fuzz targets, built
# without those components). Every other file compiles on its own as usual.
set_source_files_properties(geo/airspace_file.cpp formats/qgc_plan_reader.cpp PROPERTIES UNITY_GROUP json_readers)
set_source_files_properties(formats/geojson_export.cpp formats/qgc_plan_export.cpp reports/report_json.cpp
                            reports/simulation_json.cpp plot/run_directory_plot.cpp
                            PROPERTIES UNITY_GROUP json_writers)
# The fuzz build has no planners or simulation, which the report and simulation writers
# refer to: there the .plan writer (fuzz_qgc_plan's round trip) joins the readers' unit.
if(UAVPLAN_FUZZ)
  set_source_files_properties(formats/qgc_plan_export.cpp PROPERTIES UNITY_GROUP json_readers)
endif()
set_target_properties(uavplan PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
