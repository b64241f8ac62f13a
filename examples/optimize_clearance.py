"""scipy.optimize over one design parameter: the radial clearance that minimises the
gap's power loss at the baseline's operating point, the mean friction power plus the
volumetric loss power (the mean leakage out of the chamber times the pressure rise
p_high - p_low, the usual measure of what the leakage costs). A tighter gap leaks less;
what it does to friction, the model says (here: less edge contact, less friction).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/optimize_clearance.py [OUT_DIR]
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import minimize_scalar  # noqa: E402

import pistongap as pg  # noqa: E402
from _common import BASELINE, QUICK, QUICK_OVERRIDES, out_dir  # noqa: E402

case = pg.load_case(BASELINE, QUICK_OVERRIDES if QUICK else {"dynamics.model": "quasistatic"})
evaluations = []
delta_p = case["chamber.high_pressure"] - case["chamber.low_pressure"]  # Pa


def power_loss(clearance_um):
    r = pg.run(case.with_overrides({"bore.clearance": f"{clearance_um:.6g} um"}))
    r.raise_for_status()
    friction = float(np.mean(r["power_loss_total"]))
    leakage = float(np.mean(r["leakage_total"])) * delta_p
    evaluations.append((clearance_um, friction, leakage))
    print(f"c = {clearance_um:7.3f} um: friction {friction:.4f} W + leakage {leakage:.4f} W "
          f"= {friction + leakage:.4f} W ({r.revolutions} revolutions)", flush=True)
    return friction + leakage


best = minimize_scalar(power_loss, bounds=(6.0, 30.0), method="bounded",
                       options={"xatol": 1.0 if QUICK else 0.1, "maxiter": 6 if QUICK else 30})
print(f"optimum: c = {best.x:.2f} um, power loss {best.fun:.4f} W "
      f"({best.nfev} runs; {best.message})")

c, f, q = (np.array(v) for v in zip(*sorted(evaluations)))
fig, ax = plt.subplots(figsize=(6.4, 4))
ax.plot(c, f, "o-", label="friction power")
ax.plot(c, q, "s-", label="leakage power")
ax.plot(c, f + q, "k^-", label="total")
ax.axvline(best.x, color="0.5", ls="--", label=f"optimum {best.x:.2f} µm")
ax.set_xlabel("radial clearance c [µm]")
ax.set_ylabel("mean power [W]")
ax.legend()
ax.set_title("Clearance against the gap's power loss (scipy.optimize)")
out = os.path.join(out_dir("optimize"), "optimize_clearance.png")
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}")
