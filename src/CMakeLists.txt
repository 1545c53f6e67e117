# GDAL is not linked: src/io/gdal_library.cpp opens it on first use (dlopen), so that a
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
foreach(component core path map vehicle cost search planners local sim scenario io plot)
  add_subdirectory(${component})
endforeach()
