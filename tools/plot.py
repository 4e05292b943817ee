#!/usr/bin/python3
"""Plot a pdeode run file.

    tools/plot.py FILE.h5 [-o FIGURE.{png,pdf,svg}] [--panel all|state|norm|input|profile]
                  [--times T1,T2,...] [--animate MOVIE.{gif,mp4} [--fps N]]

Panels, from the layout in docs/hdf5-layout.md:
  state    the plant state w(t) (actuator runs: the paper's Figure 2 for Example 5.1) or the
           estimation error e = w - w_hat (observer runs: the paper's Figure 3 for Example 5.2);
           for a regulating run each regulated output y_reg(t) against its reference r(t);
  norm     |w(t)| or |e(t)| on a log scale (a regulating run: its regulation error e = y_reg - r);
  input    the control u(t) (actuator runs) or the measured output y(t) (sensor runs);
  profile  the first PDE profile as a space-time image, its colour scale centred on 0; for a
           plate (a (t, y, x) profile) a row of snapshots z(x, y) at a few times (--times),
           on one colour scale centred on 0.
`all` (the default) draws the four as a grid; a plate's snapshots take the grid's bottom row.
The format follows the output's extension (default: FILE with .png). --animate writes the profile
over time as a GIF or MP4 (MP4 needs ffmpeg) instead of the figure, or beside it when -o is given.
Figure conventions: docs/figures.md.
"""
import argparse
import math
import os
import sys

import h5py
import matplotlib.animation
import matplotlib.ticker
import matplotlib.pyplot as plt
import numpy as np
import PIL.Image

import pdeode_figures as figures

SCRIPT = "plot.py"
PANELS = ("state", "norm", "input", "profile")
# A plate's default snapshots, as fractions of the stored time span: closer together early, where a
# closed loop's profile changes fastest (Example 5.1 through the plate: at rest, heated, cooled, decaying).
SNAPSHOT_FRACTIONS = (0.0, 0.1, 0.25, 0.5, 1.0)
SNAPSHOT_COLUMNS = 5  # more snapshots than this wrap onto further rows
MAX_FRAMES = 200  # an animation shows at most this many profile rows, evenly spaced
MOVIE_FORMATS = ("gif", "mp4")
MOVIE_DPI = 100


def bad_input(message):
    """A one-line error for input the script cannot use, with the usage-error status 2."""
    print(f"{SCRIPT}: error: {message}", file=sys.stderr)
    sys.exit(2)


def movie_format(path):
    """The format of an animation from its extension; MP4 also needs ffmpeg on the machine."""
    extension = os.path.splitext(path)[1].lower().lstrip(".")
    if extension not in MOVIE_FORMATS:
        bad_input(f"--animate {path}: unknown animation format '{extension}'; expected .gif or .mp4")
    if extension == "mp4" and not matplotlib.animation.writers.is_available("ffmpeg"):
        bad_input(f"--animate {path}: MP4 needs ffmpeg, which is not installed; write a .gif instead "
                  "or install ffmpeg (apt-get install ffmpeg)")
    return extension


def read_run(path):
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        figures.fail(SCRIPT, f"{path}: cannot open as HDF5 ({error})")
    try:
        status = figures.text(run.attrs.get("status", "?"))
    except (OSError, RuntimeError, KeyError, ValueError):
        status = "unreadable"
    try:
        return read_open_run(run, path)
    except (OSError, RuntimeError, KeyError, ValueError) as error:
        # A full disk or a killed writer leaves metadata that points past the end of the file.
        figures.fail(SCRIPT, f"{path}: damaged or incomplete run file (status '{status}'; "
                             f"{str(error).splitlines()[0]}); run the scenario again")


