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
        """The field snapshot `label` ("0deg", …, "min_moft"), or None if this run did not
        write it. Only the snapshots listed in summary.json belong to the run: a file of
        another run left in snapshots/ is never drawn."""
        return self.snapshots.get(label)


def _listed_snapshots(summary, path):
    """(label, shaft angle) of each snapshot listed in summary.json. An entry with an
    "error" is a snapshot whose film solve failed: it has no files and is not drawn."""
    listed = summary.get("snapshots", [])
    if not isinstance(listed, list):
        raise PlotInputError(f"{path}: 'snapshots' is not a list")
    out = []
    for s in listed:
        if not isinstance(s, dict) or not isinstance(s.get("label"), str):
            raise PlotInputError(f"{path}: a 'snapshots' entry has no label")
        if "error" in s:
            continue
        angle = s.get("shaft_angle_deg", math.nan)
        if not isinstance(angle, (int, float)):
            raise PlotInputError(f"{path}: snapshot {s['label']}: shaft_angle_deg is not a number")
        out.append((s["label"], float(angle)))
    return out


def _reject_constant(name):
    raise ValueError(f"{name} is not a number a pistongap result may hold")


def read_json(path):
    """A JSON result file; NaN and infinities are refused (no pistongap result holds them)."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f, parse_constant=_reject_constant)
    except FileNotFoundError:
        raise PlotInputError(f"{path}: missing (not a pistongap run folder?)") from None
    except json.JSONDecodeError as e:
        raise PlotInputError(f"{path}: malformed JSON at line {e.lineno}: {e.msg}") from None
    except ValueError as e:  # _reject_constant, or bytes that are not UTF-8
        raise PlotInputError(f"{path}: {e}") from None
    except OSError as e:  # a directory in its place, no permission, an I/O error
        raise PlotInputError(f"{path}: cannot read: {e.strerror or e}") from None


def read_table(path, required=()):
    """A pistongap CSV: a header of "name [unit]" cells, then numeric rows.
    Returns ({name: array}, {name: unit})."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise PlotInputError(f"{path}: missing") from None
    except UnicodeDecodeError as e:
        raise PlotInputError(f"{path}: not a text table (byte {e.start} is not UTF-8)") from None
    except csv.Error as e:
        raise PlotInputError(f"{path}: not a CSV table ({e})") from None
    except OSError as e:  # a directory in its place, no permission, an I/O error
        raise PlotInputError(f"{path}: cannot read: {e.strerror or e}") from None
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
    summary = read_json(os.path.join(path, "summary.json"))
    if not isinstance(summary, dict) or "status" not in summary:
        raise PlotInputError(f"{os.path.join(path, 'summary.json')}: not a pistongap run summary "
                             "(no 'status' key)")
    columns, units = read_table(os.path.join(path, "timeseries.csv"), REQUIRED_COLUMNS)
    # Every snapshot the summary lists is read now, before any figure is drawn: a damaged
    # one is an error with nothing written.
    snapshots = {}
    for label, angle in _listed_snapshots(summary, os.path.join(path, "summary.json")):
        snap_path = os.path.join(path, "snapshots", f"film_{label}.csv")
        if not os.path.exists(snap_path):
            raise PlotInputError(f"{snap_path}: missing (listed in summary.json)")
        snapshots[label] = read_snapshot(snap_path, label, angle)
    return Run(path, summary, columns, units, snapshots)
