"""A film solve and its pressure map: the baseline's gap at 37° after ODC, the piston
slightly eccentric and tilted (cases/example_pose.toml), solved once; the pressure and film
thickness on the unwrapped gap.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/film_map.py [OUT_DIR]
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pistongap as pg  # noqa: E402
from _common import BASELINE, out_dir  # noqa: E402

case = pg.load_case(BASELINE)
pose = {"shaft_angle": "37 deg", "eccentricity_x": "2 um", "eccentricity_y": "-4 um",
        "tilt_x": "1e-4 rad"}
sol = pg.solve_film(case, pose)
r = sol.results
print(f"gap {r['gap_length'] * 1e3:.3f} mm, p_DC {sol.state['chamber_pressure'] / 1e6:.2f} MPa")
print(f"film force x/y {r['force_x']:.3f} / {r['force_y']:.3f} N, "
      f"moment x/y {r['moment_x']:.5f} / {r['moment_y']:.5f} N m")
print(f"MOFT {r['moft'] * 1e6:.3f} um, axial friction {r['friction_force_axial']:.3f} N, "
      f"leakage {r['leakage_total'] * 6e7:.4f} mL/min, power loss {r['power_loss_total']:.3f} W")

theta = np.degrees(sol.theta)
zeta = sol.zeta * 1e3
fig, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
for ax, (name, scale, label, cmap) in zip(axes, [
        ("p", 1e-6, "film pressure p [MPa]", "inferno"),
        ("h", 1e6, "film thickness h [µm]", "viridis")]):
    m = ax.pcolormesh(theta, zeta, sol[name] * scale, shading="gouraud", cmap=cmap)
    ax.set_xlabel("θ [deg]")
    ax.set_ylabel("ζ [mm] (from the piston COM, + toward the chamber)")
    fig.colorbar(m, ax=ax, label=label)
fig.suptitle("Baseline gap at 37° after ODC (pistongap.solve_film)")
out = os.path.join(out_dir("film_map"), "film_map.png")
fig.savefig(out, dpi=120)
print(f"wrote {out}")