def read_open_run(run, path):
    with run:
        if "trajectory" not in run:
            status = figures.text(run.attrs.get("status", "?"))
            figures.fail(SCRIPT, f"{path}: no /trajectory group (status '{status}': " +
                         ("a design-only file?)" if status == "complete" else "the run was cut short; run it again)"))
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        # A PDE alone (regulation without a plant) has no plant state: its tracked signal is e.
        tracked = trajectory["error" if observer else "w" if "w" in trajectory else "regulation_error"]
        signal = trajectory["y" if observer else "u"]
        data = {
            "t": trajectory["t"][:].reshape(-1),  # layout 2: 1-D; layout 1: (T, 1)
            "observer": observer,
            "tracked": tracked[:],
            "tracked_units": tracked.attrs.get("units", ""),
            "signal": signal[:],
            "signal_units": signal.attrs.get("units", ""),
            "status": figures.text(run.attrs.get("status", "?")),
            "title": figures.title_of(run.attrs, path),
            "law": figures.design_label(run["design"].attrs.get("method", ""), run["design"].attrs.get("law", ""))
            if "design" in run else "open loop",
            "profile": None,
            "regulation": None,
        }
        if "regulation_error" in trajectory and "reference" in trajectory:
            error, reference = trajectory["regulation_error"][:], trajectory["reference"][:]
            rows = min(error.shape[0], reference.shape[0], data["t"].size)
            data["regulation"] = {"e": error[:rows], "r": reference[:rows],
                                  "units": trajectory["regulation_error"].attrs.get("units", "")}
        # Layout 2 keeps the profiles' axes t and x (a plate's also y) beside them in the z group.
        names = sorted(set(trajectory["z"].keys()) - {"t", "x", "y"}) if "z" in trajectory else []
        if names and "grid/x" in run:
            group = trajectory["z"]
            profile = group[names[0]]
            t_profile = group["t"][:] if "t" in group else data["t"]
            values = profile[:]
            rows = min(t_profile.size, values.shape[0])  # a killed run's datasets may differ by a chunk
            data["profile"] = {"name": names[0], "t": t_profile[:rows], "x": run["grid/x"][:], "values": values[:rows],
                               "units": profile.attrs.get("units", "")}
            if values.ndim == 3:  # a plate: (t, y, x) on the dimension scales z/y and z/x
                axis_x = group["x"] if "x" in group else run["grid/x"]
                axis_y = group["y"] if "y" in group else run["grid/y"]
                data["profile"].update({"plate": True, "x": axis_x[:], "y": axis_y[:],
                                        "x_units": axis_x.attrs.get("units", ""),
                                        "y_units": axis_y.attrs.get("units", "")})
    return data


def is_plate(run):
    return run["profile"] is not None and run["profile"].get("plate", False)


def plate_stored(profile):
    values = profile["values"]
    return values.shape[0] >= 1 and values.shape[1:] == (profile["y"].size, profile["x"].size)


def draw_tracking(axes, run):
    regulation = run["regulation"]
    t = run["t"][:regulation["e"].shape[0]]
    count = regulation["e"].shape[1]
    for i in range(count):
        index = f"_{i + 1}" if count > 1 else ""
        axes.plot(t, regulation["e"][:, i] + regulation["r"][:, i], color=f"C{i}", label=f"$y{index}$")
        axes.plot(t, regulation["r"][:, i], color=f"C{i}", linestyle="--", linewidth=1.0, label=f"$r{index}$")
    axes.set_ylabel(figures.with_units("regulated output $y(t)$, reference $r(t)$", regulation["units"]))
    # y_i above r_i, one column per channel, out of the curves' way where matplotlib finds room.
    axes.legend(ncol=count, fontsize="small", framealpha=0.9, loc="best")


def draw_state(axes, run):
    if run["regulation"] is not None:
        draw_tracking(axes, run)
        return
    symbol = "e" if run["observer"] else "w"
    for i in range(run["tracked"].shape[1]):
        label = f"${symbol}_{i + 1} = w_{i + 1} - \\hat w_{i + 1}$" if run["observer"] else f"$w_{i + 1}$"
        axes.plot(run["t"], run["tracked"][:, i], linestyle=figures.COMPONENT_STYLES[i % 4], label=label)
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    axes.set_ylabel(figures.with_units("estimation error $e(t)$" if run["observer"] else "plant state $w(t)$",
                                       run["tracked_units"]))
    axes.legend()


def draw_norm(axes, run):
    if run["regulation"] is not None:
        norm = np.linalg.norm(run["regulation"]["e"], axis=1)
        # e(0) is often exactly 0 (a plant that starts on its reference): the axis starts at the
        # smallest positive value shown, at most twelve decades below the peak.
        positive = norm[np.isfinite(norm) & (norm > 0)]
        axes.semilogy(run["t"][:norm.size], np.where(norm > 0, norm, np.nan), color="C0")
        if positive.size:
            axes.set_ylim(bottom=max(positive.min(), 1e-12 * positive.max()) / 2)
        axes.set_ylabel(figures.with_units("$\\|e(t)\\| = \\|y(t) - r(t)\\|$", run["regulation"]["units"]))
        axes.grid(which="both", alpha=0.3)
        return
    symbol = "e" if run["observer"] else "w"
    axes.semilogy(run["t"], np.maximum(np.linalg.norm(run["tracked"], axis=1), 1e-300), color="C0")
    axes.set_ylabel(figures.with_units(f"$\\|{symbol}(t)\\|$", run["tracked_units"]))
    axes.grid(which="both", alpha=0.3)


