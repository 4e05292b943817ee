"""The figure conventions every pdeode plot script shares (plot.py, plot_compare.py,
plot_report.py; docs/figures.md): one style, file formats by extension, labels with the units the
run file states, designs told apart by line style and marker as well as colour and named by
their law, diverging colour maps centred on 0, the scenario's name as the title.

The scripts import it from their own folder (tools/ in a source tree, share/pdeode once built or
installed). Needs Debian's python3-matplotlib, python3-numpy and, for run files, python3-h5py.
"""
import faulthandler
import os
import re
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FORMATS = ("png", "pdf", "svg")
PNG_DPI = 200

# One style for every figure: a paper column is about 3.4 in wide, a slide twice that.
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
plt.rcParams.update(STYLE)

# Designs in one figure: colour, line style and marker all differ, so coinciding curves stay
# visible (a dashed line over a solid one) and a grey-scale print still tells them apart.
DESIGN_STYLES = [
    {"color": "C0", "linestyle": "-", "marker": None},
    {"color": "C3", "linestyle": "--", "marker": "o"},
    {"color": "C2", "linestyle": ":", "marker": "s"},
    {"color": "C4", "linestyle": "-.", "marker": "^"},
]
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


def fail(script, message):
    """One line on stderr and exit status 2: bad input, as for the pdeode host."""
    print(f"{script}: error: {message}", file=sys.stderr)
    sys.exit(2)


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


def output_format(script, path):
    """The format of an output file from its extension; refuses anything but png, pdf, svg."""
    extension = os.path.splitext(path)[1].lower().lstrip(".")
    if extension not in FORMATS:
        fail(script, f"{path}: unknown figure format '{extension}'; expected .png, .pdf or .svg")
    return extension


def save(figure, path, script):
    """Writes the figure in the format its extension names and closes it."""
    kind = output_format(script, path)
    figure.savefig(path, dpi=PNG_DPI if kind == "png" else None)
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


def with_units(label, units):
    """'w(t)' with units '1' (nondimensional, pdeode's models) stays 'w(t)'; others get ' [units]'."""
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
    style = design_style(index)
    draw = axes.semilogy if semilog else axes.plot
    every = max(1, len(t) // 12)
    return draw(t, values, color=style["color"], linestyle=style["linestyle"], marker=style["marker"],
                markevery=(index * every // len(DESIGN_STYLES) + every // 2, every), markersize=4, label=label)


def centred_norm(values):
    """A colour scale centred on 0 and symmetric: white is 0, a decayed profile is white."""
    finite = np.asarray(values)[np.isfinite(values)]
    half = float(np.max(np.abs(finite))) if finite.size else 1.0
    return matplotlib.colors.CenteredNorm(vcenter=0.0, halfrange=half if half > 0 else 1.0)


def key_label(key_path):
    """'perturb.generator_scale' -> 'generator_scale (perturb)': the key first, its section after."""
    parts = key_path.split(".")
    return parts[-1] if len(parts) == 1 else f"{parts[-1]} ({'.'.join(parts[:-1])})"


def metric_label(name):
    return METRIC_LABELS.get(name, name.replace("_", " "))
