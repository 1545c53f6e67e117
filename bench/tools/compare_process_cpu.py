#!/usr/bin/env python3
"""CPU time (user + system, microsecond resolution from getrusage) of whole uavplan
processes on both paper scenes, for two builds of the program run in alternating order,
so that a baseline and a change share the machine's load (docs/performance.md, "The
whole run"). Prints the fastest run, the first quartile and the median of each, and
their ratios.

    bench/tools/compare_process_cpu.py [-n REPS] BEFORE AFTER   # two uavplan executables
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
scenarios = os.path.normpath(os.path.join(here, "..", "..", "scenarios"))


def child_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=15, help="runs of each command and build (default 15)")
    parser.add_argument("before")
    parser.add_argument("after")
    args = parser.parse_args()
    if args.n < 1:
        parser.error("-n must be at least 1")
    builds = {"before": args.before, "after": args.after}
    for name, exe in builds.items():
        if not os.access(exe, os.X_OK):
            parser.error(f"{name}: {exe} is not an executable")
    commands = {}
    for scene in ("mountain", "urban"):
        path = os.path.join(scenarios, f"paper-{scene}.yaml")
        commands[f"validate {scene}"] = ["validate", path]
        commands[f"plan {scene}"] = ["plan", path, "--out"]
        commands[f"run {scene}"] = ["run", path, "--out"]
    samples = {(b, c): [] for b in builds for c in commands}
    with tempfile.TemporaryDirectory() as scratch:
        for rep in range(args.n):
            order = list(builds.items())
            if rep % 2:
                order.reverse()
            for command, argv in commands.items():
                for name, exe in order:
                    argv_run = list(argv)
                    if argv_run[-1] == "--out":
                        argv_run.append(os.path.join(scratch, f"{name}-{rep}-{command.replace(' ', '-')}"))
                    start = child_cpu_s()
                    done = subprocess.run([exe] + argv_run, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                    if done.returncode != 0:
                        sys.exit(f"{exe} {' '.join(argv_run)} failed: {done.stderr.decode(errors='replace')}")
                    samples[(name, command)].append(child_cpu_s() - start)
    # Noise on a shared machine only adds time: the fastest run and the first quartile are
    # printed beside the median.
    def q25(v):
        return sorted(v)[(len(v) - 1) // 4]

    print(f"{'command':18s} {'before ms':>24s} {'after ms':>24s} {'after/before':>20s}")
    print(f"{'':18s} {'min / q25 / median':>24s} {'min / q25 / median':>24s} {'min, q25, median':>20s}"
          f"   (CPU of {args.n} runs each, alternating)")
    for command in commands:
        stats = {}
        for name in builds:
            v = samples[(name, command)]
            stats[name] = (min(v) * 1e3, q25(v) * 1e3, statistics.median(v) * 1e3)
        b, a = stats["before"], stats["after"]
        cell = lambda t: f"{t[0]:.1f} / {t[1]:.1f} / {t[2]:.1f}"
        ratios = ", ".join(f"{x / y:.3f}" for x, y in zip(a, b))
        print(f"{command:18s} {cell(b):>24s} {cell(a):>24s} {ratios:>20s}")

if __name__ == "__main__":
    main()
