add_executable(uavplan_cli
  main.cpp
  bench_command.cpp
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
# `bench peers` needs the optional peers library; without it the command says so. Its
# command line is in the unity batch below either way; only the run differs, in a file
# outside the batch, so switching the peers on compiles that one file and not the batch.
if(UAVPLAN_WITH_PEERS)
  set(uavplan_bench_peers_source peers_command.cpp)
  target_link_libraries(uavplan_cli PRIVATE uavplan::peers)
else()
  set(uavplan_bench_peers_source bench_peers_unavailable.cpp)
endif()
target_sources(uavplan_cli PRIVATE ${uavplan_bench_peers_source})
set_source_files_properties(${uavplan_bench_peers_source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
set_target_properties(uavplan_cli PROPERTIES OUTPUT_NAME uavplan)
target_link_libraries(uavplan_cli PRIVATE uavplan::uavplan uavplan_compile_options CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(uavplan_cli PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
# Every command includes CLI11 2.1, whose header alone emits about 2,000 functions (its
# global validators): 15 s per file at -O3, a minute under the sanitizers. One unity batch
# compiles it once instead of thirteen times.
set_target_properties(uavplan_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# In the sanitizer build the CLI's own code (option parsing, files, reports) is compiled
# at -O0: the work its tests exercise is in the library, which keeps -O1, and CLI11's
# functions at -O1 under ASan made this batch the longest single compile of CI.
if(UAVPLAN_SANITIZE)
  target_compile_options(uavplan_cli PRIVATE -O0)
endif()
