add_executable(uavplan_cli
  main.cpp
  check_command.cpp
  validate_command.cpp)
set_target_properties(uavplan_cli PROPERTIES OUTPUT_NAME uavplan)
target_link_libraries(uavplan_cli PRIVATE uavplan::uavplan CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(uavplan_cli PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
