#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer, ASan + UBSan) and runs every reader's fuzz
# target for the given seconds (default 60). The committed corpus (fuzz/corpus/<target>)
# and the seeds are copied into a scratch corpus under build/fuzz/corpus/<target>
# (FUZZ_CORPUS changes the directory), which keeps what earlier runs found; libFuzzer runs
# every file of it once before it mutates. Exits non-zero when any target reports a
# finding (a crash, a sanitizer report, an uncaught exception, a timeout, running out of
# memory or an oracle violation, "ORACLE VIOLATED") and prints the file that reproduces it:
#   build/fuzz/fuzz/fuzz_<target> build/fuzz/findings/<target>-crash-...
# FUZZ_CLEAR_SEEDS_ONLY=1 leaves out the seeds from ../shared/data whose licence is unclear
# (scripts/fuzz-nightly.sh, which merges the corpus back into fuzz/corpus/).
# FUZZ_TARGETS="wpl qgc_plan" runs only those; FUZZ_TIMEOUT (default 10) is the seconds one
# input may take; FUZZ_JOBS (default: the number of cores) how many targets run at once. docs/robustness.md, "Fuzzing".
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
targets=(${FUZZ_TARGETS:-scenario_loader trajectory_csv qgc_plan wpl moving_ai_3d moving_ai_2d airspace})
shared=../shared/data

if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
fi
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

bin=build/fuzz/fuzz
corpus=${FUZZ_CORPUS:-build/fuzz/corpus}
clear_only=${FUZZ_CLEAR_SEEDS_ONLY:-0}
findings=build/fuzz/findings
logs=build/fuzz/logs
mkdir -p "$findings" "$logs"

