"""Whole runs: revolutions until the motion is periodic, as ``pistongap run``."""

import json
import os
import sys

import numpy as np

from . import _core
from ._film import FilmSolution
from .errors import InputError, SolverError

# The statuses of a run that ended on a periodic orbit (docs/outputs.md).
PERIODIC_STATUSES = ("converged", "periodic unstable")


def quantities():
    """The output table (docs/outputs.md), the one source of names and units:
    ``{name: {"unit", "description", "uses"}}`` in time-series column order."""
    return {name: {"unit": unit, "description": doc, "uses": list(uses)}
            for name, unit, doc, uses in _core.quantities()}


class Result:
    """A run's outcome: ``status`` ("converged", "periodic unstable", "not periodic",
    "interrupted" or "failed") and ``failure`` (why it stopped), ``revolutions``, the
    ``summary`` (summary.json as a dict), the time series of the last revolution as numpy
    arrays (``timeseries[name]``, SI, names from :func:`quantities`), and for a run made
    here the film fields of any sample (:meth:`snapshot`). A stopped run (Ctrl-C, a stop
    callback) keeps the samples it computed."""

    def __init__(self, summary, timeseries, handle=None, folder=None):
        self.summary = summary
        self.timeseries = timeseries
        self._handle = handle
        self.folder = folder

    @property
    def status(self):
        return self.summary["status"]

    @property
    def failure(self):
        return self.summary.get("failure", "")

    @property
    def revolutions(self):
        return self.summary.get("revolutions", 0)

    @property
    def ok(self):
        """The run ended on a periodic orbit (its time series is a whole revolution)."""
        return self.status in PERIODIC_STATUSES

    @property
    def interrupted(self):
        return self.status == "interrupted"

    @property
    def units(self):
        q = quantities()
        return {name: q[name]["unit"] for name in self.timeseries if name in q}

    def raise_for_status(self):
        """Raises :class:`pistongap.SolverError` unless the run ended on a periodic orbit."""
        if not self.ok:
            raise SolverError(f"run {self.status} after {self.revolutions} revolution(s): "
                              f"{self.failure}")
        return self

    def __getitem__(self, name):
        """A time series (``result["moft"]``) or a summary entry (``result["mean_leakage"]``:
        its SI value)."""
        if name in self.timeseries:
            return self.timeseries[name]
        entry = self.summary.get(name)
        if isinstance(entry, dict) and "value" in entry:
            return entry["value"]
        if entry is not None:
            return entry
        raise KeyError(f"{name!r} is neither a time series nor a summary entry")

    def dataframe(self):
        """The time series as a pandas DataFrame (python3-pandas), one column a quantity."""
        try:
            import pandas as pd  # noqa: PLC0415
        except ImportError as e:
            raise ImportError("Result.dataframe() needs pandas (apt-get install python3-pandas);"
                              " Result.timeseries holds the same as numpy arrays") from e
        return pd.DataFrame(self.timeseries)

    def snapshot(self, at="min_moft"):
        """The film solution at one sample of the kept revolution: ``at`` a shaft angle in
        degrees (the nearest sample), ``"min_moft"`` (the sample of least film thickness,
        as the result folder's snapshot) or a sample index (an int). Solved again from the
        recorded state, as the result folder's snapshots are. Only for runs made here; for
        a folder read back, see :meth:`snapshot_fields`."""
        if self._handle is None:
            raise InputError("snapshot: this result was read from a folder; use "
                             "snapshot_fields(label) for the snapshots the folder holds")
        n = len(self.timeseries.get("shaft_angle", ()))
        if n == 0:
            raise InputError("snapshot: the run kept no samples")
        if isinstance(at, str):
            if at != "min_moft":
                raise InputError(f"snapshot: {at!r}: give a shaft angle [deg], 'min_moft' or an "
                                 "index")
            k = int(np.argmin(self.timeseries["moft"]))
        elif isinstance(at, (int, np.integer)):
            k = int(at)
        else:
            angles = self.timeseries["shaft_angle"]
            d = np.abs((angles - float(at) + 180.0) % 360.0 - 180.0)
            k = int(np.argmin(d))
        results, fields = self._handle.snapshot(k)
        return FilmSolution(results, fields)

    def snapshot_fields(self, label):
        """The fields of a snapshot a result folder holds (label "30deg", "min_moft", ...,
        summary["snapshots"]): {"theta", "zeta", field name: [n_rows, n_theta]}."""
        if self.folder is None:
            raise InputError("snapshot_fields: this result has no folder (run with out=...)")
        from .plot import rundata  # noqa: PLC0415
        run = rundata.load_run(self.folder)
        snap = run.snapshot(label)
        if snap is None:
            listed = [s.get("label") for s in self.summary.get("snapshots", [])]
            raise InputError(f"snapshot_fields: {label!r}: the folder holds no such snapshot "
                             f"(it holds {', '.join(map(str, listed)) or 'none'})")
        out = {"theta": snap.theta, "zeta": snap.zeta}
        out.update(snap.fields)
        return out

    def __repr__(self):
        return (f"Result(status={self.status!r}, revolutions={self.revolutions}, "
                f"samples={len(self.timeseries.get('shaft_angle', ()))})")


