#!/usr/bin/env python3
"""What a cascade of two DE settings would have given over the problems of
`uavplan_de_events --per-problem` (docs/local-replanning.md, "A cascade of the two").

The cascade: row FIRST (a chord frame alone) and, where it finds no feasible detour,
row THEN (the default: its chord frame, then the lattice rescue). Under de_events' 60 s
budget, which no row reaches, that is exactly FIRST's outcome where FIRST is feasible and
THEN's elsewhere, so it needs no run of its own.

    bench/tools/de_events_cascade.py FILE... [--first ROW] [--then ROW]

Prints, per file, for THEN, FIRST and the cascade: feasible detours, wins against the
local sparse A* (feasible, and A* infeasible or dearer by more than WIN_TOLERANCE of its
J; de_events' own rule), and the cascade against THEN problem by problem where both are
feasible.
"""
import argparse
import re
import statistics
import sys

WIN_TOLERANCE = 1e-9  # cost_rounding_fraction, include/uavplan/cost/cost_comparison.hpp
ROW = re.compile(r"  ([\w.-]+): (feasible|infeasible) J (\S+),")


def problems(path):
    """Each problem's rows: name -> (feasible, J)."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("problem "):
                out.append({})
            elif out and (m := ROW.match(line)):
                out[-1][m.group(1)] = (m.group(2) == "feasible", float(m.group(3)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("--first", default="cr9-spread1e-4-archive-chord")
    ap.add_argument("--then", default="default")
    a = ap.parse_args()
    for path in a.files:
        ps = problems(path)
        if not ps:
            sys.exit(f"{path}: no problems (was it run with --per-problem?)")
        missing = {a.first, a.then, "sparse-astar"} - set(ps[0])
        if missing:
            sys.exit(f"{path}: no row {', '.join(sorted(missing))} (--variants must include it)")
        solvable = sum(any(ok for ok, _ in p.values()) for p in ps)
        print(f"{path}: {len(ps)} problems, {solvable} solvable")

        def outcome(p, row):
            if row != "cascade":
                return p[row]
            return p[a.first] if p[a.first][0] else p[a.then]

        for row in (a.then, a.first, "cascade"):
            feasible = sum(outcome(p, row)[0] for p in ps)
            wins = 0
            for p in ps:
                ok, j = outcome(p, row)
                star_ok, star_j = p["sparse-astar"]
                wins += ok and (not star_ok or j < star_j * (1.0 - WIN_TOLERANCE))
            print(f"  {row:32s} feasible {feasible:4d}  beats A* {wins:4d}")
        ratios = [outcome(p, "cascade")[1] / p[a.then][1] for p in ps if outcome(p, "cascade")[0] and p[a.then][0]]
        if ratios:
            cheaper = sum(r < 1.0 for r in ratios)
            dearer = sum(r > 1.0 for r in ratios)
            print(f"  cascade / {a.then}, both feasible ({len(ratios)}): cheaper {cheaper}, dearer {dearer}, "
                  f"the same {len(ratios) - cheaper - dearer}; J ratio mean {statistics.mean(ratios):.4f}, "
                  f"median {statistics.median(ratios):.4f}, worst {max(ratios):.4f}")


if __name__ == "__main__":
    main()
