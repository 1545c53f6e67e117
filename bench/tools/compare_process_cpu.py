#!/usr/bin/env python3
"""CPU time (user + system, microsecond resolution from getrusage) of whole uavplan
processes on both paper scenes, for two builds of the program run in alternating order,
so that a baseline and a change share the machine's load (docs/performance.md, "The
whole run"). Prints the median of each and their ratio.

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
    print(f"{'command':18s} {'before ms':>10s} {'after ms':>10s} {'after/before':>13s}   "
          f"(median CPU of {args.n} runs each, alternating)")
    for command in commands:
        before = statistics.median(samples[("before", command)]) * 1e3
        after = statistics.median(samples[("after", command)]) * 1e3
        print(f"{command:18s} {before:10.1f} {after:10.1f} {after / before:13.3f}")


if __name__ == "__main__":
    main()
