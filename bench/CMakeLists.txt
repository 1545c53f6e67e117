# Benchmarks are added per component below.

# Grid A* reference: Moving AI voxel scenarios and GridAStar on the paper mountain scene.
add_executable(uavplan_bench_voxel voxel_bench.cpp)
target_link_libraries(uavplan_bench_voxel PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark)
target_compile_definitions(uavplan_bench_voxel PRIVATE
  UAVPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# DE local replanning latency on the paper mountain pop-up, beside the sparse-A* local replanner.
add_executable(uavplan_bench_de de_bench.cpp)
target_link_libraries(uavplan_bench_de PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark)

# The DE ablation and variants over many random pop-up events, against sparse A* (a table).
add_executable(uavplan_de_events de_events.cpp)
target_link_libraries(uavplan_de_events PRIVATE uavplan::uavplan uavplan_compile_options)
# Our sparse A* options re-scored on the pairs of a stored `bench peers --pairs` run.
add_executable(uavplan_pairs_sweep pairs_sweep.cpp)
target_link_libraries(uavplan_pairs_sweep PRIVATE uavplan::uavplan uavplan_compile_options)

# Global planning time of sparse A* and improved sparse A* on both paper scenes.
add_executable(uavplan_bench_planners planners_bench.cpp)
target_link_libraries(uavplan_bench_planners PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark)
target_compile_definitions(uavplan_bench_planners PRIVATE UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")


# Real ground at scale: a 100 km x 100 km area at 30 m cells (load, map, plan, fly, memory).
add_executable(uavplan_bench_real_terrain real_terrain_bench.cpp)
target_link_libraries(uavplan_bench_real_terrain PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark GDAL::GDAL)
target_compile_definitions(uavplan_bench_real_terrain PRIVATE UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Global planning against map size and cell size (table and plot in docs/performance.md).
add_executable(uavplan_bench_scaling scaling_bench.cpp)
target_link_libraries(uavplan_bench_scaling PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark)

# The peers (OMPL planners, pagmo2 optimisers) on the paper scenes; only with UAVPLAN_WITH_PEERS.
if(UAVPLAN_WITH_PEERS)
  add_executable(uavplan_bench_peers peers_bench.cpp)
  target_link_libraries(uavplan_bench_peers PRIVATE uavplan::peers uavplan_compile_options benchmark::benchmark)
  target_compile_definitions(uavplan_bench_peers PRIVATE UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The stages of `uavplan run` (load, planning map, mission) on both paper scenes.
add_executable(uavplan_bench_run run_bench.cpp)
target_link_libraries(uavplan_bench_run PRIVATE uavplan::uavplan uavplan_compile_options benchmark::benchmark)
target_compile_definitions(uavplan_bench_run PRIVATE UAVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
