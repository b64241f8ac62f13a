"""Cases from Python: loading, overrides with units, resolved values, derived quantities,
and every error path raising pistongap.InputError with the key and the reason."""

import os
import re

import pytest

from conftest import BASELINE, QUICK_SET, SOURCE, cli, sets


def test_import_and_version(pg):
    r = cli("--version")
    assert pg.__version__ in r.stdout
    assert issubclass(pg.InputError, ValueError)
    assert issubclass(pg.SolverError, RuntimeError)


def test_resolved_values_are_si_with_display_and_origin(baseline):
    v = baseline.values()
    assert v["piston.radius"]["value"] == pytest.approx(8e-3, rel=0, abs=0)  # exact: 8 mm
    assert v["piston.radius"]["unit"] == "m"
    assert v["piston.radius"]["display"] == "8 mm"
    assert v["piston.radius"]["origin"] == "file"
    assert v["dynamics.model"]["value"] in ("dynamic", "quasistatic")
    assert baseline["bore.clearance"] == 1.5e-05
    assert baseline.name == "zhao2021_baseline"


def test_derived_quantities_match_pistongap_check(baseline):
    d = baseline.derived()
    # The numbers `pistongap check` prints, to its digits.
    out = cli("check", BASELINE).stdout
    assert "stroke L_stroke                    17.00 mm" in out
    assert f"{d['stroke'][0] * 1e3:.2f}" == "17.00" and d["stroke"][1] == "m"
    assert f"{d['cylinder_length_ratio'][0]:.3f}" == "2.117"
    for label, text in baseline.derived_table():
        assert re.search(re.escape(label) + r"\s+" + re.escape(text), out), label


def _body(toml):
    return [l for l in toml.splitlines() if not l.startswith("#")]


def test_overrides_with_units_and_removal(baseline, tmp_path):
    c = baseline.with_overrides({"bore.clearance": "10 um", "chamber.high_pressure": "24 MPa"})
    assert c["bore.clearance"] == pytest.approx(1e-5, rel=1e-15)
    assert c["chamber.high_pressure"] == pytest.approx(24e6, rel=1e-15)
    assert c.values()["bore.clearance"]["origin"] == "override"
    assert c.overrides == ['bore.clearance="10 um"', 'chamber.high_pressure="24 MPa"']
    # The same as the CLI's --set: the resolved cases are identical.
    resolved = tmp_path / "resolved.toml"
    cli("check", BASELINE, "--set", "bore.clearance=10 um", "--set",
        "chamber.high_pressure=24 MPa", "--resolved", str(resolved))
    assert _body(c.toml()) == _body(resolved.read_text())
    # None removes a key: its default applies again.
    d = c.with_overrides({"bore.clearance": "15 um", "output.sample_interval": None})
    assert d.values()["output.sample_interval"]["origin"] == "default"
    assert baseline.with_overrides({}).hash() == baseline.hash()


def test_from_dict_equals_the_file(pg, baseline):
    import tomllib  # noqa: PLC0415
    with open(BASELINE, "rb") as f:
        nested = tomllib.load(f)
    c = pg.Case.from_dict(nested, base_dir=os.path.join(SOURCE, "cases"))
    assert c.hash() == baseline.hash()
    flat = {f"{s}.{k}": v for s, table in nested.items() for k, v in table.items()}
    assert pg.Case.from_dict(flat, base_dir=os.path.join(SOURCE, "cases")).hash() == \
        baseline.hash()
    assert pg.Case.from_toml(baseline.toml()).hash() == baseline.hash()


def test_to_si_and_schema(pg):
    assert pg.to_si("10 um") == (pytest.approx(1e-5, rel=1e-15), "m")
    assert pg.to_si("1500 rpm")[1] == "rad/s"
    keys = {f["key"]: f for f in pg.case_schema()}
    assert keys["bore.clearance"]["si_unit"] == "m" and keys["bore.clearance"]["required"]
    with pytest.raises(pg.InputError, match="10 furlongs"):
        pg.to_si("10 furlongs")


@pytest.mark.parametrize("overrides, key, reason", [
    ({"bore.foo": 3}, "bore.foo", "unknown key"),
    ({"bore.clearnce": "10 um"}, "bore.clearnce", "bore.clearance"),     # the nearest key
    ({"piston.radius": 3}, "piston.radius", "has no unit"),
    ({"piston.radius": "3 s"}, "piston.radius", "length"),               # wrong unit
    ({"bore.clearance": "-5 um"}, "bore.clearance", "out of range"),     # negative clearance
    ({"dynamics.model": "fast"}, "dynamics.model", "fast"),
    ({"film.elements_axial": "many"}, "film.elements_axial", ""),
    ({"bore.block_position": "70 mm"}, "bore.block_position", "leaves the bore"),
])
def test_bad_overrides_raise_input_error_naming_the_key(pg, baseline, overrides, key, reason):
    with pytest.raises(pg.InputError) as e:
        baseline.with_overrides(overrides)
    msg = str(e.value)
    assert key in msg and reason in msg
    if "." in key and not key.endswith("."):
        assert key in e.value.keys
    # The CLI says the same and exits 3.
    r = cli("check", BASELINE, *sets(f"{k}={pg._toml.value(v)}" for k, v in overrides.items()),
            check=False)
    assert r.returncode == 3
    assert msg in r.stderr


def test_several_problems_are_all_listed(pg, baseline):
    with pytest.raises(pg.InputError) as e:
        baseline.with_overrides({"bore.foo": 1, "piston.radius": 3, "bore.clearance": "-5 um"})
    assert set(e.value.keys) == {"bore.foo", "piston.radius", "bore.clearance"}
    assert len(e.value.problems) == 3


def test_missing_file_and_malformed_toml(pg, tmp_path):
    with pytest.raises(pg.InputError, match="nonexistent.toml"):
        pg.load_case(tmp_path / "nonexistent.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[piston\nradius = 8 mm\n")
    with pytest.raises(pg.InputError, match="bad.toml"):
        pg.load_case(bad)
    with pytest.raises(pg.InputError, match="SECTION.NAME"):
        pg.Case.from_dict({"clearance": "10 um"})
    with pytest.raises(TypeError, match="object"):
        pg.Case.from_dict({"bore": {"clearance": object()}})


def test_quick_case_is_what_the_tests_use(quick):
    assert quick.overrides == QUICK_SET
