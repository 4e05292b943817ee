"""pdeode's figures: one library for `pdeode.plot(dataset)` and the plot scripts (tools/plot.py,
plot_compare.py, plot_report.py; docs/figures.md).

The conventions: one style, file formats by extension, labels with the units the run file states,
up to 12 curves told apart by colour, line style and marker at once (also in grey-scale print)
and named by the law they realize, diverging colour maps centred on 0, a plate's snapshots each on
its own scale by default, the scenario's name as the title; and the options a paper needs
(`PaperOptions`: no title, a size in inches, a font size, a time window, a log scale).

Pure Python (numpy, matplotlib, h5py for run files): it never imports pdeode's native module, so
the scripts load it by its file (beside them as pdeode_figures.py once built or installed, from
python/pdeode/figures.py in a source tree) on a machine with only Debian's python3-matplotlib,
python3-numpy and python3-h5py. Bad input raises `BadInput`, a ValueError with one line of text:
the scripts print it and exit 2, `pdeode.plot` raises it as pdeode.InputError.
"""
from dataclasses import dataclass
import faulthandler
import json
import math
import os
import re
import signal
import sys

import matplotlib.animation
import matplotlib.cm
import matplotlib.colors
import matplotlib.font_manager
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

FORMATS = ("png", "pdf", "svg")
PNG_DPI = 200


class BadInput(ValueError):
    """Input a figure cannot be drawn from; its text is one line naming the option and what was expected."""


# ----------------------------------------------------------------------------------------------
# Style

# One style for every figure: a paper column is about 3.4 in wide, a slide twice that. Applied
# while a figure is made and saved (`style`), so importing this module changes nothing global.
STYLE = {
    "font.size": 10,
    "axes.titlesize": 10,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "lines.linewidth": 1.6,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.frameon": False,
    "figure.constrained_layout.use": True,
    "svg.fonttype": "none",  # SVG text stays text: editable, searchable
    "pdf.fonttype": 42,      # TrueType in PDF: editable in a drawing program, as journals ask
}

# Up to 12 curves in one figure (designs, or a report's lines): colour, line style and marker all
# differ, and no two share both line style and marker, so coinciding curves stay visible (a dashed
# line over a solid one) and a grey-scale print, which loses the colours, still tells them apart.
# The first four are the designs of a comparison; the markers are one of each shape.
CURVE_COLOURS = ("C0", "C3", "C2", "C4", "C1", "C5", "C6", "C7", "C8", "C9", "k", "#b15928")
CURVE_LINESTYLES = ("-", "--", ":", "-.")
CURVE_MARKERS = (None, "o", "s", "^", "v", "D", "x", "+", "*", "P", "<", ">")
MAX_CURVES = len(CURVE_COLOURS)
DESIGN_STYLES = [{"color": colour, "linestyle": CURVE_LINESTYLES[i % len(CURVE_LINESTYLES)], "marker": marker}
                 for i, (colour, marker) in enumerate(zip(CURVE_COLOURS, CURVE_MARKERS))]
REPORT_FIRST_MARKER = "h"  # a report draws points: the first line's marker, which no other has
# Components of one signal (w1, w2, ...): the same idea within a panel.
COMPONENT_STYLES = ["-", "--", ":", "-."]

METRIC_LABELS = {
    "decay_rate_spectrum": "decay rate (spectrum) $-\\max\\,\\mathrm{Re}\\,\\lambda$",
    "decay_rate_fit": "decay rate (fit)",
    "control_energy": "control energy $\\int |u|^2\\,dt$",
    "peak_control": "peak control $\\max |u|$",
    "time_to_1pct": "time to 1 %",
    "final_norm": "final norm",
    "initial_norm": "initial norm",
    "margin": "robustness margin",
    "design_seconds": "design time [s]",
    "simulation_seconds": "simulation time [s]",
}


@dataclass(frozen=True)
class PaperOptions:
    """What a paper changes in a figure (docs/figures.md, "Paper options").

    title: the figure's title (the scenario's name); False drops it (a paper's caption names it).
    size: (width, height) in inches, or None for each figure's own size.
    font_size: points for every text, or None for 10 (legends one point smaller).
    window: (t0, t1), the time span drawn, or None for all of it.
    log: the signal axes on a log scale: positive data (a report's metric) on a log scale, signed
         data (w(t), u(t)) on a symmetric log scale, linear within 1e-4 of the largest value.
    scale: a plate's colour scale: "each" (each snapshot on its own +-max |z|, the default),
           "shared" (one +-max |z| for all), or a number s (+-s for all).
    """
    title: bool = True
    size: tuple = None
    font_size: float = None
    window: tuple = None
    log: bool = False
    scale: object = "each"


MIN_SIZE, MAX_SIZE = 1.0, 40.0          # inches: a stamp to a poster
MIN_FONT_SIZE, MAX_FONT_SIZE = 4.0, 40.0


def style(options=None):
    """The figure style as a matplotlib rc context, with the options' font size."""
    rc = dict(STYLE)
    if options is not None and options.font_size is not None:
        size = float(options.font_size)
        rc.update({"font.size": size, "axes.titlesize": size, "axes.labelsize": size,
                   "legend.fontsize": max(MIN_FONT_SIZE, size - 1)})
    return plt.rc_context(rc)


def fail(script, message):
    """One line on stderr and exit status 2: bad input, as for the pdeode host."""
    print(f"{script}: error: {message}", file=sys.stderr)
    sys.exit(2)


# ----------------------------------------------------------------------------------------------
# Options from text (the scripts' command lines) and from Python

def _numbers(text, option, count, example):
    parts = [part.strip() for part in str(text).split(",")]
    try:
        values = [float(part) for part in parts]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise BadInput(f"{option} {text}: expected {count} numbers separated by a comma, e.g. {option} {example}")
    return values


def parse_size(text):
    width, height = _numbers(text, "--size", 2, "3.4,2.4")
    return checked_size((width, height))


def checked_size(size):
    try:
        width, height = (float(v) for v in size)
    except (TypeError, ValueError):
        raise BadInput(f"size {size!r}: expected (width, height) in inches, e.g. (3.4, 2.4)") from None
    if not all(math.isfinite(v) and MIN_SIZE <= v <= MAX_SIZE for v in (width, height)):
        raise BadInput(f"--size {width:g},{height:g}: expected a width and a height between {MIN_SIZE:g} and "
                       f"{MAX_SIZE:g} inches")
    return (width, height)


def parse_font_size(text):
    try:
        size = float(text)
    except (TypeError, ValueError):
        raise BadInput(f"--font-size {text}: expected a number of points, e.g. --font-size 8") from None
    return checked_font_size(size)


def checked_font_size(size):
    if isinstance(size, bool) or not isinstance(size, (int, float)):
        raise BadInput(f"--font-size {size!r}: expected a number of points, e.g. --font-size 8")
    if not math.isfinite(size) or not MIN_FONT_SIZE <= size <= MAX_FONT_SIZE:
        raise BadInput(f"--font-size {size:g}: expected between {MIN_FONT_SIZE:g} and {MAX_FONT_SIZE:g} points")
    return float(size)


