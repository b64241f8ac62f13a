"""pistongap from Python: cases, film solves, whole runs and sweeps over the C++ library,
results as numpy arrays (docs/python.md).

    import pistongap as pg
    case = pg.load_case("cases/zhao2021_baseline.toml", {"bore.clearance": "10 um"})
    sol = pg.solve_film(case, {"shaft_angle": "30 deg", "eccentricity_y": "5 um"})
    result = pg.run(case, progress=True)
    result["moft"], result.summary["mean_leakage"]

The plotting subpackage :mod:`pistongap.plot` (figures and reports of result folders, what
``pistongap plot`` runs) needs only numpy and matplotlib; the rest needs the compiled module
``pistongap._core`` (built by CMake into build/<preset>/python, or installed).
"""

from .errors import Error, InputError, SolverError

try:
    from . import _core
except ImportError as _e:  # the source tree, or a build without the module
    _core = None
    _core_error = _e

if _core is not None:
    from ._case import Case, case_schema, load_case, to_si
    from ._film import FilmSolution, solve_film
    from ._run import PERIODIC_STATUSES, Result, quantities, read_result, run
    from ._sweep import SweepResult, grid, read_sweep, sweep

    __version__ = _core.version
    __commit__ = _core.commit
else:
    def __getattr__(name):
        if name.startswith("__"):
            raise AttributeError(name)
        raise ImportError(
            f"pistongap.{name} needs the compiled module pistongap._core, which this package "
            f"({__path__[0]}) does not have: build it (bash scripts/build.sh) and use "
            f"PYTHONPATH=build/release/python, or install (docs/python.md); "
            f"the import said: {_core_error}")

__all__ = [
    "Case", "Error", "FilmSolution", "InputError", "PERIODIC_STATUSES", "Result", "SolverError",
    "SweepResult", "case_schema", "grid", "load_case", "quantities", "read_result",
    "read_sweep", "run", "solve_film", "sweep", "to_si",
]
