#!/usr/bin/env bash
# ThreadSanitizer on what threads share: the lazily dilated floor, which reads write, and
# the grids a map's copies share until they write them (copy on write), which must stay
# safe when a campaign's flights copy and change one planning map at once
# (docs/robustness.md, "Threads"; docs/performance.md, "Maps that share their grids").
# Built by hand from the few sources it needs, so that this costs a minute, not a third
# build of the library. Usage: tests/tsan/run.sh [BUILD_DIR] (default build/tsan).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-build/tsan}
mkdir -p "$out"
${CXX:-c++} -std=gnu++20 -O1 -g -fsanitize=thread -Wall -Wextra -Werror \
  -Iinclude -isystem /usr/include/eigen3 \
  src/map/lazy_dilated_grid.cpp src/map/lazy_fused_layer.cpp src/map/grid_dilation.cpp src/map/height_grid.cpp \
  src/map/equivalent_digital_map.cpp src/map/analytic_terrain.cpp src/map/threat.cpp \
  src/map/polygon.cpp src/map/shape_intervals.cpp src/map/no_fly_zone.cpp src/map/threat_node_bounds.cpp \
  src/map/map_memory_budget.cpp src/map/threat_grid.cpp src/core/large_pages.cpp \
  src/path/path_piece.cpp src/path/flyable_path.cpp \
  tests/map/lazy_dilated_grid_test.cpp tests/map/lazy_fused_layer_test.cpp tests/map/map_copies_threads_test.cpp \
  tests/map/lazy_ground_test.cpp \
  -lgtest -lgtest_main -pthread -o "$out/shared_grids_tsan"
# halt_on_error: a race fails the step even if every assertion held.
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$out/shared_grids_tsan"
