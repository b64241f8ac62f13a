"""Shared fixtures of the Python API's tests (CTest label `python`, tests/CMakeLists.txt).

CTest sets PYTHONPATH to the build tree's package (build/<preset>/python), PISTONGAP_BINARY
to the pistongap binary of the same build and PG_SOURCE_DIR to the source tree."""

import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("PG_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__),
                                                                       "..", "..")))
BINARY = os.environ.get("PISTONGAP_BINARY", os.path.join(SOURCE, "build", "release", "pistongap"))
BASELINE = os.path.join(SOURCE, "cases", "zhao2021_baseline.toml")
POSE = os.path.join(SOURCE, "cases", "example_pose.toml")

# A coarse mesh and the quasistatic model keep a whole run to seconds (the physics of the
# run is verified in the C++ suites; here the API must give what the CLI gives).
QUICK = {"film.elements_circumferential": 12, "film.elements_axial": 8,
         "dynamics.model": "quasistatic"}
QUICK_SET = ["film.elements_circumferential=12", "film.elements_axial=8",
             'dynamics.model="quasistatic"']


def cli(*args, cwd=None, check=True):
    """Runs the pistongap binary; returns the CompletedProcess."""
    r = subprocess.run([BINARY, *args], cwd=cwd, capture_output=True, text=True, check=False)
    if check and r.returncode != 0:
        raise AssertionError(f"pistongap {' '.join(args)} exited {r.returncode}:\n{r.stderr}")
    return r


def sets(overrides):
    out = []
    for s in overrides:
        out += ["--set", s]
    return out


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="session")
def pg():
    import pistongap  # noqa: PLC0415
    return pistongap


@pytest.fixture(scope="session")
def baseline(pg):
    return pg.load_case(BASELINE)


@pytest.fixture(scope="session")
def quick(baseline):
    return baseline.with_overrides(QUICK)
