#!/usr/bin/python3
"""Markdown table of a sweep folder's revolution statistics, for docs/results-studies.md.
Usage: /usr/bin/python3 scripts/study_table.py SWEEP_DIR"""

import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "python"))
from pistongap.plot import rundata  # noqa: E402
import numpy as np  # noqa: E402


def main(folder):
    index = json.load(open(os.path.join(folder, "index.json"), encoding="utf-8"))
    keys = [p["key"] for p in index["sweep"]["parameters"]]
    head = keys + ["status", "rev", "mean \\|e\\| pump [µm]", "mean \\|θ\\| pump [mrad]",
                   "MOFT min [µm]", "MOFT mean [µm]", "mixed lubrication",
                   "P_visc [W]", "P_contact [W]", "F_visc [N]", "Q_Poiseuille [mL/min]",
                   "Q_Couette [mL/min]", "Q_total [mL/min]", "wall [s]"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for row in index["rows"]:
        cells = [row[k] for k in keys] + [row["status"], str(row["revolutions"])]
        if row["status"] != "converged":
            print("| " + " | ".join(cells + [row.get("reason", "")]) + " |")
            continue
        c = rundata.load_run(os.path.join(folder, row["folder"])).columns
        pump = c["axial_velocity"] > 0
        e = np.hypot(c["eccentricity_x"], c["eccentricity_y"]) * 1e6
        t = np.hypot(c["tilt_x"], c["tilt_y"]) * 1e3
        mixed = ", ".join(f"{a:g}–{b:g}°" for a, b in row["mixed_lubrication_intervals_deg"])
        cells += [f"{e[pump].mean():.2f}", f"{t[pump].mean():.3f}",
                  f"{c['moft'].min() * 1e6:.2f}", f"{c['moft'].mean() * 1e6:.2f}", mixed or "none",
                  f"{c['power_loss_viscous'].mean():.1f}", f"{c['power_loss_contact'].mean():.1f}",
                  f"{np.abs(c['friction_axial_viscous']).mean():.2f}",
                  f"{c['leakage_outer_poiseuille'].mean() * 6e7:.2f}",
                  f"{c['leakage_outer_couette'].mean() * 6e7:.3f}",
                  f"{c['leakage_total'].mean() * 6e7:.2f}", f"{row['wall_time_s']:.0f}"]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
