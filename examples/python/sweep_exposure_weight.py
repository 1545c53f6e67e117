#!/usr/bin/python3
"""A parameter sweep: how the threat-exposure weight w_exposure (eq. 13's w2) trades path
length for exposure on the paper mountain. Each weight is a field override of the same
scenario; every plan is the validator's. Writes exposure-sweep.png.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/sweep_exposure_weight.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import uavplan

weights = [0.0, 0.5, 1, 2, 3, 5, 10, 20]
rows = []
for w in weights:
    mission = uavplan.Mission(uavplan.load_scenario("paper-mountain", overrides={"cost.w_exposure": w}))
    plan = mission.plan()
    terms = plan.cost_terms
    rows.append((w, terms["length_m"] / 1000.0, terms["exposure_m"], plan.feasible))
    print(f"w_exposure {w:5.1f}: length {terms['length_m'] / 1000:6.2f} km, exposure {terms['exposure_m']:7.1f} m, "
          f"feasible {plan.feasible}")

fig, ax = plt.subplots(figsize=(7, 4.5))
ax.plot([r[1] for r in rows], [r[2] for r in rows], "o-")
for w, length, exposure, _ in rows:
    ax.annotate(f"w={w:g}", (length, exposure), textcoords="offset points", xytext=(5, 5))
ax.set_xlabel("path length (km)")
ax.set_ylabel("threat exposure (m, eq. 13's integral)")
ax.set_title("paper-mountain: length against exposure as w_exposure grows")
fig.tight_layout()
fig.savefig("exposure-sweep.png", dpi=100)
print("wrote exposure-sweep.png")