def draw_input(axes, run):
    symbol = "y" if run["observer"] else "u"
    count = run["signal"].shape[1]
    for i in range(count):
        label = f"${symbol}_{i + 1}$" if count > 1 else f"${symbol}$"
        axes.plot(run["t"], run["signal"][:, i], linestyle=figures.COMPONENT_STYLES[i % 4], color=f"C{i + 2}",
                  label=label)
    axes.set_ylabel(figures.with_units("measured output $y(t)$" if run["observer"] else "control $u(t)$",
                                       run["signal_units"]))
    if count > 1:
        axes.legend()


def no_profile(axes):
    axes.set_axis_off()
    axes.text(0.5, 0.5, "no PDE profile stored", ha="center", va="center", transform=axes.transAxes)


def draw_profile(figure, axes, run):
    profile = run["profile"]
    if profile is None or profile["values"].shape[0] < 2 or profile["values"].shape[1] != profile["x"].size:
        no_profile(axes)
        return
    axes.grid(False)
    image = axes.pcolormesh(profile["x"], profile["t"], profile["values"], shading="auto", cmap="RdBu_r",
                            norm=figures.centred_norm(profile["values"]))
    figure.colorbar(image, ax=axes, label=figures.with_units(f"{profile['name']}$(x, t)$", profile["units"]))
    axes.set_xlabel("position $x$")
    axes.set_ylabel("time $t$")


def time_text(t):
    """A time for a title: 5, 0.35, 12.5 (shortest of 6 significant digits)."""
    return f"{t:.6g}"


MAX_SNAPSHOTS = 12


def writable_folder(path, what):
    """Refuses (exit 2) an output whose folder does not exist or cannot be written, before any work."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        bad_input(f"{what} {path}: the folder {folder} does not exist or cannot be written")


def parse_times(text):
    try:
        times = [float(item) for item in text.split(",") if item.strip()]
    except ValueError:
        bad_input(f"--times {text}: expected times separated by commas, e.g. --times 0,5,10")
    if not times or not all(math.isfinite(t) for t in times):
        bad_input(f"--times {text}: expected finite times separated by commas, e.g. --times 0,5,10")
    if len(times) > MAX_SNAPSHOTS:
        bad_input(f"--times: {len(times)} times; a figure holds at most {MAX_SNAPSHOTS} snapshots "
                  "(for the whole evolution, --animate)")
    return times


def snapshot_rows(profile, times):
    """The stored profile rows nearest to the requested times (default: SNAPSHOT_FRACTIONS of the span).

    Times outside the stored range are refused; a time that is not a stored row is moved to the
    nearest one, and the script says so."""
    t = profile["t"]
    if times is None:
        return sorted({int(np.argmin(np.abs(t - (t[0] + f * (t[-1] - t[0]))))) for f in SNAPSHOT_FRACTIONS})
    slack = 1e-9 * max(1.0, abs(t[-1] - t[0]))
    outside = [time for time in times if time < t[0] - slack or time > t[-1] + slack]
    if outside:
        bad_input(f"--times {','.join(time_text(time) for time in outside)}: outside the stored profile times "
                  f"[{time_text(t[0])}, {time_text(t[-1])}]")
    rows = [int(np.argmin(np.abs(t - time))) for time in sorted(times)]
    moved = [(time, t[row]) for time, row in zip(sorted(times), rows) if abs(t[row] - time) > slack]
    if moved:
        print(f"{SCRIPT}: --times: not stored profile rows, drawn at the nearest: "
              + ", ".join(f"{time_text(a)} -> {time_text(b)}" for a, b in moved))
    return sorted(set(rows))


def profile_label(profile):
    arguments = "(x, y, t)" if profile.get("plate") else "(x, t)"
    return figures.with_units(f"{profile['name']}${arguments}$", profile["units"])


def plate_image(axes, profile, values, norm):
    """One snapshot z(x, y) on the plate's true axes: each node's cell, the domain's extent, equal aspect."""
    x, y = profile["x"], profile["y"]
    axes.grid(False)
    image = axes.pcolormesh(x, y, values, shading="nearest", cmap="RdBu_r", norm=norm,
                            rasterized=values.size > 20000)
    axes.set_xlim(x[0], x[-1])  # the edge nodes' cells are halves, as in the finite volumes
    axes.set_ylim(y[0], y[-1])
    axes.set_aspect("equal")
    for axis, nodes in ((axes.xaxis, x), (axes.yaxis, y)):  # the edges and the middle, in few digits:
        axis.set_major_locator(matplotlib.ticker.FixedLocator([nodes[0], (nodes[0] + nodes[-1]) / 2, nodes[-1]]))
        axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda value, _: f"{value:.3g}"))
    return image


