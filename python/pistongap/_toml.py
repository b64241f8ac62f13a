"""Python values as TOML text: case dicts, overrides and poses go to the C++ parser as the
text a user would have written, so that they are validated exactly as files are."""

import math


def value(v):
    """One value as a TOML literal: strings quoted ("8 mm"), numbers, booleans, lists."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return repr(v)
    if isinstance(v, str):
        out = '"'
        for ch in v:
            if ch in ('"', "\\"):
                out += "\\" + ch
            elif ch == "\n":
                out += "\\n"
            elif ord(ch) < 0x20:
                out += "\\u%04x" % ord(ch)
            else:
                out += ch
        return out + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value(x) for x in v) + "]"
    if hasattr(v, "tolist"):  # a numpy scalar or array
        return value(v.tolist())
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a case value (use a string with "
                    f"its unit, e.g. \"8 mm\", a number, a bool or a list)")


def flatten(d, prefix=""):
    """A nested dict ({"bore": {"clearance": "15 um"}}) or a flat one ({"bore.clearance":
    ...}), or a mix, as {dotted key: value}."""
    out = {}
    for k, v in d.items():
        if not isinstance(k, str):
            raise TypeError(f"case keys are strings, not {type(k).__name__} {k!r}")
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def document(d):
    """TOML text of a (nested or dotted) dict: one [section] per first component."""
    sections = {}
    for key, v in flatten(d).items():
        section, _, name = key.partition(".")
        if not name:
            from .errors import InputError  # noqa: PLC0415
            raise InputError(f"{key}: a case key is SECTION.NAME, e.g. bore.clearance")
        sections.setdefault(section, []).append((name, v))
    lines = []
    for section, items in sections.items():
        lines.append(f"[{section}]")
        lines += [f"{name} = {value(v)}" for name, v in items]
    return "\n".join(lines) + "\n"


def overrides(d):
    """--set strings ("KEY=VALUE") of an overrides dict; None removes a key."""
    return [f"{k}=" if v is None else f"{k}={value(v)}" for k, v in flatten(d).items()]
