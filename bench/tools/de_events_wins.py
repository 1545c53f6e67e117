#!/usr/bin/env python3
"""Wins of each row against the local sparse A* over the solvable problems of
`uavplan_de_events --per-problem` (docs/local-replanning.md, "Issue 34's bars").

A problem is solvable when some row of the file (the local sparse A*, seeding-only or a
variant) has a feasible detour; files of one scene and seed run with different
--variants are read together (the same problems, in the same order). A win: feasible,
and A* infeasible or dearer by more than WIN_TOLERANCE of its J (de_events' own rule).
A row that does not win is a tie (J equal within the tolerance), dearer or infeasible.

    bench/tools/de_events_wins.py FILE... [--rows a,b,...]

With --rows, the problems solvable are counted over those rows (and the two references)
only, as in a run of `--variants a,b,...`.

Prints one line per row: wins / solvable (%), ties / dearer / infeasible, CPU ms p50 / p99
(nearest rank, over every problem).
"""
import argparse
import math
import re
import sys

WIN_TOLERANCE = 1e-9  # cost_rounding_fraction, include/uavplan/cost/cost_comparison.hpp
ROW = re.compile(r"  ([\w.-]+): (feasible|infeasible) J (\S+), \d+ points, (\S+) ms")


def problems(path):
    """Each problem's rows: name -> (feasible, J, CPU ms)."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("problem "):
                out.append({})
            elif out and (m := ROW.match(line)):
                out[-1][m.group(1)] = (m.group(2) == "feasible", float(m.group(3)), float(m.group(4)))
    return out


def merged(paths):
    """The problems of several files of the same scene and seed, their rows together."""
    files = [problems(p) for p in paths]
    n = min(len(f) for f in files)
    if any(len(f) != n for f in files):
        print(f"de_events_wins: the files have {[len(f) for f in files]} problems; reading the first {n}",
              file=sys.stderr)
    out = []
    for k in range(n):
        rows = {}
        for f in files:
            rows.update(f[k])
        out.append(rows)
    return out


def quantile(values, q):
    s = sorted(values)
    return s[max(0, math.ceil(q * len(s)) - 1)] if s else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("--rows", help="rows to report and count as the run's (default: every row but the two references)")
    a = ap.parse_args()
    ps = merged(a.files)
    names = a.rows.split(",") if a.rows else [n for n in ps[0] if n not in ("sparse-astar", "seeding-only")]
    # Solvable as in a run of these rows alone: the other rows of the files are left out.
    counted = set(names) | {"sparse-astar", "seeding-only"}
    solvable = [p for p in ps if any(r[0] for n, r in p.items() if n in counted)]
    print(f"{len(ps)} problems, {len(solvable)} solvable")
    for name in names:
        wins = ties = dearer = infeasible = 0
        for p in solvable:
            ok, j, _ = p[name]
            a_ok, a_j, _ = p["sparse-astar"]
            if ok and (not a_ok or j < a_j - WIN_TOLERANCE * abs(a_j)):
                wins += 1
            elif not ok:
                infeasible += 1
            elif abs(j - a_j) <= WIN_TOLERANCE * abs(a_j):
                ties += 1
            else:
                dearer += 1
        ms = [p[name][2] for p in ps]
        print(f"{name}: {wins} / {len(solvable)} ({100.0 * wins / len(solvable):.1f} %), "
              f"not: {ties} ties / {dearer} dearer / {infeasible} infeasible, "
              f"CPU ms p50 {quantile(ms, 0.5):.1f} p99 {quantile(ms, 0.99):.1f}")


if __name__ == "__main__":
    main()