def draw_snapshots(container, run, rows):
    """A plate's profile as snapshots z(x, y) at the given profile rows, in a row (wrapped after
    SNAPSHOT_COLUMNS), one colour scale centred on 0 and one colour bar; `container` is a figure or
    a subfigure. Returns the snapshots' axes."""
    profile = run["profile"]
    if not rows:
        no_profile(container.subplots())
        return []
    lines = math.ceil(len(rows) / SNAPSHOT_COLUMNS)
    columns = math.ceil(len(rows) / lines)  # 8 snapshots: two rows of 4, not 5 + 3
    grid = container.subplots(lines, columns, sharex=True, sharey=True, squeeze=False,
                              gridspec_kw={"wspace": 0.12}).ravel()
    norm = figures.centred_norm(profile["values"][rows])
    for index, axes in enumerate(grid):
        if index >= len(rows):
            axes.set_axis_off()
            continue
        image = plate_image(axes, profile, profile["values"][rows[index]], norm)
        axes.set_title(f"$t = {time_text(profile['t'][rows[index]])}$")
        if index % columns == 0:
            axes.set_ylabel(figures.with_units("position $y$", profile["y_units"]))
        else:
            axes.tick_params(labelleft=False)
        if index + columns >= len(rows):  # the lowest snapshot of its column
            axes.set_xlabel(figures.with_units("position $x$", profile["x_units"]))
        else:
            axes.tick_params(labelbottom=False)
    container.colorbar(image, ax=list(grid), label=profile_label(profile), aspect=8 * lines)
    return list(grid[:len(rows)])


def fit_height(figure, container, snapshots, lines, resize):
    """Resizes the figure's height until the snapshots' equal-aspect boxes fill their cells: no
    empty bands above and below them, and a colour bar as tall as the images. The snapshots lie in
    `container` (the figure or a subfigure), whose fractions their positions are."""
    for _ in range(6):
        figure.canvas.draw()  # lays the figure out and applies the aspect
        renderer = figure.canvas.get_renderer()
        scale = container.bbox.height / figure.dpi
        axes = snapshots[0]
        cell, box = axes.get_position(original=True), axes.get_position(original=False)
        if box.width < 0.98 * cell.width:  # height-limited: grow until the width is filled
            delta = (cell.width / box.width - 1.0) * box.height * scale
        else:  # width-limited: drop the empty bands above and below the snapshot and its labels
            tight = axes.get_tightbbox(renderer).transformed(container.transSubfigure.inverted())
            delta = -(max(0.0, cell.y1 - tight.y1) + max(0.0, tight.y0 - cell.y0)) * scale
        if abs(delta) < 0.01:
            return
        resize(lines * delta)


def frame_rows(count, limit=MAX_FRAMES):
    """The profile rows an animation shows: all of them, or `limit` evenly spaced with the first and last."""
    if count <= limit:
        return np.arange(count)
    return np.unique(np.round(np.linspace(0, count - 1, limit)).astype(int))


def frame_times(times):
    """Times as titles with a fixed number of decimals that tells every frame apart."""
    for decimals in range(7):
        texts = [f"{t:.{decimals}f}" for t in times]
        if len(set(texts)) == len(texts):
            return texts
    return texts


