# Every command's code, compiled once for the program and, with the peers, for its
# uavplan-peers twin (below).
add_library(uavplan_cli_commands OBJECT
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
target_link_libraries(uavplan_cli_commands PUBLIC uavplan::uavplan uavplan_compile_options CLI11::CLI11
                                                  nlohmann_json::nlohmann_json)
target_compile_definitions(uavplan_cli_commands PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
add_executable(uavplan_cli)
target_link_libraries(uavplan_cli PRIVATE uavplan_cli_commands)
# `bench peers` needs the optional peers library; without it the command says so. With it,
# OMPL, pagmo2 and what they load (Boost, TBB, ODE: 35 shared libraries, 0.09 s of CPU at
# every start, docs/performance.md "Process start-up") are linked only into uavplan-peers,
# the same commands with the peers, and `uavplan bench peers` runs that program in its
# place (execv), so every other command starts without them. Its run is in a file outside
# the unity batch, so switching the peers on compiles that one file and not the batch.
if(UAVPLAN_WITH_PEERS)
  target_sources(uavplan_cli PRIVATE bench_peers_exec.cpp)
  target_compile_definitions(uavplan_cli PRIVATE UAVPLAN_PEERS_PROGRAM="uavplan-peers")
  add_executable(uavplan_peers_cli peers_command.cpp)
  target_link_libraries(uavplan_peers_cli PRIVATE uavplan_cli_commands uavplan::peers)
  set_target_properties(uavplan_peers_cli PROPERTIES OUTPUT_NAME uavplan-peers)
  # Building the program builds its twin: `bench peers` needs it beside the program.
  add_dependencies(uavplan_cli uavplan_peers_cli)
else()
  target_sources(uavplan_cli PRIVATE bench_peers_unavailable.cpp)
endif()
set_target_properties(uavplan_cli PROPERTIES OUTPUT_NAME uavplan)
# Every command includes CLI11 2.1, whose header alone emits about 2,000 functions (its
# global validators): 15 s per file at -O3, a minute under the sanitizers. One unity batch
# compiles it once instead of thirteen times.
set_target_properties(uavplan_cli_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# In the sanitizer build the CLI's own code (option parsing, files, reports) is compiled
# at -O0: the work its tests exercise is in the library, which keeps -O1, and CLI11's
# functions at -O1 under ASan made this batch the longest single compile of CI.
if(UAVPLAN_SANITIZE)
  target_compile_options(uavplan_cli_commands PRIVATE -O0)
endif()
