"""One film solve: the gap of a case at one piston pose."""

import json
import os

from . import _core, _toml
from .errors import InputError


class FilmSolution:
    """The loads and fields of one film solve.

    ``results``: {quantity: SI value} (forces, moments, friction, leakage, power loss, MOFT,
    ... exactly the ``results`` of ``pistongap film``'s results.json), ``units`` their units,
    ``state`` the film state solved (edges, velocities, chamber pressure, pose), ``solver``
    the solver's counts. ``fields``: numpy arrays on the unwrapped gap's nodes: ``theta``
    [n_theta] (rad), ``zeta`` [n_rows] (m, from the piston COM, positive toward the chamber,
    docs/model.md §1), and ``h``, ``p``,
    ``p_contact``, ``cavitated`` (and with elastic bodies ``delta_bore``, ``delta_piston``)
    of shape [n_rows, n_theta] in SI.
    """

    def __init__(self, results_json, fields):
        self.json = json.loads(results_json)
        self.results = self.json["results"]
        self.units = self.json["units"]
        self.state = self.json["state"]
        self.solver = self.json["solver"]
        self.fields = fields

    @property
    def theta(self):
        return self.fields["theta"]

    @property
    def zeta(self):
        return self.fields["zeta"]

    def __getitem__(self, name):
        """A result (``sol["moft"]``) or a field (``sol["p"]``)."""
        if name in self.results:
            return self.results[name]
        if name in self.fields:
            return self.fields[name]
        raise KeyError(f"{name!r} is neither a film result nor a field "
                       f"(results: {', '.join(self.results)}; fields: {', '.join(self.fields)})")

    def __repr__(self):
        r = self.results
        return (f"FilmSolution(moft={r.get('moft', float('nan')):.4g} m, "
                f"force_x={r.get('force_x', float('nan')):.4g} N, "
                f"force_y={r.get('force_y', float('nan')):.4g} N)")


def pose_toml(pose):
    """A pose dict ({"shaft_angle": "30 deg", "eccentricity_x": "2 um", ...}, the keys of a
    pose file's [pose] table, values with their units) as TOML text."""
    if not isinstance(pose, dict):
        raise InputError(f"pose: a dict of pose keys or a pose file's path, not "
                         f"{type(pose).__name__}")
    flat = {k if k.startswith("pose.") else f"pose.{k}": v for k, v in _toml.flatten(pose).items()}
    return _toml.document(flat)


def solve_film(case, pose):
    """Solves the gap of ``case`` at ``pose`` (a dict of [pose] keys with units, or the path
    of a pose file as ``pistongap film`` reads): returns a :class:`FilmSolution`. The pose
    is checked as the CLI checks it (edges on the piston, the piston inside the bore)."""
    if isinstance(pose, (str, os.PathLike)):
        path = os.fspath(pose)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise InputError(f"cannot open pose file {path}: {e.strerror}") from None
        name = path
    else:
        text, name = pose_toml(pose), "<pose dict>"
    results, fields = _core.solve_film(case._handle, text, name)
    return FilmSolution(results, fields)
