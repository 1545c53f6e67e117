#!/usr/bin/env python3
"""Greedy set cover of a fuzz corpus (scripts/fuzz-nightly.sh).

set_cover.py CONTROL_DIR CORPUS_DIR prints the names of the CORPUS_DIR files to keep: each
CONTROL_DIR/<name> is the libFuzzer merge control file of that corpus file run alone, so
its "FT" lines hold all of the file's features. The file adding the most features not yet
covered (the shorter on a tie) is taken until every feature is: libFuzzer 14's -merge=1
keeps any file adding a feature, shortest first, which keeps about 1.6 times as many.
"""
import os
import sys


def main() -> None:
    control_dir, corpus_dir = sys.argv[1], sys.argv[2]
    features = {}
    for name in os.listdir(control_dir):
        found = set()
        with open(os.path.join(control_dir, name)) as control:
            for line in control:
                if line.startswith("FT "):
                    found.update(line.split()[2:])
        features[name] = found
    size = {name: os.path.getsize(os.path.join(corpus_dir, name)) for name in features}
    covered = set()
    while features:
        best = max(features, key=lambda n: (len(features[n] - covered), -size[n], n))
        if not features[best] - covered:
            break
        covered |= features.pop(best)
        print(best)


if __name__ == "__main__":
    main()
