#!/usr/bin/env python3
"""Turns the JSON of uavplan_bench_scaling into the Markdown table and the SVG plot of
docs/performance.md ("Scaling"): CPU time (map build, one plan) and peak resident memory
against the grid's nodes, each case marked by its square and cell.

    build/release/bench/uavplan_bench_scaling --benchmark_format=json > scaling.json
    /usr/bin/python3 bench/tools/scaling_table.py scaling.json docs/figures/scaling.svg
"""
import json
import math
import os
import sys


def tiles_read(how, share):
    """A map built whole has every tile built, none read: '-'."""
    return "-" if how == "whole" else f"{100 * share:.0f} %"


def field(name, key):
    return int(name.split(key + ":")[1].split("/")[0])


def cases(path):
    with open(path) as f:
        data = json.load(f)
    for b in data["benchmarks"]:
        name = b["name"]
        build = field(name, "build") if "build:" in name else 1
        yield field(name, "side_km"), field(name, "cell_m"), build, b


def nodes_of(side, cell, b):
    # Errored cases drop their counters: HeightGrid::node_count's arithmetic.
    return b.get("nodes") or (math.floor(side * 1000 / cell) + 2) ** 2


def table(rows):
    out = ["| square | cell | grid nodes | built | map build (CPU) | plan (CPU) | expanded | peak RSS | "
           "ground tiles read | floor tiles read | path |",
           "|---:|---:|---:|:--|---:|---:|---:|---:|---:|---:|---:|"]
    for side, cell, build, b in rows:
        nodes = nodes_of(side, cell, b)
        how = "where read" if build and nodes > 2 ** 20 else "whole"  # floor_build.hpp's whole_floor_max_nodes
        if b.get("error_occurred"):
            out.append(f"| {side} km | {cell} m | {nodes / 1e6:.1f} M | {how} | refused: {b['error_message']} "
                       "| | | | | | |")
            continue
        out.append(f"| {side} km | {cell} m | {nodes / 1e6:.2f} M | {how} | {b['map_build_s']:.2f} s | "
                   f"{b['cpu_time'] / 1e3:.2f} s | {b['expanded']:.0f} | {b['peak_rss_MB']:.0f} MB | "
                   f"{tiles_read(how, b['ground_tiles_read'])} | {tiles_read(how, b['floor_tiles_read'])} | "
                   f"{b['length_km']:.1f} km |")
    return "\n".join(out)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "uavplan-scaling"  # the same file for the same numbers
    import matplotlib.pyplot as plt

    ok = [(s, c, w, b) for s, c, w, b in rows if not b.get("error_occurred")]
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.4))
    cells = sorted({c for _, c, _, _ in ok}, reverse=True)
    colours = dict(zip(cells, plt.cm.viridis([i / max(1, len(cells) - 1) for i in range(len(cells))])))
    for side, cell, build, b in ok:
        n = nodes_of(side, cell, b)
        marker = "o" if build else "s"
        face = colours[cell] if build else "none"
        ax_t.scatter(n, b["cpu_time"] / 1e3, marker=marker, color=colours[cell], facecolors=face, zorder=3)
        ax_t.scatter(n, b["map_build_s"], marker="v", color=colours[cell], facecolors="none", zorder=3)
        ax_m.scatter(n, b["peak_rss_MB"], marker=marker, color=colours[cell], facecolors=face, zorder=3)
        for ax, y in ((ax_t, b["cpu_time"] / 1e3), (ax_m, b["peak_rss_MB"])):
            ax.annotate(f"{side} km" + ("" if build else " whole"), (n, y), textcoords="offset points",
                        xytext=(5, 4), fontsize=7)
    for ax in (ax_t, ax_m):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("grid nodes per layer")
        ax.grid(True, which="major", color="#ddd")
    ax_t.set_ylabel("CPU time, s")
    ax_t.set_title("one plan (filled), map build (open triangles)", fontsize=10)
    ax_m.set_ylabel("peak resident memory, MB")
    ax_m.set_title("peak RSS of the case (squares: built whole)", fontsize=10)
    handles = [plt.Line2D([], [], marker="o", linestyle="", color=colours[c], label=f"{c} m cells") for c in cells]
    ax_m.legend(handles=handles, fontsize=8, loc="upper left")
    fig.suptitle("Improved sparse A* on the paper mountain stretched to 50-500 km squares", fontsize=11)
    fig.tight_layout()
    fig.savefig(path + ".tmp.svg", format="svg", metadata={"Date": None})
    os.replace(path + ".tmp.svg", path)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = list(cases(sys.argv[1]))
    print(table(rows))
    plot(rows, sys.argv[2])


if __name__ == "__main__":
    main()
