"""Sweeps from Python against `pistongap sweep` on the same variants: the same index rows."""

import subprocess
import sys

import pytest

from conftest import QUICK_SET, SOURCE, cli, sets


SWEEP_TOML = """
[sweep]
name = "api_check"
base = "{case}"

[parameters]
"bore.clearance" = ["12 um", "18 um"]
"""


@pytest.fixture(scope="module")
def cli_sweep(tmp_path_factory):
    """The folder of `pistongap sweep` on SWEEP_TOML (the quick mesh), run once."""
    tmp = tmp_path_factory.mktemp("cli_sweep")
    sweep_file = tmp / "s.toml"
    sweep_file.write_text(SWEEP_TOML.format(case=f"{SOURCE}/cases/zhao2021_baseline.toml"))
    cli("sweep", str(sweep_file), *sets(QUICK_SET), "--quiet", "-j", "2", "--out",
        str(tmp / "cli"))
    return tmp / "cli"


def test_rows_equal_the_cli_sweep_index(pg, quick, cli_sweep):
    ref = pg.read_sweep(cli_sweep)
    seen = []
    got = pg.sweep(quick, pg.grid(**{"bore.clearance": ["12 um", "18 um"]}), jobs=2,
                   progress=lambda done, total, row: seen.append((done, total, row["id"])))
    assert len(got) == len(ref) == 2
    assert sorted(d for d, _, _ in seen) == [1, 2] and all(t == 2 for _, t, _ in seen)
    volatile = {"id", "folder", "wall_time_s", "bore.clearance", "reason"}
    for a, b in zip(got.rows, ref.rows):
        assert a["status"] == b["status"] == "converged"
        assert {k: v for k, v in a.items() if k not in volatile} == \
            {k: v for k, v in b.items() if k not in volatile}
    assert got.column("moft_min").shape == (2,)
    assert got.results[0].ok


def test_an_invalid_variant_is_a_row_and_the_others_run(pg, quick):
    got = pg.sweep(quick, [{"bore.clearance": "-1 um"}, {"bore.clearance": "15 um"}])
    assert [r["status"] for r in got.rows] == ["invalid", "converged"]
    assert "bore.clearance" in got.rows[0]["reason"]
    assert got.results[0] is None and got.results[1].ok
    table = got.table()
    assert list(table["status"]) == ["invalid", "converged"]


def test_bad_sweep_arguments(pg, quick, tmp_path):
    with pytest.raises(pg.InputError, match="jobs"):
        pg.sweep(quick, [{}], jobs=0)
    with pytest.raises(pg.InputError, match=r"variants\[1\]"):
        pg.sweep(quick, [{}, "bore.clearance=1 um"])
    with pytest.raises(pg.InputError, match="index.json"):
        pg.read_sweep(tmp_path)


def test_study_table_script_reads_a_sweep_folder(cli_sweep):
    # scripts/study_table.py makes the tables of docs/results-studies.md and
    # docs/results-ehd.md from a sweep folder. It named the time-series columns of before
    # the output table's renames (ecc_x_com, leakage_poiseuille) and failed on every folder
    # since, unnoticed until 2026-12-25: one row per case, every cell filled.
    r = subprocess.run([sys.executable, f"{SOURCE}/scripts/study_table.py", str(cli_sweep)],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 4  # header, rule, two cases
    for line in lines[2:]:
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        assert len(cells) == 15 and cells[1] == "converged", line
        assert all(cells), line
        float(cells[3])  # mean |e| in pumping [µm]
        float(cells[13])  # total leakage [mL/min]
