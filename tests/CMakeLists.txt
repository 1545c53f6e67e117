include(GoogleTest)

# One test executable per component; each folder adds its own with uavplan_add_test.
function(uavplan_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE uavplan::uavplan uavplan_compile_options GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_definitions(${name} PRIVATE
    UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UAVPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    UAVPLAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

foreach(component map vehicle cost search planners local sim io plot cli)
  add_subdirectory(${component})
endforeach()
