#!/usr/bin/python3
"""Overlay plots of the run files of one `pdeode compare`.

    tools/plot_compare.py RUN.h5 [RUN.h5 ...] -o PREFIX [--format png|pdf|svg]
                          [--no-title] [--size W,H] [--font-size PT] [--window T0,T1] [--log]

Writes PREFIX_norm.<format> (|w(t)|, the observer error |w - w_hat|, or a regulating run's
|e(t)| = |y - r|, log scale) and
PREFIX_u.<format> (the PDE's boundary input u(t) of actuator runs, or the measured output y(t)
of sensor runs; --log: on a symmetric log scale), one curve per design, named by the law it
realizes (the file's /design method and law) and told apart by colour, line style and marker.
The layout of the files is docs/hdf5-layout.md; the drawing is pdeode's figure library
(python/pdeode/figures.py), its conventions docs/figures.md.
"""
import argparse
import importlib.util
import os
import sys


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
    sys.exit(f"{os.path.basename(__file__)}: error: pdeode's figure library (pdeode_figures.py) is not in {here}")


import matplotlib  # noqa: E402

matplotlib.use("Agg")
figures = load_figures()

SCRIPT = "plot_compare.py"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="run files written by `pdeode compare`")
    parser.add_argument("-o", "--output", required=True, help="prefix of the figure files")
    parser.add_argument("--format", choices=figures.FORMATS, default="png", help="file format (default png)")
    figures.add_paper_arguments(parser)
    args = parser.parse_args()
    try:
        options = figures.options_from_arguments(args)
        runs = [figures.read_isolated(SCRIPT, path, figures.compare_run_from_file) for path in args.files]
        norm_figure, signal_figure = figures.compare_figures(runs, options)
    except figures.BadInput as error:
        figures.fail(SCRIPT, str(error))
    norm_file = f"{args.output}_norm.{args.format}"
    signal_file = f"{args.output}_u.{args.format}"
    figures.save(norm_figure, norm_file, options)
    figures.save(signal_figure, signal_file, options)
    print(f"wrote {norm_file} and {signal_file}")


if __name__ == "__main__":
    main()
