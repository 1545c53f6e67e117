#!/usr/bin/env bash
# Mutation check (issue 31, docs/mutants.md): applies each of the named mutants in
# scripts/mutants/*.patch to the source, one at a time, rebuilds in a build directory of its
# own (build/mutants, configured from the release preset), runs the tests, restores the
# source, and reports each mutant killed or survived. Exits 1 if fewer than 10 are killed,
# 2 on a usage error or when the script cannot do its job (a patch does not apply, a mutant
# does not build, the unmutated tests fail).
#
# By default a mutant is first tried against the tests of its component (the regex beside
# it below, a few seconds to a minute); one that survives them is then tried against the
# whole suite, so "survived" always means the full suite let it through. --full runs the
# full suite for every mutant (slower, and it names every test that kills it).
#
#   scripts/mutants.sh                 # all mutants
#   scripts/mutants.sh --full          # the full suite for every mutant
#   scripts/mutants.sh NAME...         # only these (the minimum then applies to them all)
#   scripts/mutants.sh --list          # the mutants and their test subsets
#
# Environment: UAVPLAN_MUTANTS_BUILD_DIR (default build/mutants), UAVPLAN_MUTANTS_JOBS
# (default nproc). Not run by CI (.ci/run): it is a long run of its own.
set -euo pipefail

cd "$(dirname "$0")/.."
root=$(pwd)
patch_dir=scripts/mutants
build_dir=${UAVPLAN_MUTANTS_BUILD_DIR:-build/mutants}
jobs=${UAVPLAN_MUTANTS_JOBS:-$(nproc)}
log_dir="$build_dir/mutant-logs"
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}

# name | ctest -R regex of the tests that cover the mutated component (gtest names
# Suite.Test, or Prefix/Suite.Test/N for the parameterised ones, named with the prefix).
mutants=(
  "validator-ignores-lateral-clearance|^(ValidatorTest|TrajectoryValidator|ValidationReport|FlownDynamics)\\."
  "contingency-flies-on|^(CertifiedFlight|EventsDuringAHold|UnavoidableLeastHarm|WayBackAndEndurance|WayBackUnderADecisionBudget|RangeSpentOnce|SensingByTheNearestPart)\\."
  "sparse-astar-ignores-corner-check|^(SparseAStar|ImprovedSparseAStar|FeaturePoints|RedundantPoints|SecondaryOptimisation|PathRelaxation|PlannerFactory|PlannerCompleteness|Scenes/PaperScenes|Files/SafetyFindingPlan)\\."
  "improved-removal-skips-segment-ok|^(ImprovedSparseAStar|FeaturePoints|RedundantPoints|SecondaryOptimisation|Scenes/PaperScenes|PlannerCompleteness|Files/SafetyFindingPlan)\\."
  "de-selection-keeps-worse|^(DifferentialEvolution|DeRandom|DeLocalReplanner|DetourEncoding|DetourSearchSpace|LocalReplannerComparison)\\."
  "judge-ignores-zones|^(SafetyFindingsJudge|FlownTrackJudge)\\."
  "scenario-loader-accepts-nan|^(ScenarioLoader|DataFiles/MalformedScenario|ScenarioWithEvents|GeographicScenario)\\."
  "dem-reader-ignores-nodata|^(ElevationRaster|GeographicScenario)\\."
  "wpl-export-swaps-lat-lon|^(ExportWpl|ExportDispatcher)\\."
  "atomic-writer-writes-in-place|^(AtomicFile|TrajectoryCsv)\\."
  "lazy-floor-keeps-raised-tiles|^(LazyFusedLayer|FloorBuildExactness|FloorBuild|LazyDilatedGrid)\\."
)
min_killed=10

usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }

full=0
list=0
selected=()
for arg in "$@"; do
  case $arg in
    --full) full=1 ;;
    --list) list=1 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "mutants.sh: unknown option $arg" >&2; usage >&2; exit 2 ;;
    *) selected+=("$arg") ;;
  esac
done

if [ "$list" = 1 ]; then
  for entry in "${mutants[@]}"; do printf '%-38s %s\n' "${entry%%|*}" "${entry#*|}"; done
  exit 0
