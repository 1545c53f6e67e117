#!/usr/bin/python3
"""Your own ground from numpy: a synthetic valley between two ridges as a height array
with its geotransform, planned over, the plan's clearance measured over the raw array with
numpy, and a flight checked for speed and turn rate. Writes custom-terrain.png.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/custom_terrain_grid.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import uavplan

spacing = 25.0
x = np.arange(0, 6000 + spacing, spacing)
y = np.arange(0, 4000 + spacing, spacing)
X, Y = np.meshgrid(x, y)
heights = (600 * np.exp(-((Y - 800) / 500) ** 2) + 650 * np.exp(-((Y - 3200) / 500) ** 2)
           + 250 * np.exp(-((X - 3000) / 400) ** 2) * np.exp(-((Y - 2000) / 600) ** 2))

scene = {
    "format_version": 1,
    "name": "numpy-valley",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 6000, "y_min_m": 0, "y_max_m": 4000},
            "resolution_m": spacing, "horizontal_unit_m": 100},
    "vehicle": {"speed_mps": 25, "max_turn_deg": 60, "max_climb_deg": 25, "min_leg_length_m": 200,
                "min_clearance_m": 50, "max_range_factor": 1.6,
                "ceiling": {"reference": "above_datum", "value_m": 500}},
    "start": {"x_m": 300, "y_m": 2000, "z_m": 150},
    "goal": {"x_m": 5700, "y_m": 2000, "z_m": 150},
}
mission = uavplan.Mission(scene, terrain=(heights, (0.0, 0.0, spacing)))
plan = mission.plan()
print(f"plan: {plan.status}, feasible {plan.feasible}, J {plan.cost:.1f}")

# Clearance over the raw array, by nearest node (numpy only, not the validator).
i = np.clip((plan.path[:, 0] / spacing).round().astype(int), 0, heights.shape[1] - 1)
j = np.clip((plan.path[:, 1] / spacing).round().astype(int), 0, heights.shape[0] - 1)
print(f"lowest height over the ground along the path: {(plan.path[:, 2] - heights[j, i]).min():.1f} m "
      f"(h_min {scene['vehicle']['min_clearance_m']} m)")

flight = mission.fly(seed=1, reference=plan)
t = flight.trajectory[:, flight.trajectory_columns.index("t")]
verdict = mission.check(flight.trajectory[:, :3], model="flown", times=t, followed_plan=plan.waypoints)
print(f"flight: {flight.status}, outcome {flight.outcome}; flown track feasible {verdict.feasible} "
      f"({len(verdict.violations)} violations)")

fig, ax = plt.subplots(figsize=(9, 6))
c = ax.contourf(X, Y, heights, levels=20, cmap="terrain")
fig.colorbar(c, label="ground (m)")
ax.plot(plan.path[:, 0], plan.path[:, 1], "r-", label="plan")
ax.plot(flight.trajectory[:, 0], flight.trajectory[:, 1], "k--", lw=0.8, label="flown")
ax.legend()
ax.set_title("a plan over a numpy terrain")
fig.savefig("custom-terrain.png", dpi=100)
print("wrote custom-terrain.png")
