#!/usr/bin/python3
"""What a Python call costs over the same C++ call: `uavplan.Mission.plan()` against the
facade's Mission::plan (BM_MissionPlan_* of uavplan_bench_planners), both on the paper
scenes, in CPU time, measured in the same run and alternated (C++, Python, C++, ...) so that a noisy
shared machine moves both sides alike. Prints the medians and their ratio; asserts nothing
(speed is measured, not tested). Usage:

    bench/python/plan_overhead.py [BUILD_DIR] [--rounds N]     (default build/release, 5)
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path


def cpp_median_ms(bench, scene, repetitions):
    out = subprocess.run([str(bench), f"--benchmark_filter=^BM_MissionPlan_{scene}$",
                          f"--benchmark_repetitions={repetitions}", "--benchmark_format=json",
                          "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            return b["cpu_time"]  # milliseconds of this process's CPU (the benchmark's unit)
    raise RuntimeError("no median in the benchmark's output")


def python_median_ms(mission, repetitions):
    times = []
    for _ in range(repetitions):
        # Process CPU time: the plan runs on the package's worker thread, and CPU time is
        # what a busy shared machine disturbs least.
        t0 = time.process_time()
        plan = mission.plan()
        times.append(1000.0 * (time.process_time() - t0))
        assert plan.found
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", nargs="?", default="build/release")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repetitions", type=int, default=5)
    args = ap.parse_args()
    root = Path(__file__).resolve().parents[2]
    build = (root / args.build) if not Path(args.build).is_absolute() else Path(args.build)
    sys.path.insert(0, str(build / "python"))
    import uavplan

    bench = build / "bench" / "uavplan_bench_planners"
    print("| scene | C++ Mission::plan (ms) | Python mission.plan() (ms) | ratio |")
    print("| --- | ---: | ---: | ---: |")
    for scene, file in (("Mountain", "paper-mountain.yaml"), ("Urban", "paper-urban.yaml")):
        mission = uavplan.Mission(str(root / "scenarios" / file))
        mission.plan()  # warm: first-touch page faults of the map
        cpp, py = [], []
        for _ in range(args.rounds):
            cpp.append(cpp_median_ms(bench, scene, args.repetitions))
            py.append(python_median_ms(mission, args.repetitions))
        c, p = statistics.median(cpp), statistics.median(py)
        print(f"| paper-{scene.lower()} | {c:.1f} | {p:.1f} | {p / c:.3f} |")


if __name__ == "__main__":
    main()
