"""``python3 -m pistongap.plot DIR``: figures and report of a run folder (exit 3 on bad input)."""

import argparse
import os
import sys

from .errors import PlotInputError
from .outputs import EXIT_INVALID_INPUT


def main(argv=None):
    parser = argparse.ArgumentParser(prog="pistongap plot",
                                     description="Figures and report of a pistongap result folder")
    parser.add_argument("folder", help="a run folder (pistongap run) or a sweep folder")
    parser.add_argument("--quiet", action="store_true", help="no list of written files")
    args = parser.parse_args(argv)
    try:
        if os.path.exists(os.path.join(args.folder, "index.json")):
            from . import sweep  # noqa: PLC0415  (sweep folders)
            written = sweep.plot_sweep(args.folder)
        else:
            from . import figures, report, rundata  # noqa: PLC0415
            run = rundata.load_run(args.folder)
            out = os.path.join(args.folder, "figures")
            written = figures.plot_run(run, out)
            stems = []
            for path in written:
                stem = os.path.splitext(os.path.basename(path))[0]
                if path.endswith(".png"):
                    stems.append(stem)
            written += report.write_report(run, stems)
    except PlotInputError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_INVALID_INPUT
    if not args.quiet:
        for path in written:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