# seed TARGET FILE...: copies the files that exist (the shared data may be absent).
seed() {
  local dir=$corpus/$1
  shift
  mkdir -p "$dir"
  for f in "$@"; do
    if [ -f "$f" ]; then cp "$f" "$dir/seed-$(basename "$f")"; fi
  done
}
# The scenario loader builds the map of every scenario it accepts: coarse copies of the
# project's scenarios (fuzz/seeds/scenario_loader, up to 1,581 nodes) rather than the
# scenarios themselves (150,801 nodes, 1-2 s per input under ASan), and real-gabon.yaml,
# whose raster is refused before any map is built.
# The committed corpora (fuzz/corpus/README.md): minimised by libFuzzer's -merge=1.
for t in "${targets[@]}"; do
  mkdir -p "$corpus/$t"
  if [ -d "fuzz/corpus/$t" ]; then cp fuzz/corpus/"$t"/* "$corpus/$t"/ 2>/dev/null || true; fi
done
seed scenario_loader fuzz/seeds/scenario_loader/*.yaml tests/io/data/*.yaml scenarios/real-gabon.yaml
seed trajectory_csv tests/*/data/*.csv
seed qgc_plan "$shared"/missions/*.plan
seed wpl "$shared"/missions/mavsdk_*.txt
# Unclear licences (../shared/data/SOURCES.md): the QGroundControl waypoint file and KML,
# the Moving AI 3D copy in a repository without a licence, the Finnish zones.
if [ "$clear_only" != 1 ]; then
seed wpl "$shared"/missions/qgc_*.txt
if [ -f "$shared/voxel3d/Simple.3dmap" ]; then
  # Not Simple.3dmap itself: every input allocates its whole grid (105 x 132 x 105 there,
  # 1.46 M voxels); its obstacles below 64 in a 64^3 grid instead.
  mkdir -p "$corpus/moving_ai_3d"
  awk 'NR == 1 {print "voxel 64 64 64"; next} $1 < 64 && $2 < 64 && $3 < 64' "$shared/voxel3d/Simple.3dmap" \
    >"$corpus/moving_ai_3d/seed-Simple-low.3dmap"
fi
if [ -f "$shared/voxel3d/Simple.3dmap.3dscen" ]; then
  head -n 40 "$shared/voxel3d/Simple.3dmap.3dscen" >"$corpus/moving_ai_3d/seed-Simple-head.3dscen"
fi
seed airspace "$shared"/nofly/*.kml
# The first 3 zones of each Finnish file (51 and 28 zones, 59 KB and 19 KB): every zone has
# the same form, and the reader's time grows with the input's length.
for f in "$shared"/nofly/*.geojson; do
  if [ -f "$f" ] && command -v python3 >/dev/null; then
    python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); d["features"] = d["features"][:3]; sys.stdout.buffer.write(json.dumps(d, ensure_ascii=False, indent=1).encode())' \
      "$f" >"$corpus/airspace/seed-$(basename "$f" .geojson)-head.geojson"
  fi
done
fi
seed moving_ai_3d fuzz/seeds/moving_ai_3d/*
seed moving_ai_2d "$shared"/grid2d/arena.map "$shared"/grid2d/arena.map.scen
seed airspace fuzz/seeds/airspace/* scenarios/data/*.geojson

dict_of() {
  case $1 in
    scenario_loader) echo fuzz/dict/yaml.dict ;;
    qgc_plan) echo fuzz/dict/json.dict ;;
    airspace) echo "$logs/airspace.dict" ;;
  esac
}
# Inputs longer than this are cut (also the corpus files, when read): the targets whose
# time per input follows its length. Their seeds are all shorter.
max_len_of() {
  case $1 in
    scenario_loader | airspace) echo 4096 ;;
  esac
}
# The airspace target reads GeoJSON and KML: both dictionaries in one file.
cat fuzz/dict/json.dict fuzz/dict/kml.dict >"$logs/airspace.dict"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# run_target TARGET: one bounded libFuzzer run; its line of the table goes to $logs/TARGET.row
# and "FINDING" marks a failure there.
run_target() {
  local t=$1 dict max_len start result execs
  dict=$(dict_of "$t")
  local args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout="${FUZZ_TIMEOUT:-10}" -print_final_stats=1
              -artifact_prefix="$findings/$t-")
  if [ -n "$dict" ]; then args+=(-dict="$dict"); fi
  max_len=$(max_len_of "$t")
  if [ -n "$max_len" ]; then args+=(-max_len="$max_len"); fi
  start=$SECONDS
  if "$bin/fuzz_$t" "${args[@]}" "$corpus/$t" >"$logs/$t.log" 2>&1; then
    result=ok
  else
    result=FINDING
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$logs/$t.log" | tail -n 1)
  printf '%-16s %12s %8s %s\n' "$t" "${execs:-?}" "$((SECONDS - start))" "$result" >"$logs/$t.row"
}

# FUZZ_JOBS targets at a time (default: one per core); each target is one process.
jobs=${FUZZ_JOBS:-$(nproc)}
running=0
for t in "${targets[@]}"; do
  rm -f "$logs/$t.row"
  run_target "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
failed=()
printf '%-16s %12s %8s %s\n' target executions seconds result
for t in "${targets[@]}"; do
  if [ -f "$logs/$t.row" ]; then cat "$logs/$t.row"; else printf '%-16s %12s %8s %s\n' "$t" "?" "?" "FINDING"; fi
  if ! grep -q ' ok$' "$logs/$t.row" 2>/dev/null; then failed+=("$t"); fi
done

if ((${#failed[@]} > 0)); then
  for t in "${failed[@]}"; do
    echo "== finding in fuzz_$t (log: $logs/$t.log)" >&2
    grep -E '^(==[0-9]+==ERROR|==uavplan-fuzz==|SUMMARY|.*runtime error|.*uncaught exception|.*terminate called)' "$logs/$t.log" | head -n 5 >&2 || true
    sed -n 's/^.*Test unit written to \(.*\)$/reproduce: '"${bin//\//\\/}"'\/fuzz_'"$t"' \1/p' "$logs/$t.log" >&2
  done
  exit 1
fi