fi

# The mutants to run, in the table's order.
run=()
for entry in "${mutants[@]}"; do
  name=${entry%%|*}
  if [ "${#selected[@]}" -eq 0 ]; then run+=("$entry"); continue; fi
  for s in "${selected[@]}"; do [ "$s" = "$name" ] && run+=("$entry"); done
done
for s in "${selected[@]}"; do
  found=0
  for entry in "${mutants[@]}"; do [ "${entry%%|*}" = "$s" ] && found=1; done
  if [ "$found" = 0 ]; then echo "mutants.sh: no mutant named $s (see --list)" >&2; exit 2; fi
done
if [ "${#selected[@]}" -gt 0 ] && [ "$min_killed" -gt "${#run[@]}" ]; then min_killed=${#run[@]}; fi

command -v git > /dev/null || { echo "mutants.sh: needs git" >&2; exit 2; }
git rev-parse --is-inside-work-tree > /dev/null 2>&1 || { echo "mutants.sh: $root is not a git work tree" >&2; exit 2; }
if [ ! -d ../shared/data ]; then
  echo "mutants.sh: the shared test data directory is missing: expected $(cd .. && pwd)/shared/data" >&2
  exit 2
fi

# The files a patch changes (its "+++ b/..." lines).
patch_files() { sed -n 's|^+++ b/\([^[:space:]]*\).*|\1|p' "$1"; }

# Every patch must exist, touch tracked files without local changes (restoring them with
# git checkout would throw those changes away) and apply to this tree.
for entry in "${run[@]}"; do
  name=${entry%%|*}
  patch="$patch_dir/$name.patch"
  [ -f "$patch" ] || { echo "mutants.sh: missing $patch" >&2; exit 2; }
  mapfile -t files < <(patch_files "$patch")
  [ "${#files[@]}" -gt 0 ] || { echo "mutants.sh: $patch names no file" >&2; exit 2; }
  for f in "${files[@]}"; do
    git ls-files --error-unmatch -- "$f" > /dev/null 2>&1 || { echo "mutants.sh: $f ($name) is not tracked" >&2; exit 2; }
    if ! git diff --quiet HEAD -- "$f"; then
      echo "mutants.sh: $f has uncommitted changes; commit or stash them first (the run restores it with git checkout)" >&2
      exit 2
    fi
  done
  git apply --check "$patch" || { echo "mutants.sh: $patch does not apply to this tree" >&2; exit 2; }
done

# Whatever happens (failure, Ctrl-C), the mutated files go back to their committed text.
mutated=()
restore() {
  if [ "${#mutated[@]}" -gt 0 ]; then
    git checkout -- "${mutated[@]}"
    mutated=()
  fi
}
trap restore EXIT
trap 'restore; trap - EXIT; exit 130' INT TERM

mkdir -p "$log_dir"
start_all=$(date +%s)

build() {  # build LOG: quietly, the log kept
  cmake --build "$build_dir" -j "$jobs" > "$1" 2>&1
}

echo "== configuring $build_dir from the release preset"
cmake --preset release -B "$build_dir" > "$log_dir/configure.log" 2>&1 ||
  { cat "$log_dir/configure.log" >&2; exit 2; }

# The unmutated tree must build and pass what the mutants are judged by, or a "killed" means
# nothing: the subsets (or, with --full, the whole suite).
echo "== the unmutated tree"
build "$log_dir/baseline-build.log" || { tail -40 "$log_dir/baseline-build.log" >&2; exit 2; }
# Every subset must name tests (ctest passes a regex that matches none).
for entry in "${run[@]}"; do
  count=$(ctest --test-dir "$build_dir" -N -R "${entry#*|}" | sed -n 's/^Total Tests: \([0-9]*\)$/\1/p')
  if [ "${count:-0}" -eq 0 ]; then
    echo "mutants.sh: the tests of ${entry%%|*} (${entry#*|}) match no test" >&2
    exit 2
  fi
done
if [ "$full" = 1 ]; then
  baseline_regex=""
else
  # One group of every subset's suites (ctest's regex allows few parentheses).
  baseline_regex="^($(for entry in "${run[@]}"; do r=${entry#*|}; r=${r#^(}; printf '%s\n' "${r%)\\.}"; done |
    tr '|' '\n' | sort -u | paste -sd'|' -))\\."
