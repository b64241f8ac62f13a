"""The exceptions of pistongap (docs/python.md, "Errors").

Every error of the C++ library arrives as one of these: bad input (a case, an override, a
pose, a folder) as :class:`InputError`, a computation that cannot go on as
:class:`SolverError`. Both carry the whole message the command line would print.
"""

import re

# The sections of a case file, a pose and a sweep: a dotted name that starts with one of
# these is a key (the file names in a message, "zhao2021_baseline.toml", are not).
_SECTIONS = ("case", "piston", "bore", "pump", "fluid", "surfaces", "chamber", "film",
             "dynamics", "periodic", "output", "elastic", "pose", "sweep")
_KEY = re.compile(r"\b((?:%s)\.[a-z0-9_]+(?:\.[a-z0-9_]+)*)(?=[,:\s]|$)" % "|".join(_SECTIONS))


class Error(Exception):
    """Base class of pistongap's errors."""


class InputError(Error, ValueError):
    """Invalid input: a case key, an override, a pose, a table or a folder.

    ``problems`` lists ``(key, reason)`` pairs, one per problem the message reports (the key
    is ``""`` where a problem names none); ``keys`` lists the keys named.
    """

    def __init__(self, message):
        super().__init__(message)
        self.message = message
        lines = [l.strip() for l in message.splitlines()]
        body = lines[1:] if len(lines) > 1 else lines
        self.problems = []
        for line in body:
            keys = _KEY.findall(line)
            if keys:
                last = keys[-1]
                reason = line[line.rfind(last) + len(last):].lstrip(":, ").strip()
                for k in keys:
                    self.problems.append((k, reason))
            elif line:
                self.problems.append(("", line))
        self.keys = list(dict.fromkeys(k for k, _ in self.problems if k))


class SolverError(Error, RuntimeError):
    """A computation that could not go on (an integrator failure, a full disk, ...)."""
