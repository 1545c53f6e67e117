#!/usr/bin/python3
"""Your own threat map from numpy: the detection probability of two radars, computed with
numpy on a 25 m grid, given to the paper's city as a threat-probability layer with its
geotransform. The plan with it goes round the radars; its exposure is measured again here
with numpy over the raw array. Writes custom-threat-grid.png.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/custom_threat_grid.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import uavplan

# The grid: node (j, i) at (x_min + i * spacing, y_min + j * spacing), rows along y.
x_min, y_min, spacing = 0.0, 0.0, 25.0
x = np.arange(x_min, 5000 + spacing, spacing)
y = np.arange(y_min, 3000 + spacing, spacing)
X, Y = np.meshgrid(x, y)
radars = [(2200.0, 1300.0, 500.0), (3500.0, 2000.0, 400.0)]  # centre x, y and reach (m)
miss = np.ones_like(X)
for cx, cy, reach in radars:
    miss *= 1.0 - 0.9 * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / reach ** 2)
probabilities = 1.0 - miss  # in [0, 1]: either radar sees the vehicle

# Exposure weighs heavily here, so that the plan pays length to keep out of the radars.
scenario = uavplan.load_scenario("paper-urban", overrides={"cost.w_exposure": 10})
plain = uavplan.Mission(scenario)
watched = uavplan.Mission(scenario, threat_grid=(probabilities, (x_min, y_min, spacing)))


def exposure_over_the_array(path):
    """The integral of the grid's probability along a densified path (nearest node, numpy only)."""
    i = np.clip(((path[:, 0] - x_min) / spacing).round().astype(int), 0, len(x) - 1)
    j = np.clip(((path[:, 1] - y_min) / spacing).round().astype(int), 0, len(y) - 1)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    p = probabilities[j, i]
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * steps))


for name, mission in (("without the radars", plain), ("with the radars", watched)):
    plan = mission.plan()
    judged = watched.check(plan.waypoints)  # both plans costed on the map with the radars
    print(f"plan {name}: feasible {plan.feasible}, length {plan.cost_terms['length_m']:.0f} m, "
          f"radar exposure {judged.cost_terms['exposure_m']:.1f} m "
          f"(numpy over the array: {exposure_over_the_array(plan.path):.1f} m), J on the radar map {judged.cost:.1f}")
    if mission is plain:
        before = plan
    else:
        after = plan

fig, ax = plt.subplots(figsize=(10, 6))
c = ax.pcolormesh(X, Y, probabilities, shading="auto", cmap="Reds", vmin=0, vmax=1)
fig.colorbar(c, label="detection probability (your grid)")
obstacles = watched.layer("obstacles")
gx0, gy0, gs = watched.geotransform
gx = gx0 + gs * np.arange(obstacles.shape[1])
gy = gy0 + gs * np.arange(obstacles.shape[0])
ax.contour(gx, gy, obstacles, levels=[150.0], colors="k", linewidths=0.5)
ax.plot(before.path[:, 0], before.path[:, 1], "b--", label="planned without the grid")
ax.plot(after.path[:, 0], after.path[:, 1], "g-", lw=2, label="planned with the grid")
ax.set_aspect("equal")
ax.legend(loc="lower right")
ax.set_title("paper-urban with a threat-probability grid from numpy")
fig.savefig("custom-threat-grid.png", dpi=100)
print("wrote custom-threat-grid.png")
