#!/usr/bin/env python3
"""Turns the JSON of uavplan_bench_scaling into the Markdown table and the SVG plot of
docs/performance.md (standard library only).

    build/release/bench/uavplan_bench_scaling --benchmark_format=json > scaling.json
    bench/tools/scaling_table.py scaling.json docs/figures/scaling.svg
"""
import json
import math
import sys


def cases(path):
    with open(path) as f:
        data = json.load(f)
    for b in data["benchmarks"]:
        name = b["name"]
        side = int(name.split("side_km:")[1].split("/")[0])
        cell = int(name.split("cell_m:")[1].split("/")[0])
        yield side, cell, b


def table(rows):
    out = ["| square | cell | grid nodes | map build (CPU) | map heap | plan (CPU) | expanded | expanded / s | path |",
           "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for side, cell, b in rows:
        nodes = b.get("nodes") or (math.floor(side * 1000 / cell) + 2) ** 2  # errored cases drop counters
        if b.get("error_occurred"):
            out.append(f"| {side} km | {cell} m | {nodes / 1e6:.1f} M | refused: {b['error_message']} | | | | | |")
            continue
        out.append(f"| {side} km | {cell} m | {nodes / 1e6:.2f} M | {b['map_build_s']:.2f} s | {b['map_MB']:.0f} MB | "
                   f"{b['cpu_time']:.0f} ms | {b['expanded']:.0f} | {b['expanded_per_s'] / 1e3:.0f} k | "
                   f"{b['length_km']:.1f} km |")
    return "\n".join(out)


def svg(rows, path):
    ok = [(side, cell, b) for side, cell, b in rows if not b.get("error_occurred")]
    w, h, m = 640, 400, 60
    xs = [math.log10(b["nodes"]) for _, _, b in ok]
    ys = [math.log10(max(v, 1e-3)) for _, _, b in ok for v in (b["cpu_time"], b["map_build_s"] * 1e3)]
    x0, x1 = math.floor(min(xs)), math.ceil(max(xs))
    y0, y1 = math.floor(min(ys)), math.ceil(max(ys))
    px = lambda v: m + (math.log10(v) - x0) / (x1 - x0) * (w - 2 * m)
    py = lambda v: h - m - (math.log10(max(v, 1e-3)) - y0) / (y1 - y0) * (h - 2 * m)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<text x="{w / 2}" y="20" text-anchor="middle" font-size="14">Improved sparse A*: CPU time against grid size</text>']
    for e in range(x0, x1 + 1):
        x = px(10 ** e)
        parts.append(f'<line x1="{x}" y1="{m}" x2="{x}" y2="{h - m}" stroke="#ddd"/>')
        parts.append(f'<text x="{x}" y="{h - m + 16}" text-anchor="middle">1e{e}</text>')
    for e in range(y0, y1 + 1):
        y = py(10 ** e)
        parts.append(f'<line x1="{m}" y1="{y}" x2="{w - m}" y2="{y}" stroke="#ddd"/>')
        parts.append(f'<text x="{m - 6}" y="{y + 4}" text-anchor="end">{10 ** e:g} ms</text>')
    parts.append(f'<text x="{w / 2}" y="{h - 15}" text-anchor="middle">grid nodes per layer</text>')
    for key, colour, label, scale in (("cpu_time", "#c03030", "one plan", 1.0), ("map_build_s", "#3060c0", "map build", 1e3)):
        for side, cell, b in ok:
            x, y = px(b["nodes"]), py(b[key] * scale)
            parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="4" fill="{colour}"/>')
            if key == "cpu_time":
                parts.append(f'<text x="{x + 6:.1f}" y="{y - 6:.1f}" font-size="10">{side} km / {cell} m</text>')
        ly = 40 if key == "cpu_time" else 58
        parts.append(f'<circle cx="{m + 10}" cy="{ly}" r="4" fill="{colour}"/><text x="{m + 20}" y="{ly + 4}">{label}</text>')
    parts.append("</svg>")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(parts) + "\n")
    import os
    os.replace(path + ".tmp", path)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = list(cases(sys.argv[1]))
    print(table(rows))
    svg(rows, sys.argv[2])


if __name__ == "__main__":
    main()
