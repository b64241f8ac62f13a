"""The one error type of the plotting package: bad input, named precisely."""

from ..errors import InputError


class PlotInputError(InputError):
    """A run folder or one of its files is missing or malformed. The message names the
    file (and line or key) and the reason; the CLI maps it to exit code 3."""
