#!/usr/bin/python3
"""What a threat grid costs a plan: the paper city (w_exposure 10) planned without and with
examples/python/custom_threat_grid.py's two radars on a 25 m grid, in CPU time (median of
N plans after one warm-up). The plans differ (the grid moves the path), so this is the
price of planning with the grid, not of the probability lookups alone. Asserts nothing.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python/threat_grid_plan.py [--repetitions N]
"""

import argparse
import statistics
import time

import numpy as np

import uavplan

parser = argparse.ArgumentParser()
parser.add_argument("--repetitions", type=int, default=5)
args = parser.parse_args()

X, Y = np.meshgrid(np.arange(0, 5001, 25.0), np.arange(0, 3001, 25.0))
miss = np.ones_like(X)
for cx, cy, reach in [(2200.0, 1300.0, 500.0), (3500.0, 2000.0, 400.0)]:
    miss *= 1.0 - 0.9 * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / reach ** 2)
scenario = uavplan.load_scenario("paper-urban", overrides={"cost.w_exposure": 10})
for name, mission in (("without a grid", uavplan.Mission(scenario)),
                      ("with the 25 m grid", uavplan.Mission(scenario, threat_grid=(1.0 - miss, (0.0, 0.0, 25.0))))):
    mission.plan()
    times = []
    for _ in range(args.repetitions):
        t0 = time.process_time()
        plan = mission.plan()
        times.append(time.process_time() - t0)
    print(f"{name}: median {1000 * statistics.median(times):.0f} ms CPU over {args.repetitions} plans, "
          f"J {plan.cost:.1f}, feasible {plan.feasible}")
