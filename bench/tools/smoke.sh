#!/usr/bin/env bash
# Runs every benchmark binary of a build once, briefly, so that the benchmarks cannot rot:
# a benchmark that crashes, throws or reports an error (SkipWithError: a plan not found, a
# mission that failed) fails this script. No timing is asserted. The largest cases are
# filtered to their smallest argument, the DE latency benchmarks keep their 100
# repetitions but the 1000-generation one is left out (the 100 km real-terrain case runs as it is: about
# 15 s and 1.4 GB). Usage: bench/tools/smoke.sh [BUILD_DIR] (default build/release).
set -euo pipefail
cd "$(dirname "$0")/../.."
bench=${1:-build/release}/bench
declare -A filter=(
  [uavplan_bench_scaling]='side_km:50/cell_m:200'
  [uavplan_bench_voxel]='Simple|GridAStarPaperMountain/500/100'
  [uavplan_bench_de]='-1000Generations'
)
status=0
for exe in "$bench"/uavplan_bench_*; do
  name=$(basename "$exe")
  [ "$name" = uavplan_bench_peers ] && continue  # built and run by the peers step
  args=(--benchmark_min_time=0.000001)
  [ -n "${filter[$name]:-}" ] && args+=("--benchmark_filter=${filter[$name]}")
  start=$(date +%s)
  if ! out=$("$exe" "${args[@]}" 2>&1); then
    echo "$out"
    echo "bench/tools/smoke.sh: $name failed" >&2
    status=1
    continue
  fi
  # Google Benchmark prints "ERROR OCCURRED" for a benchmark that called SkipWithError.
  if grep -q "ERROR OCCURRED" <<<"$out"; then
    echo "$out"
    echo "bench/tools/smoke.sh: $name reported an error" >&2
    status=1
    continue
  fi
  echo "$name: ok ($(grep -c '^BM_' <<<"$out") rows, $(( $(date +%s) - start )) s)"
done
exit $status
