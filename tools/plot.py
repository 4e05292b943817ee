#!/usr/bin/python3
"""Plot a pdeode run file.

    tools/plot.py FILE.h5 [-o FIGURE.{png,pdf,svg}] [--panel all|state|norm|input|profile]
                  [--times T1,T2,...] [--scale each|shared|S] [--animate MOVIE.{gif,mp4} [--fps N]]
                  [--no-title] [--size W,H] [--font-size PT] [--window T0,T1] [--log]

Panels, from the layout in docs/hdf5-layout.md:
  state    the plant state w(t) (actuator runs: the paper's Figure 2 for Example 5.1) or the
           estimation error e = w - w_hat (observer runs: the paper's Figure 3 for Example 5.2);
           for a regulating run each regulated output y_reg(t) against its reference r(t);
  norm     |w(t)| or |e(t)| on a log scale (a regulating run: its regulation error e = y_reg - r);
  input    the control u(t) (actuator runs) or the measured output y(t) (sensor runs);
  profile  the first PDE profile as a space-time image, its colour scale centred on 0; for a
           plate (a (t, y, x) profile) a row of snapshots z(x, y) at a few times (--times),
           each on its own colour scale centred on 0 (--scale).
`all` (the default) draws the four as a grid; a plate's snapshots take the grid's bottom row.
The format follows the output's extension (default: FILE with .png). --animate writes the profile
over time as a GIF or MP4 (MP4 needs ffmpeg) instead of the figure, or beside it when -o is given.
The drawing is pdeode's figure library (python/pdeode/figures.py, also pdeode.plot); figure
conventions and the paper options: docs/figures.md.
"""
import argparse
import importlib.util
import os
import sys


def load_figures():
    """pdeode's figure library by its file, without the pdeode package and its native module:
    pdeode_figures.py beside this script (the build's and an install's share/pdeode), else
    python/pdeode/figures.py of the source tree this script is in."""
    if "pdeode_figures" in sys.modules:
        return sys.modules["pdeode_figures"]
    here = os.path.dirname(os.path.abspath(__file__))
    for path in (os.path.join(here, "pdeode_figures.py"), os.path.join(here, "..", "python", "pdeode", "figures.py")):
        if os.path.isfile(path):
            spec = importlib.util.spec_from_file_location("pdeode_figures", path)
            module = importlib.util.module_from_spec(spec)
            sys.modules["pdeode_figures"] = module
            spec.loader.exec_module(module)
            return module
    sys.exit(f"{os.path.basename(__file__)}: error: pdeode's figure library (pdeode_figures.py) is not in {here}")


import matplotlib  # noqa: E402

matplotlib.use("Agg")
figures = load_figures()

SCRIPT = "plot.py"


def writable_folder(path, what):
    """Refuses an output whose folder does not exist or cannot be written, before any work."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        raise figures.BadInput(f"{what} {path}: the folder {folder} does not exist or cannot be written")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="a run file written by `pdeode run`")
    parser.add_argument("-o", "--output", help="figure to write, .png, .pdf or .svg (default: FILE with .png; "
                        "with --animate: none unless given)")
    parser.add_argument("--panel", choices=("all",) + figures.PANELS, default="all",
                        help="one panel alone (e.g. --panel state for the paper's Figures 2 and 3), or all")
    parser.add_argument("--times", metavar="T1,T2,...",
                        help="a plate's profile snapshots at these times (the nearest stored profile rows; "
                        "default: 0, 1/10, 1/4, 1/2 and all of the time span drawn)")
    parser.add_argument("--animate", metavar="MOVIE", help="also (or, without -o, only) write the PDE profile over "
                        f"time as .gif or .mp4 (MP4 needs ffmpeg), at most {figures.MAX_FRAMES} frames")
    parser.add_argument("--fps", type=float, default=20.0, help="frames per second of --animate (default 20)")
    figures.add_paper_arguments(parser, scale=True)
    args = parser.parse_args()
    try:
        options = figures.options_from_arguments(args)
        draw_figure = args.output is not None or args.animate is None
        output = args.output or (args.file[:-3] if args.file.endswith(".h5") else args.file) + ".png"
        if draw_figure:
            figures.output_format(output)
            writable_folder(output, "-o")
        if args.animate is not None:
            figures.movie_format(args.animate)
            writable_folder(args.animate, "--animate")
            if not (0.02 <= args.fps <= 100):  # (NaN fails too)
                raise figures.BadInput(f"--fps {args.fps:g}: expected between 0.02 and 100 frames per second")
        times = figures.parse_times(args.times) if args.times is not None else None
        if times is not None and not (draw_figure and args.panel in ("all", "profile")):
            raise figures.BadInput("--times picks the profile's snapshots: it needs a figure with the profile panel "
                                   "(--panel all or profile)")
        run = figures.read_isolated(SCRIPT, args.file, figures.run_from_file)
        if times is not None and not figures.is_plate(run):
            raise figures.BadInput(f"--times: {args.file} holds no plate profile z(x, y, t); --times picks a plate's "
                                   "snapshots (a 1-D profile is drawn over all times)")
        if draw_figure:
            figure = figures.run_figure(run, args.panel, times, options, note=lambda text: print(f"{SCRIPT}: {text}"))
            figures.save(figure, output, options)
            print(f"wrote {output}")
        if args.animate is not None:
            frames = figures.animate(figures.windowed(run, options.window), args.animate, args.fps, options)
            print(f"wrote {args.animate} ({frames} frames)")
    except figures.BadInput as error:
        figures.fail(SCRIPT, str(error))


if __name__ == "__main__":
    main()
