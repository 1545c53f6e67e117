#!/usr/bin/env bash
# Second README command: install, build and run every test, in an optimised build and
# under AddressSanitizer + UndefinedBehaviorSanitizer, then check that an outside project
# can find_package(uavplan) from an install.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# ccache (installed by setup) makes rebuilds cheap; CMake reads this variable itself.
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
# ccache caches a file compiled with a precompiled header only with these sloppiness flags.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
jobs=$(nproc)

echo "== release build and tests"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"

echo "== install and consume with find_package"
./tests/cmake_export/run.sh build/release
