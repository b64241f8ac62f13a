"""The paper's baseline run and its Fig. 11 (MOFT, axial friction, friction power and
leakage over a revolution), with a progress line a revolution.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/baseline_fig11.py [OUT_DIR]
"""

import numpy as np

import pistongap as pg
import pistongap.plot
from pistongap.plot import figures
from _common import BASELINE, QUICK, QUICK_OVERRIDES, out_dir

case = pg.load_case(BASELINE, QUICK_OVERRIDES if QUICK else None)
result = pg.run(case, progress=True).raise_for_status()
print(result)
a = result["shaft_angle"]
k = int(np.argmin(result["moft"]))
print(f"MOFT min {result['moft'][k] * 1e6:.3f} um at {a[k]:.1f} deg; "
      f"mean friction power {result['mean_friction_power']:.3f} W; "
      f"mean leakage {result['mean_leakage'] * 6e7:.4f} mL/min")
run = pistongap.plot.run_data(result)
for f in figures.fig11_moft_friction_power_leakage(run, out_dir("baseline")):
    print(f"wrote {f}")