def parse_window(text):
    return checked_window(_numbers(text, "--window", 2, "0,5"))


def checked_window(window):
    try:
        t0, t1 = (float(v) for v in window)
    except (TypeError, ValueError):
        raise BadInput(f"window {window!r}: expected (t0, t1), e.g. (0, 5)") from None
    if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
        raise BadInput(f"--window {t0:g},{t1:g}: expected a start before the end, e.g. --window 0,5")
    return (t0, t1)


def parse_scale(text):
    if text in ("each", "shared"):
        return text
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = float("nan")
    if not (math.isfinite(value) and value > 0):
        raise BadInput(f"--scale {text}: expected each, shared or a positive number (the colour scale is +-number)")
    return value


def checked_scale(scale):
    if isinstance(scale, str):
        return parse_scale(scale)
    if isinstance(scale, bool) or not isinstance(scale, (int, float)):
        raise BadInput(f"scale {scale!r}: expected 'each', 'shared' or a positive number")
    return parse_scale(str(float(scale)))


def paper_options(title=True, size=None, font_size=None, window=None, log=False, scale="each"):
    """PaperOptions from Python values, checked as the command line's are."""
    for name, value in (("title", title), ("log", log)):
        if not isinstance(value, bool):
            raise BadInput(f"{name} {value!r}: expected True or False")
    return PaperOptions(title=title, size=None if size is None else checked_size(size),
                        font_size=None if font_size is None else checked_font_size(font_size),
                        window=None if window is None else checked_window(window), log=log,
                        scale=checked_scale(scale))


def add_paper_arguments(parser, scale=False):
    """The paper options on a script's command line (scale: also --scale, for plate snapshots)."""
    parser.add_argument("--no-title", action="store_true", help="no figure title (a paper's caption names it)")
    parser.add_argument("--size", metavar="W,H", help=f"figure size in inches, e.g. 3.4,2.4 ({MIN_SIZE:g} to "
                        f"{MAX_SIZE:g})")
    parser.add_argument("--font-size", metavar="PT", help=f"font size in points for every text (default 10; "
                        f"{MIN_FONT_SIZE:g} to {MAX_FONT_SIZE:g})")
    parser.add_argument("--window", metavar="T0,T1", help="draw the times T0 to T1 only")
    parser.add_argument("--log", action="store_true", help="the signal axis on a log scale (signed signals: "
                        "symmetric log)")
    if scale:
        parser.add_argument("--scale", default="each", metavar="each|shared|S",
                            help="a plate's colour scale: each snapshot its own +-max|z| (each, the default), "
                            "one for all (shared), or +-S")


def options_from_arguments(args):
    """PaperOptions from add_paper_arguments' arguments; raises BadInput for a bad value."""
    return PaperOptions(title=not args.no_title,
                        size=None if args.size is None else parse_size(args.size),
                        font_size=None if args.font_size is None else parse_font_size(args.font_size),
                        window=None if args.window is None else parse_window(args.window),
                        log=args.log, scale=parse_scale(getattr(args, "scale", "each")))


# ----------------------------------------------------------------------------------------------
# Files

def read_isolated(script, path, read):
    """read(path), done first in a forked child: byte damage can make libhdf5 itself crash or loop
    (a segmentation fault in its global heap reader), which would take this process down with a
    traceback-less signal. A child that dies, or takes longer than a minute plus a second per
    20 MB of file (a read at a fifth of a slow disk's speed), is one error line here; otherwise the
    read is done again here, where its Python-level errors are reported as usual."""
    try:
        limit = 60 + os.path.getsize(path) // 20_000_000
    except OSError:
        limit = 60
    if hasattr(os, "fork"):
        child = os.fork()
        if child == 0:
            try:
                os.dup2(os.open(os.devnull, os.O_WRONLY), 2)  # the parent reports what goes wrong
                faulthandler.disable()  # (pytest's would print the crash it expects)
                signal.signal(signal.SIGALRM, signal.SIG_DFL)
                signal.alarm(limit)
                read(path)
            except BaseException:  # noqa: B036 - the read here reports these
                pass
            os._exit(0)
        _, status = os.waitpid(child, 0)
        # The child ends with 0 only when the read returned or raised: a signal, or another status
        # (a sanitizer's runtime turns the crash into exit 1), is the crash.
        if os.WIFSIGNALED(status):
            number = os.WTERMSIG(status)
            fail(script, f"{path}: " + (f"reading it did not finish within {limit} s" if number == signal.SIGALRM else
                                        f"reading it crashed libhdf5 ({signal.Signals(number).name})") +
                 ": the file is damaged; run the scenario again")
        if os.waitstatus_to_exitcode(status) != 0:
            fail(script, f"{path}: reading it crashed libhdf5 (the reading process ended with status "
                         f"{os.waitstatus_to_exitcode(status)}): the file is damaged; run the scenario again")
    return read(path)


def output_format(path):
    """The format of an output file from its extension; refuses anything but png, pdf, svg."""
    extension = os.path.splitext(str(path))[1].lower().lstrip(".")
    if extension not in FORMATS:
        raise BadInput(f"{path}: unknown figure format '{extension}'; expected .png, .pdf or .svg")
    return extension


def save(figure, path, options=None, close=True):
    """Writes the figure in the format its extension names (and closes it unless close=False)."""
    kind = output_format(path)
    with style(options):
        figure.savefig(path, dpi=PNG_DPI if kind == "png" else None)
    if close:
        plt.close(figure)


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def title_of(attributes, fallback):
    """The scenario's name (root attribute scenario_name), else its file's stem."""
    name = text(attributes.get("scenario_name", ""))
    if name:
        return name
    scenario_file = text(attributes.get("scenario_file", ""))
    return os.path.splitext(os.path.basename(scenario_file))[0] if scenario_file else fallback


def time_label(run):
    """'time t [s]': the unit of the run file's times (docs/hdf5-layout.md)."""
    return with_units("time $t$", run.get("t_units", ""))


def with_units(label, units):
    """'w(t)' without units or with '1' (nondimensional) stays 'w(t)'; others get ' [units]'."""
    units = text(units or "")
    return label if units in ("", "1") else f"{label} [{units}]"


def design_label(method, law):
    """A legend entry for a design: the method and the law it realizes, shortened to its name.

    'sylvester' + 'Theorem 3.4 state feedback with the Remark 3.8 input filter p/(s + p), p = 1'
      -> 'Sylvester: Theorem 3.4 state feedback (+ Remark 3.8 filter)'
    'backstepping' + 'docs/backstepping.md §2a heat actuator (Krstic 2009 SCL) [derived]'
      -> 'backstepping: heat actuator (Krstic 2009 SCL)'
    """
    law = text(law)
    method = text(method)
    name = "Sylvester" if method == "sylvester" else method
    if not law:
        return name
    short = re.sub(r"^docs/\S+\s+§\S+\s+", "", law)  # the doc reference is for readers of the docs
    short = re.sub(r"\s*\[[^\]]*\]$", "", short)
    filtered = " with the Remark 3.8 input filter" in short
    short = re.split(r" with | \(\d+ PDE mode", short)[0]
    if filtered:
        short += " (+ Remark 3.8 filter)"
    return f"{name}: {short}"


