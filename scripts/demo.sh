#!/usr/bin/env bash
# First README command: install what is needed, build, and run the main job (plan and
# fly the built-in paper mountain scene with its pop-up threat) into out/paper-mountain.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# ccache (installed by setup) makes rebuilds cheap; CMake reads this variable itself.
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
cmake --preset release >/dev/null
cmake --build --preset release --target uavplan_cli
./build/release/apps/uavplan/uavplan validate
