"""One film solve from Python against `pistongap film` on the same case and pose."""

import csv
import math

import numpy as np
import pytest

from conftest import BASELINE, POSE, cli, read_json


@pytest.fixture(scope="module")
def cli_film(tmp_path_factory):
    out = tmp_path_factory.mktemp("film") / "f"
    cli("film", BASELINE, POSE, "--out", str(out), "--no-wrapped")
    return out


def test_results_equal_the_cli_to_the_last_digit(pg, baseline, cli_film):
    sol = pg.solve_film(baseline, POSE)
    ref = read_json(cli_film / "results.json")
    # JSON numbers round-trip doubles: equal dicts are equal to the last bit.
    assert sol.results == ref["results"]
    assert sol.state == ref["state"]
    assert sol.units == ref["units"]
    assert {k: v for k, v in sol.solver.items() if k != "wall_time_s"} == \
        {k: v for k, v in ref["solver"].items() if k != "wall_time_s"}


def test_fields_are_the_cli_fields(pg, baseline, cli_film):
    sol = pg.solve_film(baseline, POSE)
    f = sol.fields
    n_rows, n_theta = len(f["zeta"]), len(f["theta"])
    for name in ("h", "p", "p_contact", "cavitated"):
        assert f[name].shape == (n_rows, n_theta), name
    with open(cli_film / "fields.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == n_rows * n_theta
    header = rows[0].keys()
    col = {name: next(k for k in header if k.split(" ")[0] == name)
           for name in ("theta", "zeta", "h", "p")}
    # fields.csv prints 9 significant digits: the arrays formatted so are its cells.
    for k in (0, 1, n_theta + 3, len(rows) - 1):
        i, j = divmod(k, n_theta)
        assert f"{f['h'][i, j]:.9g}" == rows[k][col["h"]]
        assert f"{f['p'][i, j]:.9g}" == rows[k][col["p"]]
        assert f"{f['theta'][j]:.9g}" == rows[k][col["theta"]]
        assert f"{f['zeta'][i]:.9g}" == rows[k][col["zeta"]]
    assert np.all(f["p"] >= 0.0)
    assert np.all(f["h"] > 0.0)
    assert sol["moft"] == pytest.approx(f["h"].min(), rel=0.05)  # node minimum vs exact


def test_pose_dict_equals_the_pose_file(pg, baseline):
    import tomllib  # noqa: PLC0415
    with open(POSE, "rb") as fh:
        pose = tomllib.load(fh)["pose"]
    a = pg.solve_film(baseline, pose)
    b = pg.solve_film(baseline, POSE)
    assert a.results == b.results


def test_bad_poses_raise_input_error(pg, baseline, tmp_path):
    with pytest.raises(pg.InputError) as e:
        pg.solve_film(baseline, {"shaft_angle": "30 deg", "eccentricity_x": "40 um"})
    assert "outside the bore" in str(e.value)
    assert "pose.eccentricity_x" in e.value.keys
    with pytest.raises(pg.InputError) as e:
        pg.solve_film(baseline, {"shaft_angle": "30 deg", "eccentricity_z": "1 um"})
    assert "pose.eccentricity_z" in e.value.keys
    with pytest.raises(pg.InputError, match="pose.shaft_angle"):
        pg.solve_film(baseline, {"shaft_angle": 30})
    with pytest.raises(pg.InputError, match="cannot open pose file"):
        pg.solve_film(baseline, tmp_path / "missing.toml")
    with pytest.raises(pg.InputError, match="a dict of pose keys"):
        pg.solve_film(baseline, 42)


def test_concentric_pose_carries_no_side_load(pg, baseline):
    sol = pg.solve_film(baseline, {"shaft_angle": "90 deg"})
    # Concentric and untilted: the film force is zero by symmetry (to round-off of a
    # symmetric mesh, relative to the pressure force scale p_DC * r * L).
    scale = sol.state["chamber_pressure"] * 8e-3 * sol.results["gap_length"]
    assert math.hypot(sol["force_x"], sol["force_y"]) < 1e-9 * scale
