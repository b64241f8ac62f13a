"""pistongap's figures and reports, read from run and sweep folders, or drawn from a
:class:`pistongap.Result` made in Python.

Run as ``/usr/bin/python3 -m pistongap.plot DIR`` (``pistongap plot DIR`` does this). Uses
Debian's python3-matplotlib and python3-numpy only (not the compiled module).

From Python::

    import pistongap as pg, pistongap.plot
    from pistongap.plot import figures
    result = pg.run(pg.load_case("cases/zhao2021_baseline.toml"))
    pistongap.plot.plot_result(result, "figures")          # every run figure
    run = pistongap.plot.run_data(result)                    # for one figure:
    figures.fig11_moft_friction_power_leakage(run, "figures")
"""

__all__ = ["rundata", "figures", "report", "run_data", "plot_result"]


def run_data(result):
    """The plotting package's view of a :class:`pistongap.Result` (rundata.Run): its
    summary and time series, and the snapshots of its folder if it wrote one."""
    from . import rundata  # noqa: PLC0415
    if result.folder:
        return rundata.load_run(result.folder)
    units = dict(result.units)
    return rundata.Run(path=result.summary.get("case_name") or "run", summary=result.summary,
                       columns=dict(result.timeseries), units=units, snapshots={})


def plot_result(result, out_dir):
    """Draws every run figure of ``result`` into ``out_dir`` (PNG and SVG); returns the
    files written. The field maps need the snapshots of a result folder (run with out=)."""
    from . import figures  # noqa: PLC0415
    return figures.plot_run(run_data(result), out_dir)
