add_executable(uavplan_cli
  main.cpp
  bench_voxel_command.cpp
  campaign_command.cpp
  check_command.cpp
  compare_command.cpp
  export_command.cpp
  interruption.cpp
  map_command.cpp
  plan_command.cpp
  plot_command.cpp
  run_command.cpp
  run_directory.cpp
  scenario_argument.cpp
  validate_command.cpp)
# `bench peers` needs the optional peers library; without it the command says so.
if(UAVPLAN_WITH_PEERS)
  target_sources(uavplan_cli PRIVATE peers_command.cpp)
  target_link_libraries(uavplan_cli PRIVATE uavplan::peers)
else()
  target_sources(uavplan_cli PRIVATE bench_peers_unavailable.cpp)
endif()
set_target_properties(uavplan_cli PROPERTIES OUTPUT_NAME uavplan)
target_link_libraries(uavplan_cli PRIVATE uavplan::uavplan uavplan_compile_options CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(uavplan_cli PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
# Every command includes CLI11 2.1, whose header alone emits about 2,000 functions (its
# global validators): 15 s per file at -O3, a minute under the sanitizers. One unity batch
# compiles it once instead of thirteen times.
set_target_properties(uavplan_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