class PlateGifWriter(matplotlib.animation.PillowWriter):
    """matplotlib's PillowWriter with one palette for every frame: 192 levels of RdBu_r and 64 greys
    (text, axes, background). Pillow's own palette per frame bands a smooth profile into a few
    levels, and the levels move from frame to frame."""

    def __init__(self, fps):
        super().__init__(fps=fps)
        levels = plt.get_cmap("RdBu_r")(np.linspace(0.0, 1.0, 192))[:, :3]
        greys = np.repeat(np.linspace(0.0, 1.0, 64)[:, None], 3, axis=1)
        self._palette = PIL.Image.new("P", (1, 1))
        self._palette.putpalette(np.round(255 * np.vstack([levels, greys])).astype(np.uint8).ravel().tolist())

    def grab_frame(self, **savefig_kwargs):
        super().grab_frame(**savefig_kwargs)
        self._frames[-1] = self._frames[-1].convert("RGB").quantize(palette=self._palette,
                                                                     dither=PIL.Image.Dither.NONE)


def animate(run, path, fps):
    profile = run["profile"]
    plate = is_plate(run)
    if profile is None or profile["values"].shape[0] < 2 or \
            (not plate_stored(profile) if plate else profile["values"].shape[1] != profile["x"].size):
        bad_input(f"--animate {path}: the run file stores no PDE profile over time to animate")
    rows = frame_rows(profile["values"].shape[0])
    values = profile["values"][rows]
    titles = frame_times(profile["t"][rows])
    status = "" if run["status"] == "complete" else f"   [status: {run['status']}]"
    norm = figures.centred_norm(values)
    if plate:
        aspect = (profile["y"][-1] - profile["y"][0]) / (profile["x"][-1] - profile["x"][0])
        figure, axes = plt.subplots(figsize=(6.0, min(8.0, max(2.4, 4.4 * aspect + 1.2))))
        image = plate_image(axes, profile, values[0], norm)
        figure.colorbar(image, ax=axes, label=profile_label(profile))
        axes.set_xlabel(figures.with_units("position $x$", profile["x_units"]))
        axes.set_ylabel(figures.with_units("position $y$", profile["y_units"]))
        axes.set_title(f"{run['title']}   $t = {titles[0]}${status}")
        fit_height(figure, figure, [axes], 1, lambda delta: figure.set_size_inches(
            6.0, max(1.5, figure.get_size_inches()[1] + delta)))

        def update(frame):
            image.set_array(values[frame])
            axes.set_title(f"{run['title']}   $t = {titles[frame]}${status}")
    else:
        figure, axes = plt.subplots(figsize=(6.0, 3.6))
        axes.axhline(0.0, color="0.6", linewidth=0.6)
        (curve,) = axes.plot(profile["x"], values[0], color="C0")
        axes.set_xlim(profile["x"][0], profile["x"][-1])
        axes.set_ylim(-1.05 * norm.halfrange, 1.05 * norm.halfrange)  # fixed, centred on 0
        axes.set_xlabel("position $x$")
        axes.set_ylabel(profile_label(profile))

        def update(frame):
            curve.set_ydata(values[frame])
            axes.set_title(f"{run['title']}   $t = {titles[frame]}${status}")
    update(0)
    figure.set_dpi(MOVIE_DPI)
    figure.canvas.draw()
    figure.set_layout_engine("none")  # laid out once: the frames differ only in their data and time
    if movie_format(path) == "mp4":
        writer = matplotlib.animation.FFMpegWriter(fps=fps)
    else:
        writer = PlateGifWriter(fps) if plate else matplotlib.animation.PillowWriter(fps=fps)
    with writer.saving(figure, path, MOVIE_DPI):
        for frame in range(len(rows)):
            update(frame)
            writer.grab_frame()
    plt.close(figure)
    return len(rows)


def draw_panels(panels, figure, run):
    for name, axes in panels.items():
        if name == "state":
            draw_state(axes, run)
        elif name == "norm":
            draw_norm(axes, run)
        elif name == "input":
            draw_input(axes, run)
        else:
            draw_profile(figure, axes, run)
        if name != "profile":
            axes.set_xlabel("time $t$")
            axes.set_xlim(run["t"][0], run["t"][-1])


