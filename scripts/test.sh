#!/usr/bin/env bash
# Second README command: install, build and run every test, in an optimised build and
# under AddressSanitizer + UndefinedBehaviorSanitizer, then check that an outside project
# can find_package(uavplan) from an install.
set -euo pipefail
cd "$(dirname "$0")/.."
# The tests read the benchmark maps, DEM tiles and mission files of the shared data folder,
# the sibling of this clone (UAVPLAN_SHARED_DATA_DIR in tests/CMakeLists.txt): without it
# a dozen tests would fail one by one, so say once what is missing instead.
if [ ! -d ../shared/data ]; then
  echo "scripts/test.sh: the shared test data directory is missing: expected $(cd .. && pwd)/shared/data" \
    "(next to this clone; the tests read its voxel3d/, grid2d/ and missions/ files)" >&2
  exit 1
fi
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

echo "== every benchmark once, briefly (no timing asserted)"
./bench/tools/smoke.sh build/release

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"

echo "== ThreadSanitizer on the lazily dilated floor and the grids maps share (safe for concurrent readers and writers of copies)"
./tests/tsan/run.sh build/tsan

echo "== install and consume with find_package"
./tests/cmake_export/run.sh build/release

echo "== peers (OMPL, pagmo2): build, tests, and a brief run on both paper scenes"
# Optional in the library (UAVPLAN_WITH_PEERS), built here so it cannot rot: in the release
# build directory, so that only the peers' targets and the CLI compile again, and switched
# off afterwards so that the release build is the default one again. Timings are not
# asserted: a failing command fails the step.
UAVPLAN_WITH_PEERS=1 ./scripts/setup.sh
cmake --preset release -DUAVPLAN_WITH_PEERS=ON
cmake --build --preset release -j "$jobs" --target uavplan_peers_tests uavplan_cli uavplan_bench_peers
build/release/tests/peers/uavplan_peers_tests
# uavplan itself starts without the peers; `bench peers` runs its twin uavplan-peers.
cmake -DPROGRAM=build/release/apps/uavplan/uavplan -DTWIN=build/release/apps/uavplan/uavplan-peers \
  -DWORK_DIR=build/release/peers_beside -P tests/cli/peers_beside_the_program.cmake
for scene in paper-mountain paper-urban; do
  build/release/apps/uavplan/uavplan bench peers "scenarios/$scene.yaml" --budgets 0.01,0.05 \
    --local-seeds 2 --json "build/release/bench-peers-$scene.json"
done
# The random-pairs comparison too, on two pairs (bench peers --pairs; docs/performance.md).
build/release/apps/uavplan/uavplan bench peers scenarios/paper-urban.yaml --pairs 2 --pair-budget 0.01 \
  --json build/release/bench-peers-pairs.json
# ... and our options re-scored on those two pairs (the sweep tool of docs/performance.md).
build/release/bench/uavplan_pairs_sweep scenarios/paper-urban.yaml build/release/bench-peers-pairs.json --weight 1.2
build/release/bench/uavplan_bench_peers --benchmark_filter='RrtConnect_Mountain/50|BitStar_Mountain/50|OursDe|Pagmo_De$'
cmake --preset release -DUAVPLAN_WITH_PEERS=OFF >/dev/null

# Last, and bounded: about 10 s per reader (docs/robustness.md, "Fuzzing").
echo "== fuzzing every reader (libFuzzer, ASan + UBSan)"
./fuzz/run.sh "${UAVPLAN_FUZZ_SECONDS:-10}"
