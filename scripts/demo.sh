#!/usr/bin/env bash
# First README command: install what is needed, build, and run the main job: plan the
# built-in paper mountain scene with improved sparse A*, fly it while the pop-up threat
# appears, repair the plan with DE, and write the run directory (CSV, JSON, figures,
# mission files) to out/paper-mountain (or the directory given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/paper-mountain}
./scripts/setup.sh
# ccache (installed by setup) makes rebuilds cheap; CMake reads this variable itself.
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
# ccache caches a file compiled with a precompiled header only with these sloppiness flags.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
cmake --preset release >/dev/null
cmake --build --preset release --target uavplan_cli
./build/release/apps/uavplan/uavplan run --out "$out" --plot --export all
echo "demo: results in $out (figures in $out/figures, mission files mission.*)"
