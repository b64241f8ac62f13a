"""pistongap's figures and reports, read from run and sweep folders.

Run as ``/usr/bin/python3 -m pistongap_plot DIR`` (``pistongap plot DIR`` does this). Uses
Debian's python3-matplotlib and python3-numpy only.
"""

__all__ = ["rundata", "figures", "report"]
