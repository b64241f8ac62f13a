"""A clearance × delivery-pressure grid of the baseline, run in two threads from Python,
and contours of the mean leakage and the mean friction power over it.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/clearance_pressure_grid.py [OUT_DIR]
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pistongap as pg  # noqa: E402
from _common import BASELINE, QUICK, QUICK_OVERRIDES, out_dir  # noqa: E402

clearances_um = [12, 15, 18] if QUICK else [10, 12.5, 15, 17.5, 20]
pressures_mpa = [8, 16] if QUICK else [8, 16, 24]
# The quasistatic model (docs/user-guide.md) matches the dynamic one to 5e-4 on the
# baseline and takes a third of its time: the right model for a map.
case = pg.load_case(BASELINE, QUICK_OVERRIDES if QUICK else {"dynamics.model": "quasistatic"})
variants = pg.grid(**{"bore.clearance": [f"{c} um" for c in clearances_um],
                      "chamber.high_pressure": [f"{p} MPa" for p in pressures_mpa]})


def show(done, total, row):
    print(f"[{done}/{total}] c = {row['bore.clearance']}, p = {row['chamber.high_pressure']}: "
          f"{row['status']} ({row['wall_time_s']:.1f} s)", flush=True)


table = pg.sweep(case, variants, jobs=2, progress=show)
shape = (len(clearances_um), len(pressures_mpa))
leak = table.column("mean_leakage_m3_s").reshape(shape) * 6e7      # mL/min
power = table.column("mean_friction_power_W").reshape(shape)      # W
status = np.array(table.column("status")).reshape(shape)
print("status:\n", status)

P, C = np.meshgrid(pressures_mpa, clearances_um)
fig, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
for ax, z, label in ((axes[0], leak, "mean leakage [mL/min]"),
                     (axes[1], power, "mean friction power [W]")):
    cs = ax.contourf(P, C, z, levels=12, cmap="viridis")
    ax.contour(P, C, z, levels=cs.levels, colors="k", linewidths=0.4)
    ax.plot(P.ravel(), C.ravel(), "w.", ms=4)
    fig.colorbar(cs, ax=ax, label=label)
    ax.set_xlabel("delivery pressure p_high [MPa]")
    ax.set_ylabel("radial clearance c [µm]")
fig.suptitle("Baseline over clearance and delivery pressure (pistongap.sweep)")
out = os.path.join(out_dir("grid"), "clearance_pressure_grid.png")
fig.savefig(out, dpi=120)
print(f"wrote {out}")
