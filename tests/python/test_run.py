"""Whole runs from Python against `pistongap run`: the same numbers to the last digit, the
same files; progress and stop callbacks; reading result folders back."""

import csv
import json
import os

import numpy as np
import pytest

from conftest import BASELINE, QUICK_SET, cli, read_json, sets

# summary.json entries that differ between two runs of the same case by nature: the wall
# time, the command line that asked for it, the elapsed-time fields of the history.
VOLATILE = ("command", "wall_time_s", "case")


def _strip(summary):
    s = json.loads(json.dumps(summary))
    for k in VOLATILE:
        s.pop(k, None)
    for e in s.get("periodic_convergence", {}).get("history", []):
        e.pop("wall_time_s", None)
    s.get("solver", {}).pop("wall_time_s", None)
    return s


@pytest.fixture(scope="module")
def both(pg, quick, tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    cli("run", BASELINE, *sets(QUICK_SET), "--quiet", "--out", str(d / "cli"))
    calls = []
    result = pg.run(quick, out=d / "api", progress=calls.append)
    return result, d / "cli", d / "api", calls


def test_api_run_equals_the_cli_run_to_the_last_digit(both):
    result, cli_dir, api_dir, _ = both
    assert result.status == "converged" and result.ok
    ref = read_json(cli_dir / "summary.json")
    assert _strip(result.summary) == _strip(ref)
    assert _strip(read_json(api_dir / "summary.json")) == _strip(ref)
    # The same time series file, byte for byte.
    assert (api_dir / "timeseries.csv").read_bytes() == (cli_dir / "timeseries.csv").read_bytes()
    # The arrays in memory are what the file prints (10 significant digits).
    with open(cli_dir / "timeseries.csv", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header = [h.split(" [")[0] for h in rows[0]]
    assert list(result.timeseries) == header
    for j, name in enumerate(header):
        cells = [f"{v:.10g}" for v in result.timeseries[name]]
        assert cells == [r[j] for r in rows[1:]], name
    # The same snapshot files.
    for name in sorted(os.listdir(cli_dir / "snapshots")):
        if name.endswith(".csv"):
            assert (api_dir / "snapshots" / name).read_bytes() == \
                (cli_dir / "snapshots" / name).read_bytes(), name


def test_units_and_names_come_from_the_output_table(pg, both):
    result = both[0]
    q = pg.quantities()
    table = read_json(os.path.join(os.path.dirname(pg.__file__), "outputs.json"))
    assert list(q) == [e["name"] for e in table["quantities"]]
    assert all(q[e["name"]]["unit"] == e["unit"] for e in table["quantities"])
    assert result.units["moft"] == "m" and result.units["shaft_angle"] == "deg"
    assert set(result.timeseries) == {n for n, e in q.items() if "timeseries" in e["uses"]}


def test_progress_is_called_with_the_run_state(both):
    result, _, _, calls = both
    assert len(calls) >= result.revolutions * 700
    revs = [p.revolution for p in calls]
    assert revs == sorted(revs) and revs[-1] == result.revolutions
    assert all(0.0 <= p.shaft_angle_deg <= 360.0 for p in calls)
    assert calls[-1].elapsed_s > 0


def test_snapshot_equals_a_film_solve_of_the_recorded_state(pg, quick, both):
    result = both[0]
    snap = result.snapshot("min_moft")
    k = int(np.argmin(result["moft"]))
    assert snap["moft"] == result["moft"][k]
    assert snap["force_x"] == result["force_x"][k]
    at30 = result.snapshot(30.0)
    assert at30.state["chamber_pressure"] == pytest.approx(result["chamber_pressure"][60], rel=0)
    fields = result.snapshot_fields("min_moft")
    assert fields["p"].shape == snap.fields["p"].shape


def test_dataframe_and_summary_access(both):
    result = both[0]
    pd = pytest.importorskip("pandas")
    df = result.dataframe()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == len(result["moft"]) == 720
    assert (df["moft"].to_numpy() == result["moft"]).all()
    assert result["mean_leakage"] == result.summary["mean_leakage"]["value"]


def test_read_result_gives_the_folder_back(pg, both):
    result, cli_dir, _, _ = both
    back = pg.read_result(cli_dir)
    assert back.status == result.status and back.revolutions == result.revolutions
    # timeseries.csv keeps 10 significant digits.
    np.testing.assert_allclose(back["moft"], result["moft"], rtol=1e-9, atol=0)
    with pytest.raises(pg.InputError, match="read from a folder"):
        back.snapshot()
    with pytest.raises(pg.InputError, match="no such folder"):
        pg.read_result(cli_dir / "nope")


def test_a_stop_callback_ends_the_run_with_the_partial_samples(pg, quick):
    n = {"asked": 0}

    def stop():
        n["asked"] += 1
        return "enough" if n["asked"] > 100 else ""

    r = pg.run(quick, stop=stop)
    assert r.status == "interrupted" and r.interrupted and not r.ok
    assert "enough" in r.failure
    assert 0 < len(r["moft"]) < 720
    with pytest.raises(pg.SolverError, match="interrupted"):
        r.raise_for_status()


def test_an_interrupted_run_writes_an_interrupted_folder(pg, quick, tmp_path):
    r = pg.run(quick, out=tmp_path / "o", stop=lambda: True)
    assert r.status == "interrupted"
    assert read_json(tmp_path / "o" / "summary.json")["status"] == "interrupted"


def test_a_raising_callback_stops_the_run_and_raises(pg, quick):
    def bad(p):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        pg.run(quick, progress=bad)


def test_bad_arguments_and_an_occupied_folder(pg, quick, both, tmp_path):
    with pytest.raises(pg.InputError, match="progress"):
        pg.run(quick, progress=3)
    with pytest.raises(pg.InputError, match="out"):
        pg.run(quick, out=both[1])  # holds a result: refused before computing
    (tmp_path / "file").write_text("x")
    with pytest.raises(pg.InputError):
        pg.run(quick, out=tmp_path / "file")


def test_a_failing_run_returns_failed_with_the_reason(pg, quick, tmp_path):
    r = pg.run(quick.with_overrides({"periodic.max_revolutions": 1}), out=tmp_path / "f")
    assert r.status == "not periodic"
    assert r.failure
    assert read_json(tmp_path / "f" / "summary.json")["status"] == "not periodic"