def plate_figure(run, panel, times, status):
    """A plate's figures: the snapshots alone, or the state, norm and input above a row of snapshots."""
    profile = run["profile"]
    rows = snapshot_rows(profile, times) if plate_stored(profile) else []
    lines = max(1, math.ceil(len(rows) / SNAPSHOT_COLUMNS))
    if panel == "profile":
        width = 7.0  # a paper's text width
        figure = plt.figure(figsize=(width, 0.6 + 1.6 * lines))
        figure.suptitle(f"{run['title']}{status}")
        snapshots = draw_snapshots(figure, run, rows)
        if snapshots:
            fit_height(figure, figure, snapshots, lines, lambda delta: figure.set_size_inches(
                width, max(1.0, figure.get_size_inches()[1] + delta)))
        return figure
    top_height, bottom_height = 3.2, [0.6 + 1.6 * lines]
    figure = plt.figure(figsize=(10.0, top_height + bottom_height[0]))
    figure.suptitle(f"{run['title']} — {run['law']}{status}")
    layout = figure.add_gridspec(2, 1, height_ratios=(top_height, bottom_height[0]))
    top, bottom = figure.add_subfigure(layout[0]), figure.add_subfigure(layout[1])
    draw_panels(dict(zip(PANELS[:3], top.subplots(1, 3))), top, run)
    snapshots = draw_snapshots(bottom, run, rows)

    def resize(delta):
        bottom_height[0] = max(1.0, bottom_height[0] + delta)
        layout.set_height_ratios((top_height, bottom_height[0]))
        figure.set_size_inches(10.0, top_height + bottom_height[0])

    if snapshots:
        fit_height(figure, bottom, snapshots, lines, resize)
    return figure


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="a run file written by `pdeode run`")
    parser.add_argument("-o", "--output", help="figure to write, .png, .pdf or .svg (default: FILE with .png; "
                        "with --animate: none unless given)")
    parser.add_argument("--panel", choices=("all",) + PANELS, default="all",
                        help="one panel alone (e.g. --panel state for the paper's Figures 2 and 3), or all")
    parser.add_argument("--times", metavar="T1,T2,...",
                        help="a plate's profile snapshots at these times (the nearest stored profile rows; "
                        "default: 0, 1/10, 1/4, 1/2 and all of the stored time span)")
    parser.add_argument("--animate", metavar="MOVIE", help="also (or, without -o, only) write the PDE profile over "
                        f"time as .gif or .mp4 (MP4 needs ffmpeg), at most {MAX_FRAMES} frames")
    parser.add_argument("--fps", type=float, default=20.0, help="frames per second of --animate (default 20)")
    args = parser.parse_args()
    draw_figure = args.output is not None or args.animate is None
    output = args.output or (args.file[:-3] if args.file.endswith(".h5") else args.file) + ".png"
    if draw_figure:
        figures.output_format(SCRIPT, output)
    if draw_figure:
        writable_folder(output, "-o")
    if args.animate is not None:
        movie_format(args.animate)
        writable_folder(args.animate, "--animate")
        # GIF frame durations are whole milliseconds up to 65535: 0.02 to 100 frames per second.
        if not (math.isfinite(args.fps) and 0.02 <= args.fps <= 100):
            bad_input(f"--fps {args.fps:g}: expected between 0.02 and 100 frames per second")
    times = parse_times(args.times) if args.times is not None else None
    if times is not None and not (draw_figure and args.panel in ("all", "profile")):
        bad_input("--times picks the profile's snapshots: it needs a figure with the profile panel "
                  "(--panel all or profile)")
    run = figures.read_isolated(SCRIPT, args.file, read_run)
    status = "" if run["status"] == "complete" else f"   [status: {run['status']}]"
    if times is not None and not is_plate(run):
        bad_input(f"--times: {args.file} holds no plate profile z(x, y, t); --times picks a plate's snapshots "
                  "(a 1-D profile is drawn over all times)")

    if draw_figure:
        if is_plate(run) and args.panel in ("all", "profile"):
            figure = plate_figure(run, args.panel, times, status)
        else:
            if args.panel == "all":
                figure, grid = plt.subplots(2, 2, figsize=(10, 6.5))
                panels = dict(zip(PANELS, grid.flat))
                figure.suptitle(f"{run['title']} — {run['law']}{status}")
            else:
                figure, single = plt.subplots(figsize=(4.8, 3.0))
                panels = {args.panel: single}
                single.set_title(f"{run['title']}{status}")
            draw_panels(panels, figure, run)
        figures.save(figure, output, SCRIPT)
        print(f"wrote {output}")
    if args.animate is not None:
        frames = animate(run, args.animate, args.fps)
        print(f"wrote {args.animate} ({frames} frames)")


if __name__ == "__main__":
    main()
