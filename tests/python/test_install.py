"""`cmake --install` into a prefix gives an importable package (module, Python files, the
output table) that computes what the build tree's does."""

import json
import os
import subprocess
import sys

import pytest

from conftest import POSE, SOURCE


def test_installed_package_imports_and_solves(tmp_path, pg, baseline):
    build = os.environ.get("PISTONGAP_BUILD_DIR")
    if not build:
        pytest.fail("PISTONGAP_BUILD_DIR is not set (CTest sets it)")
    prefix = tmp_path / "prefix"
    r = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stdout + r.stderr
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / \
        "dist-packages"
    assert (site / "pistongap" / "outputs.json").is_file()
    assert (site / "pistongap" / "plot" / "__main__.py").is_file()
    assert not (site / "pistongap" / "__pycache__").exists()
    assert (prefix / "bin" / "pistongap").is_file()
    script = ("import json, sys, pistongap as pg; "
              "s = pg.solve_film(pg.load_case(sys.argv[1]), sys.argv[2]); "
              "print(json.dumps([pg.__file__, s.results]))")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    r = subprocess.run([sys.executable, "-c", script,
                        os.path.join(SOURCE, "cases", "zhao2021_baseline.toml"), POSE],
                       capture_output=True, text=True, env=env, cwd=tmp_path, check=False)
    assert r.returncode == 0, r.stderr
    where, results = json.loads(r.stdout)
    assert where.startswith(str(site))
    assert results == pg.solve_film(baseline, POSE).results
