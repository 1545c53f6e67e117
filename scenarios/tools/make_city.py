#!/usr/bin/env python3
"""Writes a synthetic city of N polygon buildings, for measuring the loader's memory and time.

    python3 scenarios/tools/make_city.py N [--seed S] [--side-m M] [--resolution-m R] [--vertices K] > city.yaml

The map is a square of side M metres (default 15,000) on flat ground at the datum, with a
grid of R metre cells (default 15: about 10^6 nodes). It is cut into a square lattice of
lots, ceil(sqrt(N)) a side; every lot but the few round the start and the goal holds one
building until N are placed. A building is a star-shaped ring of 4 to 8 (or K) vertices round the
lot's centre (angles increasing, one per equal sector, so the ring is simple), at most 35 %
of the lot's side from it, rounded to 0.1 m, named b<lot column>-<lot row>, its roof 6 to
80 m above the datum. The start and the goal fly at 150 m, above every roof with the default
40 m clearance, so a plan exists. With --zones the rings are written as no-fly zones
(map.no_fly_zones, at most 10,000; floor 0, ceiling the roof) instead.

Deterministic: the same N, seed and sizes give the same file, byte for byte. The test
tests/io/large_scenario_test.cpp writes the same kind of city (its own code and random numbers) at run time;
docs/performance.md ("Memory per building and per zone") measures files made by this one.
"""
import argparse
import math
import random
import sys


def lots(n, side_m):
    per_side = max(1, math.ceil(math.sqrt(n)))
    return per_side, side_m / per_side


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int, help="number of buildings")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--side-m", type=float, default=15000.0)
    ap.add_argument("--resolution-m", type=float, default=15.0)
    ap.add_argument("--vertices", type=int, default=0, help="every footprint this many vertices (default 4 to 8)")
    ap.add_argument("--zones", action="store_true",
                    help="write the rings as no-fly zones (floor 0, ceiling the roof) instead of buildings")
    args = ap.parse_args()
    n, side = args.n, args.side_m
    per_side, lot = lots(n + 8, side)  # a few spare lots for the open squares
    start = (0.05 * side, 0.05 * side)
    goal = (0.95 * side, 0.95 * side)
    rng = random.Random(args.seed)
    out = sys.stdout
    out.write(f"""# A synthetic city of {n} polygon {"no-fly zones" if args.zones else "buildings"}, for memory and time measurements:
# scenarios/tools/make_city.py {' '.join(sys.argv[1:])}
format_version: 1
name: city-{n}
seed: {args.seed}
map:
  bounds: {{x_min_m: 0, x_max_m: {side:g}, y_min_m: 0, y_max_m: {side:g}}}
  resolution_m: {args.resolution_m:g}
  {"no_fly_zones" if args.zones else "buildings"}:
""")
    placed = 0
    for j in range(per_side):
        if placed == n:
            break
        for i in range(per_side):
            if placed == n:
                break
            cx, cy = (i + 0.5) * lot, (j + 0.5) * lot
            if min(math.dist((cx, cy), start), math.dist((cx, cy), goal)) < 2.0 * lot + 100.0:
                continue  # open squares for take-off and landing
            k = rng.randint(4, 8) if args.vertices == 0 else args.vertices
            height = rng.randint(60, 800) / 10.0
            ring = []
            for v in range(k):
                a = (v + 0.1 + 0.8 * rng.random()) * 2.0 * math.pi / k
                r = (0.6 + 0.4 * rng.random()) * 0.35 * lot
                ring.append(f"[{cx + r * math.cos(a):.1f}, {cy + r * math.sin(a):.1f}]")
            if args.zones:
                out.write(f"    - {{name: z{i}-{j}, ceiling_m: {height:g}, polygon: [{', '.join(ring)}]}}\n")
            else:
                out.write(f"    - {{name: b{i}-{j}, height_m: {height:g}, footprint: [{', '.join(ring)}]}}\n")
            placed += 1
    if placed < n:
        sys.exit(f"only {placed} lots free for {n} buildings")
    out.write(f"""vehicle:
  ceiling: {{reference: above_datum, value_m: 300}}
start: {{x_m: {start[0]:g}, y_m: {start[1]:g}, z_m: 150}}
goal: {{x_m: {goal[0]:g}, y_m: {goal[1]:g}, z_m: 150}}
""")


if __name__ == "__main__":
    main()
