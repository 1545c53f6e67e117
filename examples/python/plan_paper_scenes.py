#!/usr/bin/python3
"""Plan both paper scenes with the improved sparse A* and plot them with matplotlib:
terrain (or buildings) from the planning map as a shaded top view, the planned path, and
the altitude profile over the ground beneath it. Writes paper-scenes.png.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/plan_paper_scenes.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import uavplan

fig, axes = plt.subplots(2, 2, figsize=(13, 8), gridspec_kw={"height_ratios": [3, 1]})
for column, scene in enumerate(["paper-mountain", "paper-urban"]):
    mission = uavplan.Mission(scene)
    plan = mission.plan()
    print(f"{scene}: {plan.status}, feasible {plan.feasible}, J {plan.cost:.1f}, "
          f"{plan.cost_terms['length_m'] / 1000:.2f} km, {len(plan.waypoints)} waypoints")
    obstacles = mission.layer("obstacles")
    x0, y0, step = mission.geotransform
    extent = [x0, x0 + step * (obstacles.shape[1] - 1), y0, y0 + step * (obstacles.shape[0] - 1)]
    top = axes[0, column]
    top.imshow(obstacles, origin="lower", extent=extent, cmap="terrain")
    top.plot(plan.path[:, 0], plan.path[:, 1], "r-", lw=1.5, label="flyable path")
    top.plot(plan.waypoints[:, 0], plan.waypoints[:, 1], "k.", ms=4, label="waypoints")
    top.set_title(f"{scene}: J {plan.cost:.0f}")
    top.legend(loc="lower right")
    profile = axes[1, column]
    along = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(plan.path[:, :2], axis=0), axis=1))])
    i = np.clip(((plan.path[:, 0] - x0) / step).round().astype(int), 0, obstacles.shape[1] - 1)
    j = np.clip(((plan.path[:, 1] - y0) / step).round().astype(int), 0, obstacles.shape[0] - 1)
    profile.fill_between(along, 0, obstacles[j, i], color="0.7", label="ground / roofs below")
    profile.plot(along, plan.path[:, 2], "r-", label="altitude")
    profile.set_xlabel("distance along the path (m)")
    profile.set_ylabel("m")
    profile.legend(loc="upper right")
fig.tight_layout()
fig.savefig("paper-scenes.png", dpi=100)
print("wrote paper-scenes.png")
