"""The output quantities, run statuses and exit codes of pistongap, read from outputs.json
(written by ``pistongap output-reference --json`` from the C++ output table, docs/outputs.md).
The package names quantities through ``q(name)``, which fails at import time for a name the
table does not have, so that a renamed quantity cannot go unnoticed."""

import json
import os

_TABLE = os.path.join(os.path.dirname(os.path.dirname(__file__)), "outputs.json")
with open(_TABLE, encoding="utf-8") as _f:
    _SCHEMA = json.load(_f)

QUANTITIES = {entry["name"]: entry for entry in _SCHEMA["quantities"]}
TIMESERIES = tuple(e["name"] for e in _SCHEMA["quantities"] if "timeseries" in e["uses"])
EXIT_CODES = dict(_SCHEMA["exit_codes"])
EXIT_INVALID_INPUT = EXIT_CODES["invalid_input"]
RUN_STATUSES = tuple(_SCHEMA["run_statuses"])
CONVERGED = "converged"
PERIODIC_UNSTABLE = "periodic unstable"
# The statuses of a run that ended on a periodic orbit (its figures are those of a revolution).
PERIODIC = (CONVERGED, PERIODIC_UNSTABLE)
if CONVERGED not in RUN_STATUSES:
    raise ImportError("outputs.json: no run status 'converged'")


def q(name):
    """The name of an output quantity, checked against the table."""
    if name not in QUANTITIES:
        raise KeyError(f"{name!r} is not a pistongap output quantity (docs/outputs.md)")
    return name


def unit(name):
    """The SI unit of a quantity."""
    return QUANTITIES[q(name)]["unit"]


def index_key(name, statistic):
    """The sweep-index key of a quantity's statistic, checked against the table."""
    if f"index_{statistic}" not in QUANTITIES[q(name)]["uses"]:
        raise KeyError(f"the sweep index has no {statistic} of {name!r} (docs/outputs.md)")
    return f"{name}_{statistic}"
