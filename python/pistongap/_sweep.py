"""Sweeps from Python: many variants of a case, run side by side in threads."""

import concurrent.futures
import itertools
import json
import os
import threading
import time

import numpy as np

from . import _core
from ._run import PERIODIC_STATUSES, run
from .errors import InputError


def grid(**axes):
    """The Cartesian product of value lists as override dicts, keys with '__' for '.':
    ``grid(bore__clearance=["10 um", "15 um"], chamber__high_pressure=["8 MPa", "16 MPa"])``;
    or pass a dict: ``grid(**{"bore.clearance": [...]})``."""
    keys = [k.replace("__", ".") for k in axes]
    return [dict(zip(keys, values)) for values in itertools.product(*axes.values())]


def _row_from_summary(summary):
    """The index columns of a run's summary (study::index_row_from_summary, the same as
    ``pistongap sweep``'s index.json rows), statistics flattened into the row."""
    row = json.loads(_core.index_row(json.dumps(summary)))
    row.update(row.pop("statistics", {}))
    return row


class SweepResult:
    """The rows of a sweep, one per variant: ``id``, the overridden keys, ``status``,
    ``reason``, ``revolutions``, ``mean_leakage_m3_s``, ``mean_friction_power_W``,
    ``mixed_lubrication_intervals_deg``, ``stability``, ``largest_multiplier``,
    ``whirl_frequency_ratio``, every index statistic (``<quantity>_<min|mean|max>``, names
    from the output table) and ``wall_time_s``; the same columns as a sweep folder's
    index.json. ``results`` holds each variant's :class:`Result` (None where the variant was
    invalid, or not run because the sweep was interrupted)."""

    def __init__(self, rows, results=None, interrupted=False):
        self.rows = rows
        self.results = results if results is not None else [None] * len(rows)
        self.interrupted = interrupted

    def column(self, name):
        """One column as a numpy array (numbers; None becomes NaN) or a list (text)."""
        values = [row.get(name) for row in self.rows]
        if all(v is None or isinstance(v, (int, float)) for v in values):
            return np.array([np.nan if v is None else v for v in values], dtype=float)
        return values

    def table(self):
        """The rows as a pandas DataFrame when pandas is present, else {column: array}."""
        try:
            import pandas as pd  # noqa: PLC0415
        except ImportError:
            names = list(dict.fromkeys(k for row in self.rows for k in row))
            return {n: self.column(n) for n in names}
        return pd.DataFrame(self.rows)

    def __len__(self):
        return len(self.rows)

    def __repr__(self):
        ok = sum(1 for r in self.rows if r.get("status") in PERIODIC_STATUSES)
        return f"SweepResult({len(self.rows)} variants, {ok} periodic" + \
            (", interrupted)" if self.interrupted else ")")


def sweep(case, variants, jobs=1, progress=None, out=None, overwrite=False):
    """Runs ``case`` once per override dict in ``variants`` (see :func:`grid`), ``jobs``
    at a time in threads (the GIL is released while each computes), and returns a
    :class:`SweepResult` in the order of ``variants``. An invalid variant is a row with
    status "invalid" and the reason; the others run. ``progress(done, total, row)`` is
    called as each variant ends. With ``out``, each variant's result folder is
    ``out/case_<id>``. Ctrl-C stops the running variants (their rows say "interrupted"),
    starts no more, and returns what finished with ``interrupted`` set."""
    variants = list(variants)
    if jobs < 1:
        raise InputError(f"jobs: {jobs}: at least 1")
    for i, v in enumerate(variants):
        if not isinstance(v, dict):
            raise InputError(f"variants[{i}]: an override dict, not {type(v).__name__}")
    width = max(4, len(str(len(variants) - 1)))
    stop_event = threading.Event()
    rows = [None] * len(variants)
    results = [None] * len(variants)

    def one(i):
        ident = f"{i:0{width}d}"
        base = {"id": ident}
        base.update({k: v for k, v in variants[i].items()})
        if stop_event.is_set():
            return i, None
        t0 = time.monotonic()
        folder = os.path.join(os.fspath(out), f"case_{ident}") if out else None
        try:
            c = case.with_overrides(variants[i])
            r = run(c, out=folder, overwrite=overwrite,
                    stop=lambda: "the sweep was interrupted" if stop_event.is_set() else "")
        except InputError as e:
            return i, dict(base, status="invalid", reason=str(e), wall_time_s=0.0)
        results[i] = r
        row = dict(base, status=r.status, reason=r.failure)
        row.update(_row_from_summary(r.summary))
        row["wall_time_s"] = time.monotonic() - t0
        return i, row

    interrupted = False
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
    try:
        futures = [pool.submit(one, i) for i in range(len(variants))]
        done = 0
        for f in concurrent.futures.as_completed(futures):
            i, row = f.result()
            rows[i] = row
            done += 1
            if progress is not None and row is not None:
                progress(done, len(variants), row)
    except KeyboardInterrupt:
        interrupted = True
        stop_event.set()
        for f in futures:
            f.cancel()
        for f in futures:
            if not f.cancelled():
                i, row = f.result()
                rows[i] = row
    finally:
        pool.shutdown(wait=True)
    kept = [k for k, row in enumerate(rows) if row is not None]
    return SweepResult([rows[k] for k in kept], [results[k] for k in kept],
                       interrupted=interrupted or any(r.get("status") == "interrupted"
                                                      for r in rows if r))


def read_sweep(path):
    """A sweep folder written by ``pistongap sweep`` (its index.json) as a
    :class:`SweepResult` (rows with statistics flattened; no in-memory results)."""
    index_path = os.path.join(os.fspath(path), "index.json")
    try:
        with open(index_path, encoding="utf-8") as f:
            index = json.load(f)
    except OSError as e:
        raise InputError(f"{index_path}: cannot read the sweep index: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{index_path}: not JSON: {e}") from None
    if not isinstance(index, dict) or not isinstance(index.get("rows"), list):
        raise InputError(f"{index_path}: not a pistongap sweep index (no 'rows' list)")
    rows = []
    for row in index["rows"]:
        row = dict(row)
        row.update(row.pop("statistics", {}))
        rows.append(row)
    return SweepResult(rows)
