#!/usr/bin/env python3
"""Checks that the library's components include only the components they depend on.

The table is the one the build declares (src/CMakeLists.txt, uavplan_component): the
configure step writes it to <build>/uavplan_layering.txt, one line per component,

    <component>:<public components>:<private components>

Every `#include "uavplan/<component>/..."` (or <...>) in include/uavplan/<c>/ and src/<c>/
is checked: a public header of c may include c and c's PUBLIC components, a source (or a
private header in src/<c>/) also c's PRIVATE ones. include/uavplan/uavplan.hpp belongs to
the facade. A folder of include/uavplan/ or src/ that is no component, and a cycle in the
table, are errors too. Prints one line per violation (file:line) and exits 1 if any.

  check_layering.py --table BUILD/uavplan_layering.txt [--root SOURCE_DIR] [--component NAME]

With --component, only that component's files are checked (the build runs it so before
archiving each component, making a bad include a build error).
"""
import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]uavplan/(?:([A-Za-z0-9_]+)/)?[^">]+[">]')
TOP_LEVEL_HEADERS_COMPONENT = "facade"  # include/uavplan/uavplan.hpp


def read_table(path):
    table = {}
    for n, line in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            name, public, private = line.split(":")
        except ValueError:
            sys.exit(f"{path}:{n}: expected <component>:<public>:<private>, got '{line}'")
        table[name] = (set(public.split()), set(private.split()))
    return table


def cycles(table):
    """Each dependency cycle of the table, as a list of components."""
    found, state = [], {}

    def visit(c, stack):
        state[c] = 1
        stack.append(c)
        public, private = table.get(c, (set(), set()))
        for d in sorted(public | private):
            if state.get(d) == 1:
                found.append(stack[stack.index(d):] + [d])
            elif d not in state and d in table:
                visit(d, stack)
        stack.pop()
        state[c] = 2

    for c in sorted(table):
        if c not in state:
            visit(c, [])
    return found


def owner(rel):
    """(component, is a public header) of a file, or None for a file of no component."""
    parts = rel.parts
    if parts[:2] == ("include", "uavplan"):
        if len(parts) == 3:
            return TOP_LEVEL_HEADERS_COMPONENT, True
        return parts[2], True
    if parts[0] == "src" and len(parts) > 2:
        return parts[1], False
    return None  # src/CMakeLists.txt, src/pch_host.cpp


def check(root, table, only=None):
    errors = []
    if found := cycles(table):  # the first is enough to show
        errors.append("src/CMakeLists.txt: the components depend on each other in a cycle: " + " -> ".join(found[0]))
    undeclared = {}
    for base in (root / "include" / "uavplan", root / "src"):
        for path in sorted(p for p in base.rglob("*") if p.is_file()):
            rel = path.relative_to(root)
            who = owner(rel)
            if who is None:
                continue
            component, public_header = who
            if only is not None and component != only:
                continue
            if component not in table:
                undeclared.setdefault(component, f"include/uavplan/{component}" if public_header else f"src/{component}")
                continue
            public, private = table[component]
            allowed = {component} | public | (set() if public_header else private)
            try:
                lines = path.read_text(encoding="utf-8").splitlines()
            except UnicodeDecodeError:
                continue
            for n, line in enumerate(lines, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                used = m.group(1) or TOP_LEVEL_HEADERS_COMPONENT
                if used in allowed:
                    continue
                what = line.strip()
                if used not in table:
                    why = f"'{used}' is no component"
                elif public_header and used in private:
                    why = (f"a public header of '{component}' includes '{used}', which '{component}' "
                           f"uses only PRIVATE (make it PUBLIC in src/{component}/CMakeLists.txt or keep "
                           f"the include in a source)")
                else:
                    deps = " ".join(sorted(public | private)) or "none"
                    why = (f"'{component}' includes '{used}', which is not among its dependencies "
                           f"({deps}; src/{component}/CMakeLists.txt)")
                errors.append(f"{rel}:{n}: {what}: {why}")
    for component, folder in sorted(undeclared.items()):
        errors.append(f"{folder}: '{component}' is no component: declare it with uavplan_component "
                      f"(src/CMakeLists.txt) or move its files into one")
    return errors


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", required=True, help="<build>/uavplan_layering.txt")
    ap.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path,
                    help="source tree (default: this script's)")
    ap.add_argument("--component", help="check this component's files only")
    args = ap.parse_args()
    table = read_table(args.table)
    errors = check(args.root.resolve(), table, args.component)
    for e in errors:
        print(e)
    if errors:
        print(f"check_layering: {len(errors)} violation(s) of the layering", file=sys.stderr)
        return 1
    if args.component is None:
        print(f"check_layering: {len(table)} components, every include within their declared dependencies")
    return 0


if __name__ == "__main__":
    sys.exit(main())
