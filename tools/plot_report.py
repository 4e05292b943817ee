#!/usr/bin/python3
"""Plot a metric of a pdeode batch against a swept key.

    tools/plot_report.py DIR/summary.csv --x KEY.PATH --y METRIC [-o FIGURE.{png,pdf,svg}]
                         [--no-title] [--size W,H] [--font-size PT] [--window X0,X1] [--log]

Reads the summary written by `pdeode batch` (docs/batch.md) and draws METRIC against the swept
key KEY.PATH, one line per combination of the other swept keys (at most 12, each its own colour,
line style and marker). Only complete runs are drawn; the title says how many are left out.
Numeric values are placed on a numeric axis, anything else (lists of poles, names) in the order
of the file; --window limits a numeric swept key, --log puts the metric on a log scale. Usually
started by `pdeode report`. The drawing is pdeode's figure library (python/pdeode/figures.py,
Debian's python3-matplotlib, installed by tools/setup.sh); figure conventions docs/figures.md.
"""
import argparse
import csv
import importlib.util
import os
import sys

MISSING_MODULES = 3  # a distinct exit status for "matplotlib is not installed"
SCRIPT = "plot_report.py"


def load_figures():
    """pdeode's figure library by its file, without the pdeode package and its native module:
    pdeode_figures.py beside this script (the build's and an install's share/pdeode), else
    python/pdeode/figures.py of the source tree this script is in."""
    here = os.path.dirname(os.path.abspath(__file__))
    for path in (os.path.join(here, "pdeode_figures.py"), os.path.join(here, "..", "python", "pdeode", "figures.py")):
        if os.path.isfile(path):
            spec = importlib.util.spec_from_file_location("pdeode_figures", path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    sys.exit(f"{SCRIPT}: error: pdeode's figure library (pdeode_figures.py) is not in {here}")


try:
    import matplotlib

    matplotlib.use("Agg")
    figures = load_figures()
except ImportError as error:
    print(f"{SCRIPT}: {error}; install python3-matplotlib", file=sys.stderr)
    sys.exit(MISSING_MODULES)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("summary", help="summary.csv written by `pdeode batch`")
    parser.add_argument("--x", required=True, help="a swept key path (a column before 'status')")
    parser.add_argument("--y", required=True, help="a metric (a column after 'message')")
    parser.add_argument("-o", "--output", help="figure to write, .png, .pdf or .svg (default: a PNG beside the summary)")
    figures.add_paper_arguments(parser)
    args = parser.parse_args()
    try:
        options = figures.options_from_arguments(args)
    except figures.BadInput as error:
        figures.fail(SCRIPT, str(error))
    try:
        with open(args.summary, newline="", encoding="utf-8") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        sys.exit(f"{SCRIPT}: error: {args.summary}: {error}")
    if not rows or rows[0][0] != "run_id" or "status" not in rows[0]:
        sys.exit(f"{SCRIPT}: error: {args.summary}:1: not a pdeode batch summary")
    header, rows = rows[0], rows[1:]
    status_column = header.index("status")
    keys = header[1:status_column]
    if args.x not in keys:
        sys.exit(f"{SCRIPT}: error: --x {args.x}: not a swept key; expected one of {', '.join(keys)}")
    if args.y not in header[status_column + 2:]:
        sys.exit(f"{SCRIPT}: error: --y {args.y}: not a metric column of {args.summary}")
    output = args.output or os.path.join(os.path.dirname(args.summary), f"{args.y}_vs_{args.x}.png")
    try:
        figures.output_format(output)
        figure = figures.report_figure(header, rows, args.x, args.y, options)
    except figures.BadInput as error:
        figures.fail(SCRIPT, str(error))
    figures.save(figure, output, options)
    print(f"{SCRIPT}: wrote {output}")


if __name__ == "__main__":
    main()
