"""The examples in examples/ run (quick mode: coarse meshes, small grids) and write their
figures."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = {
    "film_map.py": ["film_map.png"],
    "baseline_fig11.py": ["fig11_moft_friction_power_leakage.png",
                          "fig11_moft_friction_power_leakage.svg"],
    "clearance_pressure_grid.py": ["clearance_pressure_grid.png"],
    "optimize_clearance.py": ["optimize_clearance.png"],
}


def test_every_example_is_listed():
    found = {f for f in os.listdir(os.path.join(SOURCE, "examples"))
             if f.endswith(".py") and not f.startswith("_")}
    assert found == set(EXAMPLES)


@pytest.mark.parametrize("script", sorted(EXAMPLES))
def test_example_runs_and_writes_its_figures(script, tmp_path):
    env = dict(os.environ, PISTONGAP_EXAMPLE_QUICK="1", MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", script), str(tmp_path)],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600,
                       check=False)
    assert r.returncode == 0, r.stdout + r.stderr
    for f in EXAMPLES[script]:
        assert (tmp_path / f).stat().st_size > 1000, f
    assert "wrote" in r.stdout
