#!/usr/bin/env python3
"""Issue 32 item 1: split io/ by what it is for, and break the map <-> path header cycle.

Re-runnable: moves (git mv) whatever is still at its old place and rewrites every
reference to an old place (includes, paths in CMake, docs, patches) in the tracked text
files, so that it can run again over files added on main since the last run. Files
already moved and references already rewritten are left as they are.

  python3 scripts/dev/split_io.py [--dry-run]
"""
import argparse
import pathlib
import re
import subprocess
import sys

# Component of each file that leaves io/, by stem: formats (file formats in and out), geo
# (geodesy and GIS, GDAL), scenario_io (the scenario loader), reports (report JSON),
# core (the atomic writer and the UTF-8 check every reader shares).
COMPONENT = {
    # file formats
    "trajectory_csv": "formats", "qgc_plan_reader": "formats", "qgc_plan_export": "formats",
    "wpl_reader": "formats", "wpl_export": "formats", "kml_export": "formats",
    "geojson_export": "formats", "geodetic_csv_export": "formats", "moving_ai": "formats",
    "mission_export": "formats", "mission": "formats",
    # geodesy and GIS
    "local_geodetic_frame": "geo", "gdal_library": "geo", "elevation_raster": "geo",
    "airspace_file": "geo", "geotiff_map_export": "geo",
    # the scenario loader
    "scenario_loader": "scenario_io", "scenario_overrides": "scenario_io",
    "scenario_with_events": "scenario_io", "builtin_scenarios": "scenario_io",
    # reports
    "report_json": "reports", "simulation_json": "reports",
    # small shared pieces
    "atomic_file": "core", "utf8_validation": "core",
}
# Renamed on the way: io/mission.hpp holds ExportedMission (the facade has its own mission.hpp).
RENAME = {"mission": "exported_mission"}
# Private headers that become public ones (included by more than one component).
TO_PUBLIC = {"utf8_validation"}
# Other components' files that move: (old component, stem) -> new component. MapBounds is
# a plain box that path/ (a piece's horizontal bounds) and map/ both use: in core it
# breaks the map <-> path header cycle.
OTHER_MOVES = {("map", "map_bounds"): "core"}

TEXT_ROOTS = ["include", "src", "apps", "tests", "bench", "fuzz", "python", "docs", "examples",
              "scripts", "cmake", "README.md", "CMakeLists.txt"]
SELF = pathlib.Path(__file__).resolve()


def git(*args, root):
    return subprocess.run(["git", *args], cwd=root, check=True, capture_output=True, text=True).stdout


def new_stem(stem):
    return RENAME.get(stem, stem)


def moves(root):
    """(old, new) paths for every file still at an old place."""
    out = []
    for path in sorted((root / "include/uavplan/io").glob("*")) + sorted((root / "src/io").glob("*")):
        name = path.name
        if name == "CMakeLists.txt":
            continue
        stem, _, ext = name.partition(".")
        comp = COMPONENT.get(stem)
        if comp is None:
            sys.exit(f"split_io.py: no component for {path.relative_to(root)}; add it to COMPONENT")
        target_name = new_stem(stem) + "." + ext
        if path.parts[-3:-1] == ("uavplan", "io") or stem in TO_PUBLIC:
            new = root / "include/uavplan" / comp / target_name
        else:
            new = root / "src" / comp / target_name
        out.append((path, new))
    for (old_comp, stem), comp in OTHER_MOVES.items():
        for old in (root / "include/uavplan" / old_comp).glob(stem + ".*"):
            out.append((old, root / "include/uavplan" / comp / old.name))
    return out


def reference_pattern():
    stems = "|".join(sorted(COMPONENT, key=len, reverse=True))
    others = "|".join(f"{c}/{s}" for c, s in OTHER_MOVES)
    # io/<stem> not preceded by a word character (so scenario_io/... is never rewritten
    # again) and not followed by one (io/mission is not io/mission_export).
    return re.compile(rf"(?<![\w-])(?:io/({stems})|({others}))(?!\w)")


def rewrite(text):
    pat = reference_pattern()

    def sub(m):
        if m.group(1):
            return f"{COMPONENT[m.group(1)]}/{new_stem(m.group(1))}"
        old_comp, stem = m.group(2).split("/")
        return f"{OTHER_MOVES[(old_comp, stem)]}/{stem}"

    text = pat.sub(sub, text)
    # Private headers that became public are included by their public name.
    for stem in TO_PUBLIC:
        text = re.sub(rf'#include "{stem}\.hpp"', f'#include "uavplan/{COMPONENT[stem]}/{stem}.hpp"', text)
    return sort_include_blocks(text)


NEW_PLACES = tuple(f'#include "uavplan/{c}/' for c in ("formats", "geo", "scenario_io", "reports")) + tuple(
    f'#include "uavplan/{c}/{s}.' for (s, c) in list(COMPONENT.items()) + [(s, c) for (_, s), c in OTHER_MOVES.items()]
    if c == "core")


def sort_include_blocks(text):
    """Keeps a run of our includes sorted where it names a moved file."""
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        j = i
        while j < len(lines) and lines[j].startswith('#include "uavplan/'):
            j += 1
        if j > i + 1 and any(line.startswith(NEW_PLACES) for line in lines[i:j]):
            lines[i:j] = sorted(lines[i:j])
        i = max(j, i + 1)
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dry-run", action="store_true")
    args = ap.parse_args()
    root = pathlib.Path(git("rev-parse", "--show-toplevel", root=pathlib.Path.cwd()).strip())

    for old, new in moves(root):
        print(f"git mv {old.relative_to(root)} {new.relative_to(root)}")
        if not args.dry_run:
            new.parent.mkdir(parents=True, exist_ok=True)
            git("mv", str(old), str(new), root=root)

    files = git("ls-files", "-z", "--", *TEXT_ROOTS, root=root).split("\0")
    changed = 0
    for rel in filter(None, files):
        path = root / rel
        # The golden values are data; the layering test plants includes of the old io/ on purpose.
        if path.resolve() == SELF or not path.is_file() or rel.startswith("tests/layering/") or (rel.startswith("tests/golden/") and rel.endswith(".json")):
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        new_text = rewrite(text)
        if new_text != text:
            changed += 1
            print(f"rewrote {rel}")
            if not args.dry_run:
                path.write_text(new_text, encoding="utf-8")
    print(f"split_io.py: {changed} files rewritten")


if __name__ == "__main__":
    main()
