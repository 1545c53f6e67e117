#!/usr/bin/env bash
# ThreadSanitizer on the one structure that reads write: the lazily dilated floor, which
# must stay safe when threads read one map at once (docs/robustness.md, "Threads").
# Built by hand from the few sources it needs, so that this costs seconds, not a third
# build of the library. Usage: tests/tsan/run.sh [BUILD_DIR] (default build/tsan).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-build/tsan}
mkdir -p "$out"
${CXX:-c++} -std=gnu++20 -O1 -g -fsanitize=thread -Wall -Wextra -Werror \
  -Iinclude -isystem /usr/include/eigen3 \
  src/map/lazy_dilated_grid.cpp src/map/grid_dilation.cpp src/map/height_grid.cpp \
  src/path/path_piece.cpp src/path/flyable_path.cpp tests/map/lazy_dilated_grid_test.cpp \
  -lgtest -lgtest_main -pthread -o "$out/lazy_dilated_grid_tsan"
# halt_on_error: a race fails the step even if every assertion held.
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$out/lazy_dilated_grid_tsan"