def design_style(index):
    return DESIGN_STYLES[index % len(DESIGN_STYLES)]


def plot_design(axes, t, values, index, label, semilog=False):
    """One design's curve: its colour, line style and markers (about 12 along the curve)."""
    style_ = design_style(index)
    draw = axes.semilogy if semilog else axes.plot
    every = max(1, len(t) // 12)
    return draw(t, values, color=style_["color"], linestyle=style_["linestyle"], marker=style_["marker"],
                markevery=(index * every // MAX_CURVES + every // 2, every), markersize=4, label=label)


def centred_norm(values, halfrange=None):
    """A colour scale centred on 0 and symmetric: white is 0, a decayed profile is white. Its
    half-range is `halfrange`, else max |values| (1 for a profile that is 0 everywhere)."""
    if halfrange is None:
        halfrange = max_abs(values)
    return matplotlib.colors.CenteredNorm(vcenter=0.0, halfrange=halfrange if halfrange > 0 else 1.0)


def max_abs(values):
    finite = np.asarray(values)[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else 0.0


def key_label(key_path):
    """'perturb.generator_scale' -> 'generator_scale (perturb)': the key first, its section after."""
    parts = key_path.split(".")
    return parts[-1] if len(parts) == 1 else f"{parts[-1]} ({'.'.join(parts[:-1])})"


def metric_label(name):
    return METRIC_LABELS.get(name, name.replace("_", " "))


def number_text(value):
    """A value for a title or a tick: 5, 0.35, 0.0123 (3 significant digits)."""
    return f"{value:.3g}"


def time_text(t):
    """A time for a title: 5, 0.35, 12.5 (shortest of 6 significant digits)."""
    return f"{t:.6g}"


def symmetric_log(axes, values):
    """A signed signal's axis on a symmetric log scale, linear within 1e-4 of its largest value:
    four decades of a decay stay visible on both sides of 0."""
    largest = max_abs(values)
    axes.set_yscale("symlog", linthresh=1e-4 * largest if largest > 0 else 1.0)
    finite = np.asarray(values)[np.isfinite(values)]
    if finite.size and finite.min() >= 0:  # one-signed: no empty decades on the other side of 0
        axes.set_ylim(bottom=0.0)
    elif finite.size and finite.max() <= 0:
        axes.set_ylim(top=0.0)


# ----------------------------------------------------------------------------------------------
# One run: read from a run file or from a Dataset (pdeode.run, pdeode.open_run)

def _two_d(values):
    values = np.asarray(values)
    return values.reshape(values.shape[0], -1)


def run_from_file(path):
    """A run file's signals and first profile, as the run figure draws them (docs/hdf5-layout.md).
    Raises BadInput for a file that is not a run file or is damaged."""
    import h5py  # only run files need it
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        raise BadInput(f"{path}: cannot open as HDF5 ({error})") from None
    try:
        status = text(run.attrs.get("status", "?"))
    except (OSError, RuntimeError, KeyError, ValueError):
        status = "unreadable"
    try:
        return _read_open_run(run, path)
    except (OSError, RuntimeError, KeyError, ValueError) as error:
        if isinstance(error, BadInput):
            raise
        # A full disk or a killed writer leaves metadata that points past the end of the file.
        raise BadInput(f"{path}: damaged or incomplete run file (status '{status}'; "
                       f"{str(error).splitlines()[0]}); run the scenario again") from None


def _read_open_run(run, path):
    with run:
        if "trajectory" not in run:
            status = text(run.attrs.get("status", "?"))
            raise BadInput(f"{path}: no /trajectory group (status '{status}': " +
                           ("a design-only file?)" if status == "complete" else "the run was cut short; run it again)"))
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        # A PDE alone (regulation without a plant) has no plant state: its tracked signal is e.
        tracked = trajectory["error" if observer else "w" if "w" in trajectory else "regulation_error"]
        signal_ = trajectory["y" if observer else "u"]
        data = {
            "t": trajectory["t"][:].reshape(-1),  # layout 2: 1-D; layout 1: (T, 1)
            "t_units": text(trajectory["t"].attrs.get("units", "")),
            "observer": observer,
            "tracked": tracked[:],
            "tracked_units": tracked.attrs.get("units", ""),
            "signal": signal_[:],
            "signal_units": signal_.attrs.get("units", ""),
            "status": text(run.attrs.get("status", "?")),
            "title": title_of(run.attrs, path),
            "law": design_label(run["design"].attrs.get("method", ""), run["design"].attrs.get("law", ""))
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
                               "units": profile.attrs.get("units", ""),
                               "x_units": text(group["x"].attrs.get("units", "")) if "x" in group else ""}
            if values.ndim == 3:  # a plate: (t, y, x) on the dimension scales z/y and z/x
                axis_x = group["x"] if "x" in group else run["grid/x"]
                axis_y = group["y"] if "y" in group else run["grid/y"]
                data["profile"].update({"plate": True, "x": axis_x[:], "y": axis_y[:],
                                        "x_units": axis_x.attrs.get("units", ""),
                                        "y_units": axis_y.attrs.get("units", "")})
    return data


def run_from_dataset(dataset):
    """The same from an xarray.Dataset of pdeode.run or pdeode.open_run (python/pdeode/_runfile.py:
    a plate's y axis is profile_y there, and profiles stored every k-th output are on t_profile)."""
    variables = getattr(dataset, "data_vars", None)
    if variables is None or "t" not in dataset.coords or \
            not any(name in variables for name in ("w", "error", "regulation_error")):
        raise BadInput("plot: expected a run Dataset (from pdeode.run or pdeode.open_run) with t and w, error or "
                       "regulation_error")
    observer = "error" in variables
    tracked = "error" if observer else "w" if "w" in variables else "regulation_error"
    signal_ = "y" if observer else "u"
    attributes = dataset.attrs

    def units(name):
        return dataset[name].attrs.get("units", "")

    # pdeode.run's summary (JSON text: design_method, law, ...) names the design; open_run's has none.
    summary = attributes.get("summary")
    if isinstance(summary, str):
        try:
            summary = json.loads(summary)
        except ValueError:
            summary = None
    summary = summary if isinstance(summary, dict) else {}
    method, law = summary.get("design_method"), summary.get("law")
    data = {
        "t": np.asarray(dataset["t"].values).reshape(-1),
        "t_units": units("t"),
        "observer": observer,
        "tracked": _two_d(dataset[tracked].values),
        "tracked_units": units(tracked),
        "signal": _two_d(dataset[signal_].values),
        "signal_units": units(signal_),
        "status": text(attributes.get("status", "?")),
        "title": title_of(attributes, "run"),
        "law": design_label(method, law or "") if isinstance(method, str) and method else "",
        "profile": None,
        "regulation": None,
    }
    if "regulation_error" in variables and "reference" in variables:
        data["regulation"] = {"e": _two_d(dataset["regulation_error"].values),
                              "r": _two_d(dataset["reference"].values), "units": units("regulation_error")}
    names = sorted(name for name in variables if dataset[name].dims[-1:] == ("x",) and
                   dataset[name].dims[0] in ("t", "t_profile") and dataset[name].ndim in (2, 3))
    if names:
        profile = dataset[names[0]]
        data["profile"] = {"name": names[0], "t": np.asarray(dataset[profile.dims[0]].values),
                           "x": np.asarray(dataset["x"].values), "values": np.asarray(profile.values),
                           "units": profile.attrs.get("units", ""), "x_units": units("x")}
        if profile.ndim == 3:
            axis_y = dataset[profile.dims[1]]
            data["profile"].update({"plate": True, "y": np.asarray(axis_y.values),
                                    "x_units": dataset["x"].attrs.get("units", ""),
                                    "y_units": axis_y.attrs.get("units", "")})
    return data


def windowed(run, window):
    """The run restricted to the times of `window` (t0, t1): the rows inside it. At least two
    output times must lie inside; a profile keeps its rows inside (possibly none)."""
    if window is None:
        return run
    t0, t1 = window
    t = run["t"]
    slack = 1e-9 * max(1.0, abs(t[-1] - t[0])) if t.size else 0.0
    inside = (t >= t0 - slack) & (t <= t1 + slack)
    if np.count_nonzero(inside) < 2:
        raise BadInput(f"--window {time_text(t0)},{time_text(t1)}: fewer than two stored times inside; the run "
                       f"spans [{time_text(t[0]) if t.size else '?'}, {time_text(t[-1]) if t.size else '?'}]")
    cut = dict(run)
    cut["t"] = t[inside]
    rows = np.flatnonzero(inside)
    cut["tracked"] = run["tracked"][rows[rows < run["tracked"].shape[0]]]
    cut["signal"] = run["signal"][rows[rows < run["signal"].shape[0]]]
    if run["regulation"] is not None:
        kept = rows[rows < run["regulation"]["e"].shape[0]]
        cut["regulation"] = dict(run["regulation"], e=run["regulation"]["e"][kept], r=run["regulation"]["r"][kept])
    if run["profile"] is not None:
        profile = run["profile"]
        keep = (profile["t"] >= t0 - slack) & (profile["t"] <= t1 + slack)
        cut["profile"] = dict(profile, t=profile["t"][keep], values=profile["values"][keep])
    cut["window"] = (t0, t1)
    return cut


# ----------------------------------------------------------------------------------------------
# One run: the figure

PANELS = ("state", "norm", "input", "profile")
# A plate's default snapshots, as fractions of the time span drawn: closer together early, where a
# closed loop's profile changes fastest (Example 5.1 through the plate: at rest, heated, cooled, decaying).
SNAPSHOT_FRACTIONS = (0.0, 0.1, 0.25, 0.5, 1.0)
SNAPSHOT_COLUMNS = 5  # more snapshots than this wrap onto further rows
MAX_SNAPSHOTS = 12
# The diverging map, sampled finely: matplotlib's 256 levels are about 1/100 of the map apart in
# each of red and blue halves, coarser than a smooth profile of a few per cent of variation needs.
PROFILE_MAP = plt.get_cmap("RdBu_r").resampled(4096)


def is_plate(run):
    return run["profile"] is not None and run["profile"].get("plate", False)


def plate_stored(profile):
    values = profile["values"]
    return values.shape[0] >= 1 and values.shape[1:] == (profile["y"].size, profile["x"].size)


def draw_tracking(axes, run, options):
    regulation = run["regulation"]
    t = run["t"][:regulation["e"].shape[0]]
    count = regulation["e"].shape[1]
    for i in range(count):
        index = f"_{i + 1}" if count > 1 else ""
        axes.plot(t, regulation["e"][:, i] + regulation["r"][:, i], color=f"C{i}", label=f"$y{index}$")
        axes.plot(t, regulation["r"][:, i], color=f"C{i}", linestyle="--", linewidth=1.0, label=f"$r{index}$")
    if options.log:
        symmetric_log(axes, np.concatenate([(regulation["e"] + regulation["r"]).ravel(), regulation["r"].ravel()]))
    axes.set_ylabel(with_units("regulated output $y(t)$, reference $r(t)$", regulation["units"]))
    # y_i above r_i, one column per channel, out of the curves' way where matplotlib finds room.
    axes.legend(ncol=count, fontsize="small", framealpha=0.9, loc="best")


def draw_state(axes, run, options):
    if run["regulation"] is not None:
        draw_tracking(axes, run, options)
        return
    symbol = "e" if run["observer"] else "w"
    for i in range(run["tracked"].shape[1]):
        label = f"${symbol}_{i + 1} = w_{i + 1} - \\hat w_{i + 1}$" if run["observer"] else f"$w_{i + 1}$"
        axes.plot(run["t"][:run["tracked"].shape[0]], run["tracked"][:, i], linestyle=COMPONENT_STYLES[i % 4],
                  label=label)
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    if options.log:
        symmetric_log(axes, run["tracked"])
    axes.set_ylabel(with_units("estimation error $e(t)$" if run["observer"] else "plant state $w(t)$",
                               run["tracked_units"]))
    axes.legend()


def draw_norm(axes, run, options):
    if run["regulation"] is not None:
        norm = np.linalg.norm(run["regulation"]["e"], axis=1)
        # e(0) is often exactly 0 (a plant that starts on its reference): the axis starts at the
        # smallest positive value shown, at most twelve decades below the peak.
        positive = norm[np.isfinite(norm) & (norm > 0)]
        axes.semilogy(run["t"][:norm.size], np.where(norm > 0, norm, np.nan), color="C0")
        if positive.size:
            axes.set_ylim(bottom=max(positive.min(), 1e-12 * positive.max()) / 2)
        axes.set_ylabel(with_units("$\\|e(t)\\| = \\|y(t) - r(t)\\|$", run["regulation"]["units"]))
        axes.grid(which="both", alpha=0.3)
        return
    symbol = "e" if run["observer"] else "w"
    axes.semilogy(run["t"][:run["tracked"].shape[0]], np.maximum(np.linalg.norm(run["tracked"], axis=1), 1e-300),
                  color="C0")
    axes.set_ylabel(with_units(f"$\\|{symbol}(t)\\|$", run["tracked_units"]))
    axes.grid(which="both", alpha=0.3)


def draw_input(axes, run, options):
    symbol = "y" if run["observer"] else "u"
    count = run["signal"].shape[1]
    for i in range(count):
        label = f"${symbol}_{i + 1}$" if count > 1 else f"${symbol}$"
        axes.plot(run["t"][:run["signal"].shape[0]], run["signal"][:, i], linestyle=COMPONENT_STYLES[i % 4],
                  color=f"C{i + 2}", label=label)
    if options.log:
        symmetric_log(axes, run["signal"])
    axes.set_ylabel(with_units("measured output $y(t)$" if run["observer"] else "control $u(t)$",
                               run["signal_units"]))
    if count > 1:
        axes.legend()


def no_profile(axes):
    axes.set_axis_off()
    axes.text(0.5, 0.5, "no PDE profile stored", ha="center", va="center", transform=axes.transAxes)


def draw_profile(figure, axes, run, options):
    """A 1-D profile over all times drawn (one image: one scale, ±max |z|, or ±the number --scale gives)."""
    profile = run["profile"]
    if profile is None or profile["values"].shape[0] < 2 or profile["values"].shape[1] != profile["x"].size:
        no_profile(axes)
        return
    axes.grid(False)
    halfrange = options.scale if isinstance(options.scale, float) else None
    image = axes.pcolormesh(profile["x"], profile["t"], profile["values"], shading="gouraud", cmap=PROFILE_MAP,
                            norm=centred_norm(profile["values"], halfrange),
                            rasterized=profile["values"].size > 20000)
    figure.colorbar(image, ax=axes, label=with_units(f"{profile['name']}$(x, t)$", profile["units"]),
                    extend="both" if halfrange is not None and max_abs(profile["values"]) > halfrange else "neither")
    axes.set_xlabel(with_units("position $x$", profile.get("x_units", "")))
    axes.set_ylabel(time_label(run))


def parse_times(text_):
    try:
        times = [float(item) for item in str(text_).split(",") if item.strip()]
    except ValueError:
        raise BadInput(f"--times {text_}: expected times separated by commas, e.g. --times 0,5,10") from None
    return checked_times(times, text_)


def checked_times(times, shown=None):
    shown = ",".join(map(str, times)) if shown is None else shown
    try:
        times = [float(t) for t in times]
    except (TypeError, ValueError):
        raise BadInput(f"--times {shown}: expected times, e.g. --times 0,5,10") from None
    if not times or not all(math.isfinite(t) for t in times):
        raise BadInput(f"--times {shown}: expected finite times separated by commas, e.g. --times 0,5,10")
    if len(times) > MAX_SNAPSHOTS:
        raise BadInput(f"--times: {len(times)} times; a figure holds at most {MAX_SNAPSHOTS} snapshots "
                       "(for the whole evolution, --animate)")
    return times


def snapshot_rows(profile, times, note):
    """The stored profile rows nearest to the requested times (default: SNAPSHOT_FRACTIONS of the span).

    Times outside the stored range are refused; a time that is not a stored row is moved to the
    nearest one, and note() is told so."""
    t = profile["t"]
    if times is None:
        return sorted({int(np.argmin(np.abs(t - (t[0] + f * (t[-1] - t[0]))))) for f in SNAPSHOT_FRACTIONS})
    slack = 1e-9 * max(1.0, abs(t[-1] - t[0]))
    outside = [time for time in times if time < t[0] - slack or time > t[-1] + slack]
    if outside:
        raise BadInput(f"--times {','.join(time_text(time) for time in outside)}: outside the stored profile times "
                       f"[{time_text(t[0])}, {time_text(t[-1])}]")
    rows = [int(np.argmin(np.abs(t - time))) for time in sorted(times)]
    moved = [(time, t[row]) for time, row in zip(sorted(times), rows) if abs(t[row] - time) > slack]
    if moved:
        note("--times: not stored profile rows, drawn at the nearest: "
             + ", ".join(f"{time_text(a)} -> {time_text(b)}" for a, b in moved))
    return sorted(set(rows))


def profile_label(profile):
    arguments = "(x, y, t)" if profile.get("plate") else "(x, t)"
    return with_units(f"{profile['name']}${arguments}$", profile["units"])


def plate_image(axes, profile, values, norm):
    """One snapshot z(x, y) on the plate's true axes, equal aspect, shaded smoothly between the
    nodes (Gouraud: the colour interpolated across each cell, as the finite volumes' profile is
    continuous), so a smooth profile is drawn smooth instead of in blocks."""
    x, y = profile["x"], profile["y"]
    axes.grid(False)
    image = axes.pcolormesh(x, y, values, shading="gouraud", cmap=PROFILE_MAP, norm=norm,
                            rasterized=values.size > 20000)
    axes.set_xlim(x[0], x[-1])
    axes.set_ylim(y[0], y[-1])
    axes.set_aspect("equal")
    for axis, nodes in ((axes.xaxis, x), (axes.yaxis, y)):  # the edges and the middle, in few digits:
        axis.set_major_locator(matplotlib.ticker.FixedLocator([nodes[0], (nodes[0] + nodes[-1]) / 2, nodes[-1]]))
        axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda value, _: f"{value:.3g}"))
    return image


def bound_text(profile, largest):
    """A snapshot's own scale, under its time: '|z| ≤ 0.824', or 'z = 0' for a profile at rest."""
    name = profile["name"]
    return f"|{name}| ≤ {number_text(largest)}" if largest > 0 else f"{name} = 0"


def snapshot_norms(profile, rows, scale):
    """Each snapshot's colour scale: its own ±max |z| ("each"), one for all ("shared"), or ±scale."""
    if scale == "each":
        return [centred_norm(profile["values"][row]) for row in rows]
    if scale == "shared":
        shared = centred_norm(profile["values"][rows])
        return [shared] * len(rows)
    return [centred_norm(None, float(scale))] * len(rows)


def scale_colorbar(container, axes, profile, scale, values, **keywords):
    """The colour bar of a plate's scale: z / max |z| from -1 to 1 for "each" (each snapshot states
    its max), else z in its units (with arrows when ±scale cuts the data off)."""
    if scale == "each":
        mappable = matplotlib.cm.ScalarMappable(matplotlib.colors.Normalize(-1.0, 1.0), PROFILE_MAP)
        name = profile["name"]
        bar = container.colorbar(mappable, ax=axes, label=f"{name} / max |{name}|", **keywords)
        bar.set_ticks([-1.0, -0.5, 0.0, 0.5, 1.0])
        return bar
    mappable = matplotlib.cm.ScalarMappable(snapshot_norms(profile, [0], scale)[0] if scale != "shared"
                                            else centred_norm(values), PROFILE_MAP)
    cut = not isinstance(scale, str) and max_abs(values) > float(scale)
    return container.colorbar(mappable, ax=axes, label=profile_label(profile), extend="both" if cut else "neither",
                              **keywords)


def draw_snapshots(container, run, rows, scale):
    """A plate's profile as snapshots z(x, y) at the given profile rows, in a row (wrapped after
    SNAPSHOT_COLUMNS), each titled with its time (and, on its own scale, its max |z|), and one
    colour bar; `container` is a figure or a subfigure. Returns the snapshots' axes."""
    profile = run["profile"]
    if not rows:
        no_profile(container.subplots())
        return []
    lines = math.ceil(len(rows) / SNAPSHOT_COLUMNS)
    columns = math.ceil(len(rows) / lines)  # 8 snapshots: two rows of 4, not 5 + 3
    grid = container.subplots(lines, columns, sharex=True, sharey=True, squeeze=False,
                              gridspec_kw={"wspace": 0.12}).ravel()
    norms = snapshot_norms(profile, rows, scale)
    for index, axes in enumerate(grid):
        if index >= len(rows):
            axes.set_axis_off()
            continue
        values = profile["values"][rows[index]]
        plate_image(axes, profile, values, norms[index])
        title = f"$t = {time_text(profile['t'][rows[index]])}$"
        axes.set_title(title + ("\n" + bound_text(profile, max_abs(values)) if scale == "each" else ""))
        if index % columns == 0:
            axes.set_ylabel(with_units("position $y$", profile["y_units"]))
        else:
            axes.tick_params(labelleft=False)
        if index + columns >= len(rows):  # the lowest snapshot of its column
            axes.set_xlabel(with_units("position $x$", profile["x_units"]))
        else:
            axes.tick_params(labelbottom=False)
    scale_colorbar(container, list(grid), profile, scale, profile["values"][rows], aspect=8 * lines)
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


def draw_panels(panels, figure, run, options):
    for name, axes in panels.items():
        if name == "state":
            draw_state(axes, run, options)
        elif name == "norm":
            draw_norm(axes, run, options)
        elif name == "input":
            draw_input(axes, run, options)
        else:
            draw_profile(figure, axes, run, options)
        if name != "profile":
            axes.set_xlabel(time_label(run))
            axes.set_xlim(*(run.get("window") or (run["t"][0], run["t"][-1])))


def status_text(run):
    return "" if run["status"] == "complete" else f"   [status: {run['status']}]"


def plate_figure(run, panel, times, options, note):
    """A plate's figures: the snapshots alone, or the state, norm and input above a row of snapshots.
    With options.size the figure has that size; otherwise its height is fitted to the plate."""
    profile = run["profile"]
    rows = snapshot_rows(profile, times, note) if plate_stored(profile) and profile["t"].size else []
    lines = max(1, math.ceil(len(rows) / SNAPSHOT_COLUMNS))
    extra = 0.3 if options.scale == "each" else 0.0  # the second title line
    if panel == "profile":
        width, height = options.size or (7.0, 0.6 + (1.6 + extra) * lines)  # a paper's text width
        figure = plt.figure(figsize=(width, height))
        if options.title:
            figure.suptitle(f"{run['title']}{status_text(run)}")
        snapshots = draw_snapshots(figure, run, rows, options.scale)
        if snapshots and options.size is None:
            fit_height(figure, figure, snapshots, lines, lambda delta: figure.set_size_inches(
                width, max(1.0, figure.get_size_inches()[1] + delta)))
        return figure
    top_height, bottom_height = 3.2, [0.6 + (1.6 + extra) * lines]
    width = 10.0
    if options.size is not None:
        width, total = options.size
        top_height, bottom_height = total * 0.55, [total * 0.45]
    figure = plt.figure(figsize=(width, top_height + bottom_height[0]))
    if options.title:
        figure.suptitle(" — ".join(part for part in (run["title"], run["law"]) if part) + status_text(run))
    layout = figure.add_gridspec(2, 1, height_ratios=(top_height, bottom_height[0]))
    top, bottom = figure.add_subfigure(layout[0]), figure.add_subfigure(layout[1])
    draw_panels(dict(zip(PANELS[:3], top.subplots(1, 3))), top, run, options)
    snapshots = draw_snapshots(bottom, run, rows, options.scale)

    def resize(delta):
        bottom_height[0] = max(1.0, bottom_height[0] + delta)
        layout.set_height_ratios((top_height, bottom_height[0]))
        figure.set_size_inches(width, top_height + bottom_height[0])

    if snapshots and options.size is None:
        fit_height(figure, bottom, snapshots, lines, resize)
    return figure


def run_figure(run, panel="all", times=None, options=PaperOptions(), note=print):
    """The figure of one run (run_from_file or run_from_dataset): the 2 x 2 grid (`all`), or one
    panel of PANELS alone; a plate's profile as snapshots at `times` (default: SNAPSHOT_FRACTIONS
    of the span drawn). note(text) is told when a time is moved to the nearest stored row."""
    if panel not in ("all",) + PANELS:
        raise BadInput(f"panel {panel!r}: expected one of all, {', '.join(PANELS)}")
    if times is not None:
        times = checked_times(times)
        if panel not in ("all", "profile"):
            raise BadInput("--times picks the profile's snapshots: it needs a figure with the profile panel "
                           "(--panel all or profile)")
        if not is_plate(run):
            raise BadInput("--times: the run holds no plate profile z(x, y, t); --times picks a plate's snapshots "
                           "(a 1-D profile is drawn over all times)")
    run = windowed(run, options.window)
    with style(options):
        if is_plate(run) and panel in ("all", "profile"):
            return plate_figure(run, panel, times, options, note)
        if panel == "all":
            figure, grid = plt.subplots(2, 2, figsize=options.size or (10, 6.5))
            panels = dict(zip(PANELS, grid.flat))
            if options.title:
                figure.suptitle(" — ".join(part for part in (run["title"], run["law"]) if part) + status_text(run))
        else:
            figure, single = plt.subplots(figsize=options.size or (4.8, 3.0))
            panels = {panel: single}
            if options.title:
                single.set_title(f"{run['title']}{status_text(run)}")
        draw_panels(panels, figure, run, options)
        return figure


# ----------------------------------------------------------------------------------------------
# One run: the profile over time (GIF, MP4)

MAX_FRAMES = 200  # an animation shows at most this many profile rows, evenly spaced
MOVIE_FORMATS = ("gif", "mp4")
MOVIE_DPI = 100
GIF_MAP_LEVELS = (104, 128)  # of a GIF's 256 colours: the whole map, the part a frame uses; 24 greys


def movie_format(path):
    """The format of an animation from its extension; MP4 also needs ffmpeg on the machine."""
    extension = os.path.splitext(str(path))[1].lower().lstrip(".")
    if extension not in MOVIE_FORMATS:
        raise BadInput(f"--animate {path}: unknown animation format '{extension}'; expected .gif or .mp4")
    if extension == "mp4" and not matplotlib.animation.writers.is_available("ffmpeg"):
        raise BadInput(f"--animate {path}: MP4 needs ffmpeg, which is not installed; write a .gif instead "
                       "or install ffmpeg (apt-get install ffmpeg)")
    return extension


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


def gif_palette(used=(0.0, 1.0)):
    """A plate's GIF frame's palette, 256 RGB colours (uint8): GIF_MAP_LEVELS[0] levels of the whole
    colour map (the colour bar), GIF_MAP_LEVELS[1] levels of the part `used` (fractions of the map)
    that the frame's profile spans, and greys (black to white: text, axes, background). A smooth
    profile spans a part of the map, so it gets levels much closer than an even palette gives."""
    whole, part = GIF_MAP_LEVELS
    levels = PROFILE_MAP(np.concatenate([np.linspace(0.0, 1.0, whole), np.linspace(*used, part)]))[:, :3]
    greys = np.repeat(np.linspace(0.0, 1.0, 256 - whole - part)[:, None], 3, axis=1)
    return np.round(255 * np.vstack([levels, greys])).astype(np.uint8)


def nearest_colours(rgb, palette):
    """An RGB image (h, w, 3) as the indices of its nearest palette colours (Euclidean in RGB), no
    dithering. Pillow's own mapping looks colours up in boxes of 4 x 4 x 4 levels, which merges the
    few levels a smooth profile's shades differ by; here each distinct colour of the frame (a few
    thousand) is matched exactly."""
    codes = (rgb[..., 0].astype(np.int32) << 16) | (rgb[..., 1].astype(np.int32) << 8) | rgb[..., 2]
    colours, inverse = np.unique(codes.ravel(), return_inverse=True)
    channels = np.stack([colours >> 16, (colours >> 8) & 255, colours & 255], axis=1)
    distances = ((channels[:, None, :] - palette[None, :, :].astype(np.int32)) ** 2).sum(axis=2)
    return distances.argmin(axis=1).astype(np.uint8)[inverse].reshape(codes.shape)


class PlateGifWriter(matplotlib.animation.PillowWriter):
    """matplotlib's PillowWriter with a palette of the colour map for each frame (gif_palette),
    each pixel mapped to its nearest palette colour without dithering (nearest_colours). Pillow's
    own palette per frame (median cut over the whole frame) bands a smooth profile into a few
    levels, which move from frame to frame; dithering would speckle it. `used` is the part of the
    map the next frame's profile spans."""

    def __init__(self, fps):
        super().__init__(fps=fps)
        self.used = (0.0, 1.0)

    def grab_frame(self, **savefig_kwargs):
        import PIL.Image  # Pillow: matplotlib's own dependency
        super().grab_frame(**savefig_kwargs)
        palette = gif_palette(self.used)
        frame = PIL.Image.fromarray(nearest_colours(np.asarray(self._frames[-1].convert("RGB")), palette), "P")
        frame.putpalette(palette.ravel().tolist())
        self._frames[-1] = frame


def animate(run, path, fps, options=PaperOptions()):
    """Writes the profile over time to `path` (.gif or .mp4): a plate's z(x, y) as an image on the
    options' scale (each frame on its own by default, its max stated in the title), a 1-D profile
    as the curve z(x) on one scale. Returns the number of frames."""
    profile = run["profile"]
    plate = is_plate(run)
    kind = movie_format(path)
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 0.02 <= fps <= 100):
        # GIF frame durations are whole milliseconds up to 65535: 0.02 to 100 frames per second.
        raise BadInput(f"--fps {fps:g}: expected between 0.02 and 100 frames per second")
    if profile is None or profile["values"].shape[0] < 2 or \
            (not plate_stored(profile) if plate else profile["values"].shape[1] != profile["x"].size):
        raise BadInput(f"--animate {path}: the run file stores no PDE profile over time to animate")
    rows = frame_rows(profile["values"].shape[0])
    values = profile["values"][rows]
    titles = frame_times(profile["t"][rows])
    heading = f"{run['title']}   " if options.title else ""
    with style(options):
        if plate:
            scale = options.scale
            norm = centred_norm(values, None if isinstance(scale, str) else float(scale))
            aspect = (profile["y"][-1] - profile["y"][0]) / (profile["x"][-1] - profile["x"][0])
            figure, axes = plt.subplots(figsize=(6.0, min(8.0, max(2.4, 4.4 * aspect + 1.2))))
            image = plate_image(axes, profile, values[0], norm)
            scale_colorbar(figure, axes, profile, scale, values)
            axes.set_xlabel(with_units("position $x$", profile["x_units"]))
            axes.set_ylabel(with_units("position $y$", profile["y_units"]))

            def update(frame):
                image.set_array(values[frame])
                bound = ""
                if scale == "each":
                    largest = max_abs(values[frame])
                    image.norm.halfrange = largest if largest > 0 else 1.0
                    bound = "   " + bound_text(profile, largest)
                axes.set_title(f"{heading}$t = {titles[frame]}${bound}{status_text(run)}")
            update(0)
            fit_height(figure, figure, [axes], 1, lambda delta: figure.set_size_inches(
                6.0, max(1.5, figure.get_size_inches()[1] + delta)))
        else:
            halfrange = options.scale if isinstance(options.scale, float) else max_abs(values) or 1.0
            figure, axes = plt.subplots(figsize=(6.0, 3.6))
            axes.axhline(0.0, color="0.6", linewidth=0.6)
            (curve,) = axes.plot(profile["x"], values[0], color="C0")
            axes.set_xlim(profile["x"][0], profile["x"][-1])
            axes.set_ylim(-1.05 * halfrange, 1.05 * halfrange)  # fixed, centred on 0
            axes.set_xlabel(with_units("position $x$", profile.get("x_units", "")))
            axes.set_ylabel(profile_label(profile))

            def update(frame):
                curve.set_ydata(values[frame])
                axes.set_title(f"{heading}$t = {titles[frame]}${status_text(run)}")
        update(0)
        figure.set_dpi(MOVIE_DPI)
        figure.canvas.draw()
        figure.set_layout_engine("none")  # laid out once: the frames differ only in their data and time
        if kind == "mp4":
            writer = matplotlib.animation.FFMpegWriter(fps=fps)
        else:
            writer = PlateGifWriter(fps) if plate else matplotlib.animation.PillowWriter(fps=fps)
        with writer.saving(figure, str(path), MOVIE_DPI):
            for frame in range(len(rows)):
                update(frame)
                if isinstance(writer, PlateGifWriter):
                    span = image.norm(np.array([np.nanmin(values[frame]), np.nanmax(values[frame])]))
                    writer.used = tuple(float(f) for f in np.clip(np.ma.filled(span, 0.5), 0.0, 1.0))
                writer.grab_frame()
    plt.close(figure)
    return len(rows)


# ----------------------------------------------------------------------------------------------
# A comparison: one curve per design (pdeode compare)

def fitted_legend(axes, options):
    """A legend whose entries are wrapped to fit 80 % of the figure's width (a law's name is up to
    60 characters): at a paper column's 3.4 in, a long entry takes two lines instead of running
    off the figure."""
    import textwrap
    handles, labels = axes.get_legend_handles_labels()
    size = matplotlib.font_manager.FontProperties(size=plt.rcParams["legend.fontsize"]).get_size_in_points()
    width = axes.figure.get_size_inches()[0] * 72 * 0.8 - 30  # points, less the legend's line sample
    characters = max(12, int(width / (0.55 * size)))  # DejaVu Sans: about 0.55 em a character
    axes.legend(handles, [textwrap.fill(label, characters) for label in labels])


def compare_run_from_file(path):
    """A run file of `pdeode compare` as its overlay curves draw it."""
    import h5py
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        raise BadInput(f"{path}: cannot open as HDF5 ({error})") from None
    with run:
        if "trajectory" not in run:
            raise BadInput(f"{path}: no /trajectory group")
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        # A regulating run is compared by its regulation error e = y_reg - r (a PDE alone has no w).
        regulating = "regulation_error" in trajectory
        tracked = trajectory["error" if observer else "regulation_error" if regulating else "w"][:]
        design = run["design"].attrs if "design" in run else {}
        return {
            "label": design_label(design.get("method", path), design.get("law", "")),
            "status": text(run.attrs.get("status", "?")),
            "t": trajectory["t"][:].reshape(-1),
            "norm": np.linalg.norm(tracked, axis=1),
            "signal": trajectory["y"][:] if observer else trajectory["u"][:],
            "observer": observer,
            "regulating": regulating,
            "title": title_of(run.attrs, path),
        }


def _compare_window(run, window):
    if window is None:
        return run
    t = run["t"]
    inside = (t >= window[0]) & (t <= window[1])
    if np.count_nonzero(inside) < 2:
        raise BadInput(f"--window {time_text(window[0])},{time_text(window[1])}: fewer than two stored times "
                       f"inside; the run spans [{time_text(t[0])}, {time_text(t[-1])}]")
    return dict(run, t=t[inside], norm=run["norm"][inside], signal=run["signal"][inside])


def compare_figures(runs, options=PaperOptions()):
    """The two overlays of a comparison: the norm (log scale) and the input (or output), one
    curve per design. Returns (norm figure, signal figure)."""
    if len(runs) > MAX_CURVES:
        raise BadInput(f"{len(runs)} designs: an overlay tells at most {MAX_CURVES} apart")
    runs = [_compare_window(run, options.window) for run in runs]
    observer, title = runs[0]["observer"], runs[0]["title"]
    span = options.window or (runs[0]["t"][0], runs[0]["t"][-1])
    with style(options):
        norm_figure, axes = plt.subplots(figsize=options.size or (6.4, 4.0))
        for index, run in enumerate(runs):
            suffix = "" if run["status"] == "complete" else f" ({run['status']})"
            # e(0) = 0 where a plant starts on its reference: such samples are left out of the log scale.
            norm = (np.where(run["norm"] > 0, run["norm"], np.nan) if run["regulating"]
                    else np.maximum(run["norm"], 1e-300))
            plot_design(axes, run["t"], norm, index, run["label"] + suffix, semilog=True)
        axes.set_ylabel("estimation error $\\|w - \\hat w\\|$" if observer
                        else "regulation error $\\|e(t)\\| = \\|y - r\\|$" if runs[0]["regulating"]
                        else "plant state $\\|w(t)\\|$")
        axes.set_xlabel(time_label(runs[0]))
        axes.set_xlim(*span)
        axes.grid(which="both", alpha=0.3)
        if options.title:
            axes.set_title(title)
        fitted_legend(axes, options)

        signal_figure, axes = plt.subplots(figsize=options.size or (6.4, 4.0))
        for index, run in enumerate(runs):
            count = run["signal"].shape[1]
            for i in range(count):
                component = f" (${'y' if observer else 'u'}_{i + 1}$)" if count > 1 else ""
                plot_design(axes, run["t"], run["signal"][:, i], index, run["label"] + component)
        if options.log:
            symmetric_log(axes, np.concatenate([run["signal"].ravel() for run in runs]))
        axes.set_ylabel("measured output $y(t)$" if observer else "boundary input $u(t)$")
        axes.set_xlabel(time_label(runs[0]))
        axes.set_xlim(*span)
        if options.title:
            axes.set_title(title)
        fitted_legend(axes, options)
    return norm_figure, signal_figure


# ----------------------------------------------------------------------------------------------
# A batch: a metric against a swept key (pdeode report)

def as_number(value):
    try:
        return float(value)
    except ValueError:
        return None


def report_figure(header, rows, x_key, y_metric, options=PaperOptions()):
    """A batch's metric y_metric against the swept key x_key, one line per combination of the
    other swept keys (summary.csv's header and rows, docs/batch.md). Only complete runs are
    drawn; the title says how many are left out. Numeric values are placed on a numeric axis,
    anything else in the order of the file."""
    status_column = header.index("status")
    keys = header[1:status_column]
    x_column, y_column = header.index(x_key), header.index(y_metric)
    others = [header.index(key) for key in keys if key != x_key]
    complete = [row for row in rows if row[status_column] == "complete" and row[y_column] != ""]
    numeric = all(as_number(row[x_column]) is not None for row in complete)
    categories = []
    for row in rows:
        if row[x_column] not in categories:
            categories.append(row[x_column])
    groups = {}
    for row in complete:
        label = ", ".join(f"{header[c]}={row[c]}" for c in others)
        x = as_number(row[x_column]) if numeric else categories.index(row[x_column])
        if options.window is not None and numeric and not options.window[0] <= x <= options.window[1]:
            continue  # a report's window is on its swept key
        groups.setdefault(label, []).append((x, float(row[y_column])))
    if len(groups) > MAX_CURVES:
        raise BadInput(f"--x {x_key}: {len(groups)} lines (one per combination of the other swept keys); a figure "
                       f"tells at most {MAX_CURVES} apart: plot a smaller batch")
    values = [y for points in groups.values() for _, y in points]
    if options.log and values and min(values) <= 0:
        raise BadInput(f"--log: {y_metric} has values <= 0 (the smallest is {min(values):g}); a log scale needs "
                       "positive values")
    with style(options):
        figure, axes = plt.subplots(figsize=options.size or (6.4, 4.0))
        for index, (label, points) in enumerate(groups.items()):
            points.sort()
            style_ = design_style(index)
            axes.plot([p[0] for p in points], [p[1] for p in points], color=style_["color"],
                      linestyle=style_["linestyle"], marker=style_["marker"] or REPORT_FIRST_MARKER,
                      label=label or None)
        if not numeric:
            axes.set_xticks(range(len(categories)))
            axes.set_xticklabels(categories, rotation=30, ha="right")
        if options.log:
            axes.set_yscale("log")
        left_out = len(rows) - len(complete)
        note = f" ({left_out} run{'s' if left_out != 1 else ''} not complete, not shown)" if left_out else ""
        if options.title:
            axes.set_title(f"{metric_label(y_metric)} against {key_label(x_key)}{note}")
        axes.set_xlabel(key_label(x_key))
        axes.set_ylabel(metric_label(y_metric))
        if any(groups) and len(groups) > 6:  # many lines: the legend beside the axes, off the data
            axes.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.02, 0.5))
        elif any(groups) and len(groups) > 1:
            axes.legend(fontsize="small")
    return figure


