cmake_minimum_required(VERSION 3.25)
project(uavplan VERSION 0.1.0 DESCRIPTION "UAV 3D trajectory planning: improved sparse A* and differential-evolution replanning" LANGUAGES CXX)

# Tests and benchmarks default on only when uavplan is the top-level project, so that a
# consumer embedding it with add_subdirectory does not build them.
if(PROJECT_IS_TOP_LEVEL)
  set(uavplan_top_level ON)
else()
  set(uavplan_top_level OFF)
endif()
option(UAVPLAN_BUILD_TESTS "Build the unit and end-to-end tests" ${uavplan_top_level})
option(UAVPLAN_BUILD_BENCHMARKS "Build the Google Benchmark targets" ${uavplan_top_level})
option(UAVPLAN_BUILD_APPS "Build the uavplan command-line program" ON)
option(UAVPLAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(UAVPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The peers (OMPL's RRT*, Informed RRT*, BIT*, RRTConnect; pagmo2's DE, SaDE, de1220,
# CMA-ES, PSO) for `uavplan bench peers`: their own library, never part of uavplan.
option(UAVPLAN_WITH_PEERS "Build the OMPL and pagmo2 peers (uavplan_peers) and `uavplan bench peers`" OFF)
# The libFuzzer targets of fuzz/ (clang only; the fuzz preset, docs/robustness.md): the
# library is then instrumented for coverage and built with ASan + UBSan.
option(UAVPLAN_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
# The Python package (python/, docs/python.md): on when pybind11 is found (Debian
# pybind11-dev), never in the fuzz build. Set Python_EXECUTABLE (the presets say
# /usr/bin/python3) since `python3` on PATH may be another interpreter.
set(uavplan_python_default OFF)
# FindPython (Python_EXECUTABLE), not pybind11's older FindPythonLibsNew, which takes the
# first python on PATH.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(pybind11_FOUND AND NOT UAVPLAN_FUZZ)
  set(uavplan_python_default ON)
endif()
option(UAVPLAN_BUILD_PYTHON "Build the uavplan Python package (pybind11)" ${uavplan_python_default})

include(GNUInstallDirs)
# Debian ships GeographicLib's find module outside CMake's default module path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
include(cmake/uavplan_compile_options.cmake)
include(cmake/uavplan_build_speed.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GDAL REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(src)

if(UAVPLAN_WITH_PEERS)
  find_package(ompl QUIET)
  find_package(pagmo QUIET)
  if(NOT ompl_FOUND OR NOT pagmo_FOUND)
    set(missing)
    if(NOT ompl_FOUND)
      list(APPEND missing "OMPL (omplConfig.cmake)")
    endif()
    if(NOT pagmo_FOUND)
      list(APPEND missing "pagmo2 (pagmo-config.cmake)")
    endif()
    list(JOIN missing " and " missing)
    message(FATAL_ERROR "UAVPLAN_WITH_PEERS=ON but ${missing} not found; on Debian: "
                        "UAVPLAN_WITH_PEERS=1 ./scripts/setup.sh (libompl-dev, libpagmo-dev)")
  endif()
  add_subdirectory(src/peers)
endif()

if(UAVPLAN_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/uavplan)
endif()

if(UAVPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(UAVPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(UAVPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()

if(UAVPLAN_BUILD_PYTHON)
  # The static libraries go into the extension module, a shared object (and the
  # components' precompiled header must be built as they are).
  set_target_properties(${uavplan_component_targets} uavplan_pch PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

include(cmake/uavplan_install.cmake)
