#!/usr/bin/env bash
# Nightly fuzzing (docs/robustness.md, "Fuzzing"): every fuzz target for FUZZ seconds
# (default 600, 10 minutes each; FUZZ_JOBS at a time, default the number of cores), from
# the committed corpus (fuzz/corpus/<target>) and the seeds whose licence is clear, in a
# fresh scratch corpus (build/fuzz/nightly-corpus). Then each target's committed corpus
# is replaced by libFuzzer's -merge=1 of it and the scratch corpus into a fresh directory
# (a file is kept only when it adds an edge, shortest first), then by a greedy set cover of
# that (fuzz/set_cover.py, when python3 is there): commit fuzz/corpus/ when it changed. Exits non-zero on any finding (crash, sanitizer report, timeout, out of
# memory, oracle violation); the corpus is merged back all the same, and the reproducing
# files stay in build/fuzz/findings/.
#   scripts/fuzz-nightly.sh              # 7 targets x 10 min
#   FUZZ=60 FUZZ_TARGETS="wpl" scripts/fuzz-nightly.sh
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ:-600}
targets=(${FUZZ_TARGETS:-scenario_loader trajectory_csv qgc_plan wpl moving_ai_3d moving_ai_2d airspace})
scratch=build/fuzz/nightly-corpus
# Fresh each night: an earlier run.sh corpus may hold files grown from seeds of unclear
# licence, which must not reach fuzz/corpus/.
rm -rf "$scratch"
status=0
FUZZ_CORPUS=$scratch FUZZ_CLEAR_SEEDS_ONLY=1 FUZZ_TARGETS="${targets[*]}" fuzz/run.sh "$seconds" || status=$?

bin=build/fuzz/fuzz
for t in "${targets[@]}"; do
  merged=build/fuzz/nightly-merged/$t
  rm -rf "$merged"
  mkdir -p "$merged" fuzz/corpus/"$t"
  max_len=()
  case $t in scenario_loader | airspace) max_len=(-max_len=4096) ;; esac
  # Edges only (-use_counters=0): hit counts would keep a file per loop count.
  if "$bin/fuzz_$t" -merge=1 -use_counters=0 "${max_len[@]}" -rss_limit_mb=2048 -timeout="${FUZZ_TIMEOUT:-10}" \
    "$merged" fuzz/corpus/"$t" "$scratch/$t" >"build/fuzz/logs/$t.merge.log" 2>&1; then
    if command -v python3 >/dev/null; then
      # Then a greedy set cover (fuzz/set_cover.py) over every file's own features.
      control=build/fuzz/nightly-control/$t
      rm -rf "$control"
      mkdir -p "$control"
      for f in "$merged"/*; do
        one=$(mktemp -d) none=$(mktemp -d)
        cp "$f" "$one"/
        "$bin/fuzz_$t" -merge=1 -use_counters=0 "${max_len[@]}" -rss_limit_mb=2048 -timeout="${FUZZ_TIMEOUT:-10}" \
          -merge_control_file="$control/$(basename "$f")" "$none" "$one" >/dev/null 2>&1 || true
        rm -rf "$one" "$none"
      done
      keep=$(python3 fuzz/set_cover.py "$control" "$merged")
      for f in "$merged"/*; do
        if ! grep -qxF "$(basename "$f")" <<<"$keep"; then rm -f "$f"; fi
      done
    fi
    rm -rf fuzz/corpus/"$t"
    mv "$merged" fuzz/corpus/"$t"
    echo "fuzz/corpus/$t: $(find fuzz/corpus/"$t" -type f | wc -l) files, $(du -sk fuzz/corpus/"$t" | cut -f1) KiB"
  else
    echo "== merge of $t failed (build/fuzz/logs/$t.merge.log); fuzz/corpus/$t left as it was" >&2
    status=1
  fi
done
exit "$status"
