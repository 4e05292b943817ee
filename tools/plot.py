#!/usr/bin/python3
"""Plot a pdeode run file.

    tools/plot.py FILE.h5 [-o FIGURE.{png,pdf,svg}] [--panel all|state|norm|input|profile]

Panels, from the layout in docs/hdf5-layout.md:
  state    the plant state w(t) (actuator runs: the paper's Figure 2 for Example 5.1) or the
           estimation error e = w - w_hat (observer runs: the paper's Figure 3 for Example 5.2);
  norm     |w(t)| or |e(t)| on a log scale;
  input    the control u(t) (actuator runs) or the measured output y(t) (sensor runs);
  profile  the first PDE profile as a space-time image, its colour scale centred on 0.
`all` (the default) draws the four as a grid. The format follows the output's extension
(default: FILE with .png). Figure conventions: docs/figures.md.
"""
import argparse

import h5py
import matplotlib.pyplot as plt
import numpy as np

import pdeode_figures as figures

SCRIPT = "plot.py"
PANELS = ("state", "norm", "input", "profile")


def read_run(path):
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        figures.fail(SCRIPT, f"{path}: cannot open as HDF5 ({error})")
    with run:
        if "trajectory" not in run:
            figures.fail(SCRIPT, f"{path}: no /trajectory group (a design-only file?)")
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        tracked = trajectory["error" if observer else "w"]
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
        }
        # Layout 2 keeps the profiles' axes t and x beside them in the z group.
        names = sorted(set(trajectory["z"].keys()) - {"t", "x"}) if "z" in trajectory else []
        if names and "grid/x" in run:
            profile = trajectory["z"][names[0]]
            t_profile = trajectory["z/t"][:] if "t" in trajectory["z"] else data["t"]
            values = profile[:]
            rows = min(t_profile.size, values.shape[0])  # a killed run's datasets may differ by a chunk
            data["profile"] = {"name": names[0], "t": t_profile[:rows], "x": run["grid/x"][:], "values": values[:rows],
                               "units": profile.attrs.get("units", "")}
    return data


def draw_state(axes, run):
    symbol = "e" if run["observer"] else "w"
    for i in range(run["tracked"].shape[1]):
        label = f"${symbol}_{i + 1} = w_{i + 1} - \\hat w_{i + 1}$" if run["observer"] else f"$w_{i + 1}$"
        axes.plot(run["t"], run["tracked"][:, i], linestyle=figures.COMPONENT_STYLES[i % 4], label=label)
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    axes.set_ylabel(figures.with_units("estimation error $e(t)$" if run["observer"] else "plant state $w(t)$",
                                       run["tracked_units"]))
    axes.legend()


def draw_norm(axes, run):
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


def draw_profile(figure, axes, run):
    profile = run["profile"]
    if profile is None or profile["values"].shape[0] < 2 or profile["values"].shape[1] != profile["x"].size:
        axes.set_axis_off()
        axes.text(0.5, 0.5, "no PDE profile stored", ha="center", va="center", transform=axes.transAxes)
        return
    axes.grid(False)
    image = axes.pcolormesh(profile["x"], profile["t"], profile["values"], shading="auto", cmap="RdBu_r",
                            norm=figures.centred_norm(profile["values"]))
    figure.colorbar(image, ax=axes, label=figures.with_units(f"{profile['name']}$(x, t)$", profile["units"]))
    axes.set_xlabel("position $x$")
    axes.set_ylabel("time $t$")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="a run file written by `pdeode run`")
    parser.add_argument("-o", "--output", help="figure to write, .png, .pdf or .svg (default: FILE with .png)")
    parser.add_argument("--panel", choices=("all",) + PANELS, default="all",
                        help="one panel alone (e.g. --panel state for the paper's Figures 2 and 3), or all")
    args = parser.parse_args()
    output = args.output or (args.file[:-3] if args.file.endswith(".h5") else args.file) + ".png"
    figures.output_format(SCRIPT, output)
    run = read_run(args.file)
    status = "" if run["status"] == "complete" else f"   [status: {run['status']}]"

    if args.panel == "all":
        figure, grid = plt.subplots(2, 2, figsize=(10, 6.5))
        panels = dict(zip(PANELS, grid.flat))
        figure.suptitle(f"{run['title']} — {run['law']}{status}")
    else:
        figure, single = plt.subplots(figsize=(4.8, 3.0))
        panels = {args.panel: single}
        single.set_title(f"{run['title']}{status}")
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
    figures.save(figure, output, SCRIPT)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