# ----------------------------------------------------------------------------------------------
# pdeode.plot

def plot_dataset(dataset, output=None, panel="all", times=None, title=True, size=None, font_size=None,
                 window=None, log=False, scale="each"):
    """pdeode.plot: the figure tools/plot.py draws of a run, from its Dataset; saved to `output`
    (.png, .pdf, .svg) when given. Returns the matplotlib Figure (docs/python.md)."""
    try:
        options = paper_options(title=title, size=size, font_size=font_size, window=window, log=log, scale=scale)
        if output is not None:
            output_format(output)
            folder = os.path.dirname(os.path.abspath(str(output)))
            if not os.path.isdir(folder):
                raise BadInput(f"output {output}: the folder {folder} does not exist")
        figure = run_figure(run_from_dataset(dataset), panel, times, options,
                            note=lambda message: print(f"pdeode.plot: {message}", file=sys.stderr))
    except BadInput as error:  # the command line's option names, as Python's keywords
        message = str(error)
        for option in ("--font-size", "--size", "--window", "--scale", "--times"):
            if message.startswith(option):
                message = option[2:].replace("-", "_") + " =" + message[len(option):]
                break
        raise BadInput(f"plot: {message}") from None
    if output is not None:
        save(figure, str(output), options, close=False)
    return figure
