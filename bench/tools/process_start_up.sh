#!/usr/bin/env bash
# CPU time (user + system, /usr/bin/time) of whole uavplan processes on the paper
# mountain, median of REPS runs, for one or more builds of the program measured in turns,
# so that a baseline and a change share the machine's load (docs/performance.md,
# "Process start-up").
#   bench/tools/process_start_up.sh [-n REPS] UAVPLAN [UAVPLAN...]
set -euo pipefail
reps=11
if [[ ${1:-} == -n ]]; then reps=$2; shift 2; fi
(($# > 0)) || { echo "usage: $0 [-n REPS] UAVPLAN [UAVPLAN...]" >&2; exit 2; }
here=$(cd "$(dirname "$0")/../.." && pwd)
scene=$here/scenarios/paper-mountain.yaml
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
commands=("--version" "validate $scene" "plan $scene --out $scratch/plan" "run $scene --out $scratch/run")
declare -A samples
for ((k = 0; k < reps; ++k)); do
  for b in "$@"; do
    for c in "${commands[@]}"; do
      # shellcheck disable=SC2086
      if ! /usr/bin/time -o "$scratch/time" -f '%U %S' "$b" $c >/dev/null 2>&1; then
        echo "$b $c failed: $(cat "$scratch/time")" >&2
        exit 1
      fi
      t=$(tail -1 "$scratch/time")
      samples["$b|$c"]+="$(awk '{printf "%.2f", $1 + $2}' <<<"$t") "
    done
  done
done
printf '%-10s' command
for b in "$@"; do printf ' | %s' "$b"; done
echo
for c in "${commands[@]}"; do
  printf '%-10s' "${c%% *}"
  for b in "$@"; do
    median=$(tr ' ' '\n' <<<"${samples["$b|$c"]}" | grep . | sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}')
    min=$(tr ' ' '\n' <<<"${samples["$b|$c"]}" | grep . | sort -n | head -1)
    printf ' | %s s (min %s)' "$median" "$min"
  done
  echo
done
