"""What the examples share: where the repository's cases are, where figures go, and the
quick mode the test suite runs them in (PISTONGAP_EXAMPLE_QUICK=1: coarse meshes, small
grids; the numbers are then not the paper's, only the code path is)."""

import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BASELINE = os.path.join(ROOT, "cases", "zhao2021_baseline.toml")
QUICK = os.environ.get("PISTONGAP_EXAMPLE_QUICK", "") not in ("", "0")
# The quick mode's mesh and model (the e2e tests' coarse run).
QUICK_OVERRIDES = {"film.elements_circumferential": 12, "film.elements_axial": 8,
                   "dynamics.model": "quasistatic"}


def out_dir(default):
    """The figure folder: the first argument, or results/examples/<default>."""
    d = sys.argv[1] if len(sys.argv) > 1 else os.path.join("results", "examples", default)
    os.makedirs(d, exist_ok=True)
    return d
