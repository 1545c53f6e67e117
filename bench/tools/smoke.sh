#!/usr/bin/env bash
# Runs every benchmark binary of a build once, briefly, so that the benchmarks cannot rot:
# a benchmark that crashes, throws or reports an error (SkipWithError: a plan not found, a
# mission that failed) fails this script. No timing is asserted. The largest cases are
# filtered to their smallest argument, the refined planner's parameter sweep is left out, the DE latency benchmarks run 3 repetitions instead
# of 100 (UAVPLAN_BENCH_REPETITIONS) and the 1000-generation one is left out (the 100 km
# real-terrain case runs as it is: about 12 s and 1.4 GB). Usage: bench/tools/smoke.sh [BUILD_DIR] (default build/release).
set -euo pipefail
cd "$(dirname "$0")/../.."
bench=${1:-build/release}/bench
declare -A filter=(
  [uavplan_bench_scaling]='side_km:50/cell_m:200'
  [uavplan_bench_voxel]='Simple|GridAStarPaperMountain/500/100'
  [uavplan_bench_de]='-1000Generations'
  [uavplan_bench_planners]='-Sweep'
)
export UAVPLAN_BENCH_REPETITIONS=3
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
# The DE ablation tool over random pop-up events, on three events.
if [ -x "$bench/uavplan_de_events" ]; then
  if "$bench/uavplan_de_events" --events 3 --variants shade-both >/dev/null; then
    echo "uavplan_de_events: ok (3 events)"
  else
    echo "bench/tools/smoke.sh: uavplan_de_events failed" >&2
    status=1
  fi
fi
exit $status
