include(GoogleTest)

# The test executables share one precompiled header (GoogleTest, nlohmann-json, Eigen and
# the standard library), built once by this object library, and compile their own code at
# -O1: the library under test keeps the build type's optimisation, and the tests' bodies
# are not what is measured (docs/building.md).
add_library(uavplan_test_pch OBJECT pch_host.cpp)
target_link_libraries(uavplan_test_pch PRIVATE uavplan::uavplan uavplan_compile_options GTest::gtest
                      nlohmann_json::nlohmann_json)
uavplan_precompile(uavplan_test_pch JSON GTEST)
if(UAVPLAN_SANITIZE)
  # Instrumented code is the slow part of a sanitizer build; the tests' own code at -O0
  # compiles in half the time of -O1, and the library under test stays optimised.
  set(uavplan_test_optimisation -O0)
else()
  set(uavplan_test_optimisation $<$<NOT:$<CONFIG:Debug>>:-O1>)
endif()
target_compile_options(uavplan_test_pch PRIVATE ${uavplan_test_optimisation})

# Wall-clock bounds in the tests (a time budget honoured within a bound) are multiplied
# by this: instrumented or unoptimised code runs several times slower, and the machines
# are shared. Only a bound that is itself the property under test is scaled; where the
# clock is not what is tested, the tests give budgets that never decide the outcome.
if(UAVPLAN_SANITIZE)
  set(uavplan_test_time_scale 10)
else()
  set(uavplan_test_time_scale $<IF:$<CONFIG:Debug>,4,1>)
endif()

# One test executable per component; each folder adds its own with uavplan_add_test.
function(uavplan_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uavplan::uavplan uavplan_compile_options GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_definitions(${name} PRIVATE
    UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UAVPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    UAVPLAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    UAVPLAN_TEST_TIME_SCALE=${uavplan_test_time_scale})
  target_precompile_headers(${name} REUSE_FROM uavplan_test_pch)
  target_compile_options(${name} PRIVATE ${uavplan_pch_warning_workaround})
  target_compile_options(${name} PRIVATE ${uavplan_test_optimisation})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# Test files whose own loops are the work (brute-force sampling against the exact checks)
# keep -O1 in the sanitizer build too, where -O0 would make them minutes long; they build
# without the shared header, which needs the same optimisation level.
function(uavplan_optimise_test_sources)
  if(UAVPLAN_SANITIZE)
    set_source_files_properties(${ARGN} PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS -O1)
  endif()
endfunction()

foreach(component core map vehicle cost search planners local sim scenario io plot facade cli golden layering)
  add_subdirectory(${component})
endforeach()
if(UAVPLAN_WITH_PEERS)
  add_subdirectory(peers)
endif()

find_program(UAVPLAN_GIT git)
# The tree is formatted with its .clang-format (Debian's clang-format 14, installed by
# scripts/setup.sh): `git ls-files '*.cpp' '*.hpp' | xargs clang-format -i` fixes it.
find_program(UAVPLAN_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(UAVPLAN_CLANG_FORMAT AND UAVPLAN_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME Format.TheTreeIsFormatted
           COMMAND sh -c "'${UAVPLAN_GIT}' ls-files '*.cpp' '*.hpp' '*.cpp.in' | xargs '${UAVPLAN_CLANG_FORMAT}' --dry-run -Werror --style=file"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# scripts/mutants.sh is a long run of its own (docs/mutants.md); CI keeps its patches
# applicable to the tree, so the script does not rot between its runs.
if(UAVPLAN_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME Mutants.PatchesApplyToTheTree
           COMMAND sh -c "for p in scripts/mutants/*.patch; do '${UAVPLAN_GIT}' apply --check \"$p\" || exit 1; done"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The Python package's tests (pytest, Debian python3-pytest), one ctest test per file.
if(UAVPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
