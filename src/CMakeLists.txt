# The library is one target per component (docs/architecture.md, "Components and their
# targets"): uavplan_<name>, uavplan::<name> in the build tree and in the installed
# package, each linking the components it uses, PUBLIC when its public headers include
# theirs and PRIVATE when only its sources do. The declarations below are also the table
# tests/layering checks every #include "uavplan/<component>/..." against.
# uavplan (uavplan::uavplan) is what consumers link: all the components.

# GDAL is not linked: src/geo/gdal_library.cpp opens it on first use (dlopen), so that a
# run that reads no raster, KML or GeoTIFF never maps it (docs/architecture.md). Only its
# headers are needed to build.
add_library(uavplan_gdal_headers INTERFACE)
target_include_directories(uavplan_gdal_headers SYSTEM INTERFACE $<TARGET_PROPERTY:GDAL::GDAL,INTERFACE_INCLUDE_DIRECTORIES>)

# One precompiled header for every component, built once by this object library (the
# components compile with the same options, so they can reuse it).
add_library(uavplan_pch OBJECT pch_host.cpp)
target_link_libraries(uavplan_pch PRIVATE $<BUILD_INTERFACE:uavplan_compile_options> Eigen3::Eigen)
uavplan_precompile(uavplan_pch)

# The layering check (scripts/check_layering.py) runs before each component is archived.
find_package(Python3 COMPONENTS Interpreter QUIET)
set_property(GLOBAL PROPERTY uavplan_component_targets)
set_property(GLOBAL PROPERTY uavplan_layering_table)

# Records a component's place in the layering (the table tests/layering checks):
# uavplan_declare_layering(name [PUBLIC_COMPONENTS ...] [PRIVATE_COMPONENTS ...])
function(uavplan_declare_layering name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC_COMPONENTS;PRIVATE_COMPONENTS")
  list(JOIN arg_PUBLIC_COMPONENTS " " public)
  list(JOIN arg_PRIVATE_COMPONENTS " " private)
  set_property(GLOBAL APPEND PROPERTY uavplan_layering_table "${name}:${public}:${private}")
endfunction()

# uavplan_component(name SOURCES ... [PUBLIC_COMPONENTS ...] [PRIVATE_COMPONENTS ...]
#                   [PUBLIC_LIBRARIES ...] [PRIVATE_LIBRARIES ...])
# Adds the library uavplan_<name> (alias uavplan::<name>) of src/<name>/, whose public
# headers are include/uavplan/<name>/. Called from src/<name>/CMakeLists.txt, so that
# source file properties set there apply.
function(uavplan_component name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" ""
                        "SOURCES;PUBLIC_COMPONENTS;PRIVATE_COMPONENTS;PUBLIC_LIBRARIES;PRIVATE_LIBRARIES")
  set(target uavplan_${name})
  add_library(${target} ${arg_SOURCES})
  add_library(uavplan::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Our warnings and sanitizers apply to our own targets only (BUILD_INTERFACE, linked
  # explicitly by apps, tests and benchmarks), never to a project that consumes the
  # package; consumers get just the language level.
  target_compile_features(${target} PUBLIC cxx_std_20)
  list(TRANSFORM arg_PUBLIC_COMPONENTS PREPEND uavplan_ OUTPUT_VARIABLE public_targets)
  list(TRANSFORM arg_PRIVATE_COMPONENTS PREPEND uavplan_ OUTPUT_VARIABLE private_targets)
  target_link_libraries(${target}
    PUBLIC ${public_targets} ${arg_PUBLIC_LIBRARIES}
    PRIVATE ${private_targets} $<BUILD_INTERFACE:uavplan_compile_options> ${arg_PRIVATE_LIBRARIES})
  target_precompile_headers(${target} REUSE_FROM uavplan_pch)
  target_compile_options(${target} PRIVATE ${uavplan_pch_warning_workaround})
  # Files with a UNITY_GROUP compile as one unit (the JSON files, below); every other file
  # compiles on its own as usual.
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  # A component whose files include another it does not declare fails to build.
  if(Python3_Interpreter_FOUND)
    add_custom_command(TARGET ${target} PRE_LINK
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
              --table ${PROJECT_BINARY_DIR}/uavplan_layering.txt --root ${PROJECT_SOURCE_DIR} --component ${name}
      VERBATIM)
  endif()
  set_property(GLOBAL APPEND PROPERTY uavplan_component_targets ${target})
  uavplan_declare_layering(${name} PUBLIC_COMPONENTS ${arg_PUBLIC_COMPONENTS}
                           PRIVATE_COMPONENTS ${arg_PRIVATE_COMPONENTS})
endfunction()

# In layering order: each component uses only components before it.
set(uavplan_components core path map vehicle cost search planners local scenario sim geo formats scenario_io
                       reports plot facade)
# The fuzz targets read files: they need the readers and what a scenario's checks use (the
# map, the validator), not the planners, the simulation, the reports or the figures. Leaving
# those out of the fuzz build saves compiling half the library a third time in CI.
if(UAVPLAN_FUZZ)
  list(REMOVE_ITEM uavplan_components planners local sim reports plot facade)
endif()
foreach(component ${uavplan_components})
  add_subdirectory(${component})
endforeach()
# The peers (src/peers, uavplan_peers, only with UAVPLAN_WITH_PEERS) sit on top of the
# library and link all of it; their includes are checked like the components'.
uavplan_declare_layering(peers PUBLIC_COMPONENTS core cost local map planners scenario vehicle
                         PRIVATE_COMPONENTS sim)

# What consumers link: every component (uavplan::uavplan from find_package and
# add_subdirectory alike).
get_property(uavplan_component_targets GLOBAL PROPERTY uavplan_component_targets)
add_library(uavplan INTERFACE)
add_library(uavplan::uavplan ALIAS uavplan)
set_target_properties(uavplan PROPERTIES EXPORT_NAME uavplan)
target_link_libraries(uavplan INTERFACE ${uavplan_component_targets})
set(uavplan_component_targets ${uavplan_component_targets} PARENT_SCOPE)

# The layering table for tests/layering (component: public components: private components).
get_property(uavplan_layering_table GLOBAL PROPERTY uavplan_layering_table)
list(JOIN uavplan_layering_table "\n" uavplan_layering_text)
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/uavplan_layering.txt CONTENT "${uavplan_layering_text}\n")
