"""Cases: loading, overrides, validation, resolved values and derived quantities."""

import os

from . import _core, _toml


class Case:
    """A validated, immutable pump case (docs/case-reference.md).

    Make one with :func:`load_case` (a case file) or :meth:`Case.from_dict`; derive variants
    with :meth:`with_overrides`. Every check of ``pistongap check`` has run when the object
    exists: bad input raises :class:`pistongap.InputError` naming the key and the reason.
    """

    def __init__(self, handle, origin, overrides):
        self._handle = handle
        self._origin = origin          # ("file", path) or ("text", text, source, base_dir)
        self._overrides = tuple(overrides)

    # -- construction ------------------------------------------------------------------
    @classmethod
    def from_file(cls, path, overrides=None):
        """The case file at ``path`` with ``overrides`` applied (see :meth:`with_overrides`)."""
        sets = _toml.overrides(overrides or {})
        return cls(_core.load_case_file(os.fspath(path), sets), ("file", os.fspath(path)), sets)

    @classmethod
    def from_dict(cls, values, overrides=None, base_dir=None, name="<dict>"):
        """A case from a dict, nested by section (``{"bore": {"clearance": "15 um"}}``) or
        with dotted keys (``{"bore.clearance": "15 um"}``): the same keys and values as a
        case file, quantities as strings with their unit. Relative paths (a chamber table)
        resolve against ``base_dir`` (default: the working directory)."""
        text = _toml.document(values)
        base = os.fspath(base_dir) if base_dir is not None else os.getcwd()
        sets = _toml.overrides(overrides or {})
        return cls(_core.load_case_text(text, name, base, sets), ("text", text, name, base), sets)

    @classmethod
    def from_toml(cls, text, overrides=None, base_dir=None, name="<toml>"):
        """A case from TOML text (a case file's content)."""
        base = os.fspath(base_dir) if base_dir is not None else os.getcwd()
        sets = _toml.overrides(overrides or {})
        return cls(_core.load_case_text(text, name, base, sets), ("text", text, name, base), sets)

    def with_overrides(self, overrides):
        """A new case: this one's source with its overrides, then ``overrides`` (a dict of
        dotted key -> value, e.g. ``{"bore.clearance": "10 um", "dynamics.model":
        "quasistatic"}``; ``None`` removes a key, so that its default applies)."""
        sets = list(self._overrides) + _toml.overrides(overrides)
        if self._origin[0] == "file":
            return Case(_core.load_case_file(self._origin[1], sets), self._origin, sets)
        _, text, name, base = self._origin
        return Case(_core.load_case_text(text, name, base, sets), self._origin, sets)

    # -- inspection --------------------------------------------------------------------
    @property
    def name(self):
        """case.name (the default result folder's name)."""
        return self._handle.name

    @property
    def source(self):
        """The case file (or the name given to a dict or TOML case)."""
        return self._handle.source

    @property
    def overrides(self):
        """The overrides applied, as ``pistongap --set`` strings."""
        return list(self._overrides)

    def values(self):
        """Every resolved key: ``{key: {"value", "unit", "display", "origin"}}`` with the
        value in SI (``unit``), its display text in the case file's unit, and where it came
        from ("file", "override", "default" or "derived")."""
        return self._handle.values()

    def __getitem__(self, key):
        """The SI value of a resolved key: ``case["bore.clearance"]`` -> 1.5e-05."""
        values = self._handle.values()
        if key not in values:
            from .errors import InputError  # noqa: PLC0415
            raise InputError(f"{key}: not a key of this case (docs/case-reference.md)")
        return values[key]["value"]

    def derived(self):
        """The derived quantities of ``pistongap check``: ``{name: (value, SI unit)}``
        (stroke, min_overlap, cylinder_length_ratio, gap_length_min, ...)."""
        out = {}
        for _label, _text, values in self._handle.derived():
            for key, value, unit in values:
                out[key] = (value, unit)
        return out

    def derived_table(self):
        """The derived quantities as ``pistongap check`` prints them: (label, text) pairs."""
        return [(label, text) for label, text, _ in self._handle.derived()]

    def toml(self):
        """The resolved case as TOML (what a result folder's case.resolved.toml holds)."""
        return self._handle.toml()

    def hash(self):
        """The fingerprint of the resolved case (summary.json's case_hash)."""
        return self._handle.hash()

    def __repr__(self):
        return f"Case({self.name!r}, source={self.source!r}, overrides={list(self._overrides)!r})"


def load_case(path, overrides=None):
    """Loads and validates a case file; ``overrides`` as in :meth:`Case.with_overrides`."""
    return Case.from_file(path, overrides)


def case_schema():
    """Every case key: ``key``, display ``unit``, ``si_unit``, ``required``, ``default``,
    ``example``, ``choices`` and ``doc`` (the source of docs/case-reference.md)."""
    return _core.case_schema()


def to_si(text):
    """A quantity with its unit in SI: ``to_si("10 um")`` -> ``(1e-05, "m")``."""
    value, unit, _has_unit = _core.parse_quantity(text)
    return value, unit