fi
t0=$(date +%s)
if ! ctest --test-dir "$build_dir" -j "$jobs" --no-tests=error ${baseline_regex:+-R "$baseline_regex"} \
    > "$log_dir/baseline-tests.log" 2>&1; then
  sed -n '/tests passed/,$p' "$log_dir/baseline-tests.log" >&2
  echo "mutants.sh: the unmutated tree fails its tests ($log_dir/baseline-tests.log)" >&2
  exit 2
fi
echo "   builds and passes ($(grep -o '[0-9]*% tests passed.*' "$log_dir/baseline-tests.log" | head -1), $(( $(date +%s) - t0 )) s)"

# The names of the failed tests in a ctest log.
failed_tests() {  # the first five, and how many more
  local names n
  names=$(sed -n '/The following tests FAILED:/,$p' "$1" | sed -n 's/^[[:space:]]*[0-9]* - \([^ ]*\) .*/\1/p')
  n=$(printf '%s\n' "$names" | grep -c . || true)
  printf '%s' "$(printf '%s\n' "$names" | head -5 | paste -sd' ' -)"
  if [ "$n" -gt 5 ]; then printf ' and %d more' $((n - 5)); fi
}

killed=0
results=()
for entry in "${run[@]}"; do
  name=${entry%%|*}
  regex=${entry#*|}
  patch="$patch_dir/$name.patch"
  mapfile -t files < <(patch_files "$patch")
  t0=$(date +%s)
  echo "== $name"

  mutated=("${files[@]}")
  git apply "$patch"
  # The text changed, and exactly as the patch says (it reverses cleanly).
  if git diff --quiet -- "${files[@]}" || ! git apply -R --check "$patch" 2> /dev/null; then
    echo "mutants.sh: $patch did not change ${files[*]}" >&2
    exit 2
  fi

  if ! build "$log_dir/$name-build.log"; then
    tail -40 "$log_dir/$name-build.log" >&2
    echo "mutants.sh: mutant $name does not build ($log_dir/$name-build.log): fix its patch" >&2
    exit 2
  fi

  verdict=survived
  by=""
  stage=""
  if [ "$full" = 0 ]; then
    if ! ctest --test-dir "$build_dir" -j "$jobs" --output-on-failure -R "$regex" > "$log_dir/$name-subset.log" 2>&1; then
      verdict=killed
      stage="component tests"
      by=$(failed_tests "$log_dir/$name-subset.log")
    fi
  fi
  if [ "$verdict" = survived ]; then
    if ! ctest --test-dir "$build_dir" -j "$jobs" --output-on-failure > "$log_dir/$name-full.log" 2>&1; then
      verdict=killed
      stage="full suite"
      by=$(failed_tests "$log_dir/$name-full.log")
    fi
  fi

  restore
  if ! git diff --quiet -- "${files[@]}"; then
    echo "mutants.sh: ${files[*]} not restored" >&2
    exit 2
  fi

  secs=$(( $(date +%s) - t0 ))
  if [ "$verdict" = killed ]; then
    killed=$((killed + 1))
    line=$(printf '%-38s killed    (%s, %d s) by %s' "$name" "$stage" "$secs" "${by:-a failing ctest run}")
  else
    line=$(printf '%-38s SURVIVED  (full suite, %d s)' "$name" "$secs")
  fi
  echo "   $line"
  results+=("$line")
done

total=${#run[@]}
echo
echo "== result"
for line in "${results[@]}"; do echo "$line"; done
echo "killed $killed of $total (minimum $min_killed), $(( $(date +%s) - start_all )) s; logs in $log_dir"
echo "(the mutants' build directory $build_dir holds the last mutant's objects; the next run rebuilds it)"
[ "$killed" -ge "$min_killed" ] || exit 1