def _progress_printer():
    last = {"rev": 0}

    def show(p):
        if p.message:
            print(p.message, file=sys.stderr, flush=True)
        if p.revolution != last["rev"]:
            if last["rev"] > 0:
                print(f"  revolution {last['rev']}: change {p.last_change:.3g}, "
                      f"{p.elapsed_s:.1f} s", file=sys.stderr, flush=True)
            last["rev"] = p.revolution
    return show


def run(case, progress=None, out=None, overwrite=False, stop=None):
    """Runs ``case`` until its motion is periodic (``pistongap run``) and returns a
    :class:`Result`.

    ``progress``: a callable given a ``Progress`` (revolution, max_revolutions,
    shaft_angle_deg, elapsed_s, last_change, coarse_start, message) at every sample, or
    ``True`` for a line a revolution on stderr. ``out``: a result folder to write, the same
    files as ``pistongap run --out`` (refused if it holds another result, unless
    ``overwrite``). ``stop``: a callable asked at every sample; a truthy return stops the
    run with status "interrupted" (a string return is the reason).

    The GIL is released while the run computes: other Python threads run meanwhile, and
    several runs can go side by side in threads. Ctrl-C (SIGINT, when the run is in the main
    thread) stops the run cleanly: it returns with status "interrupted" and the samples
    computed so far. A run that fails returns status "failed" with the reason; call
    :meth:`Result.raise_for_status` to turn both into an exception. An exception raised
    by a callback stops the run and is raised.
    """
    printing = progress is True
    if printing:
        progress = _progress_printer()
    if progress is not None and not callable(progress):
        raise InputError("progress: a callable, True or None")
    if stop is not None and not callable(stop):
        raise InputError("stop: a callable or None")
    command = f"pistongap.run({case.source!r}, overrides={case.overrides!r})  # Python API"
    handle = _core.run(case._handle, progress, stop, os.fspath(out) if out else "",
                       bool(overwrite), case.source, command, True)
    result = Result(json.loads(handle.summary), handle.columns(), handle, handle.folder or None)
    if printing:
        print(f"  {result.status} after {result.revolutions} revolution(s) in "
              f"{handle.wall_time_s:.1f} s" + (f": {result.failure}" if result.failure else ""),
              file=sys.stderr, flush=True)
    return result


def read_result(path):
    """A run folder written by ``pistongap run`` (or :func:`run` with ``out``) as a
    :class:`Result`: its summary and time series (timeseries.csv, 10 significant digits)."""
    from .plot import rundata  # noqa: PLC0415
    r = rundata.load_run(os.fspath(path))
    return Result(r.summary, dict(r.columns), None, os.fspath(path))
