"""Reading a run folder written by ``pistongap run`` (docs/user-guide.md, "Outputs")."""

import csv
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from .errors import PlotInputError
from .outputs import TIMESERIES

# Every time-series column of the output table (outputs.json); a timeseries.csv without one
# of them is malformed (or from another version of pistongap).
REQUIRED_COLUMNS = TIMESERIES


@dataclass
class Snapshot:
    label: str
    shaft_angle_deg: float
    theta: np.ndarray        # [n_theta] rad
    zeta: np.ndarray         # [n_rows] m
    fields: dict = field(default_factory=dict)  # name -> [n_rows, n_theta]


@dataclass
class Run:
    path: str
    summary: dict
    columns: dict            # name -> np.ndarray (SI)
    units: dict              # name -> unit string
    snapshots: dict          # label -> Snapshot (loaded lazily by snapshot())

    @property
    def name(self):
        return self.summary.get("case_name") or os.path.basename(os.path.normpath(self.path))

    def geometry(self, key, default=None):
        return self.summary.get("case_si", {}).get(key, default)

    def snapshot(self, label):
        """The field snapshot `label` ("0deg", …, "min_moft"), or None if not written."""
        if label in self.snapshots:
            return self.snapshots[label]
        path = os.path.join(self.path, "snapshots", f"film_{label}.csv")
        if not os.path.exists(path):
            self.snapshots[label] = None
            return None
        angle = math.nan
        for s in self.summary.get("snapshots", []):
            if s.get("label") == label:
                angle = float(s.get("shaft_angle_deg", math.nan))
        self.snapshots[label] = read_snapshot(path, label, angle)
        return self.snapshots[label]


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise PlotInputError(f"{path}: missing (not a pistongap run folder?)") from None
    except json.JSONDecodeError as e:
        raise PlotInputError(f"{path}: malformed JSON at line {e.lineno}: {e.msg}") from None


def read_table(path, required=()):
    """A pistongap CSV: a header of "name [unit]" cells, then numeric rows.
    Returns ({name: array}, {name: unit})."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise PlotInputError(f"{path}: missing") from None
    if not rows:
        raise PlotInputError(f"{path}: empty (no header row)")
    names, units = [], {}
    for i, cell in enumerate(rows[0]):
        cell = cell.strip()
        if not cell.endswith("]") or " [" not in cell:
            raise PlotInputError(
                f"{path}: header cell {i + 1} '{cell}' is not of the form 'name [unit]'")
        name, unit = cell[:-1].split(" [", 1)
        names.append(name)
        units[name] = unit
    missing = [c for c in required if c not in units]
    if missing:
        raise PlotInputError(f"{path}: missing column(s) {', '.join(missing)}")
    data = []
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(names):
            raise PlotInputError(
                f"{path}: line {line} has {len(row)} values, the header has {len(names)}")
        try:
            data.append([float(v) for v in row])
        except ValueError as e:
            raise PlotInputError(f"{path}: line {line}: {e}") from None
    if not data:
        raise PlotInputError(f"{path}: no data rows")
    arr = np.array(data)
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0][0]) + 2
        raise PlotInputError(f"{path}: line {bad} holds a non-finite value")
    return {n: arr[:, i] for i, n in enumerate(names)}, units


def read_snapshot(path, label, angle_deg):
    cols, _ = read_table(path, required=("theta", "zeta", "h", "p", "p_contact", "p_total"))
    theta = np.unique(cols["theta"])
    zeta = np.unique(cols["zeta"])
    n_t, n_z = len(theta), len(zeta)
    if n_t * n_z != len(cols["theta"]):
        raise PlotInputError(
            f"{path}: {len(cols['theta'])} rows do not form a {n_z} × {n_t} (ζ × θ) grid")
    order = np.lexsort((cols["theta"], cols["zeta"]))  # row-major in ζ
    snap = Snapshot(label, angle_deg, theta, zeta)
    for name in ("h", "p", "p_contact", "p_total", "cavitated"):
        if name in cols:
            snap.fields[name] = cols[name][order].reshape(n_z, n_t)
    return snap


def load_run(path):
    """Reads summary.json and timeseries.csv of a run folder; raises PlotInputError."""
    if not os.path.isdir(path):
        raise PlotInputError(f"{path}: no such folder")
    summary = _read_json(os.path.join(path, "summary.json"))
    if not isinstance(summary, dict) or "status" not in summary:
        raise PlotInputError(f"{os.path.join(path, 'summary.json')}: not a pistongap run summary "
                             "(no 'status' key)")
    columns, units = read_table(os.path.join(path, "timeseries.csv"), REQUIRED_COLUMNS)
    return Run(path, summary, columns, units, {})
