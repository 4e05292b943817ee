#!/usr/bin/python3
"""Overlay plots of the run files of one `pdeode compare`.

    tools/plot_compare.py RUN.h5 [RUN.h5 ...] -o PREFIX [--format png|pdf|svg]

Writes PREFIX_norm.<format> (|w(t)|, the observer error |w - w_hat|, or a regulating run's
|e(t)| = |y - r|, log scale) and
PREFIX_u.<format> (the PDE's boundary input u(t) of actuator runs, or the measured output y(t)
of sensor runs), one curve per design, named by the law it realizes (the file's /design method
and law) and told apart by colour, line style and marker. The layout of the files is
docs/hdf5-layout.md; the figure conventions docs/figures.md.
"""
import argparse

import h5py
import matplotlib.pyplot as plt
import numpy as np

import pdeode_figures as figures

SCRIPT = "plot_compare.py"


def read_run(path):
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        figures.fail(SCRIPT, f"{path}: cannot open as HDF5 ({error})")
    with run:
        if "trajectory" not in run:
            figures.fail(SCRIPT, f"{path}: no /trajectory group")
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        # A regulating run is compared by its regulation error e = y_reg - r (a PDE alone has no w).
        regulating = "regulation_error" in trajectory
        tracked = trajectory["error" if observer else "regulation_error" if regulating else "w"][:]
        design = run["design"].attrs if "design" in run else {}
        return {
            "label": figures.design_label(design.get("method", path), design.get("law", "")),
            "status": figures.text(run.attrs.get("status", "?")),
            "t": trajectory["t"][:].reshape(-1),
            "norm": np.linalg.norm(tracked, axis=1),
            "signal": trajectory["y"][:] if observer else trajectory["u"][:],
            "observer": observer,
            "regulating": regulating,
            "title": figures.title_of(run.attrs, path),
        }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="run files written by `pdeode compare`")
    parser.add_argument("-o", "--output", required=True, help="prefix of the figure files")
    parser.add_argument("--format", choices=figures.FORMATS, default="png", help="file format (default png)")
    args = parser.parse_args()
    runs = [figures.read_isolated(SCRIPT, path, read_run) for path in args.files]
    observer = runs[0]["observer"]
    title = runs[0]["title"]

    figure, axes = plt.subplots(figsize=(6.4, 4.0))
    for index, run in enumerate(runs):
        suffix = "" if run["status"] == "complete" else f" ({run['status']})"
        # e(0) = 0 where a plant starts on its reference: such samples are left out of the log scale.
        norm = np.where(run["norm"] > 0, run["norm"], np.nan) if run["regulating"] else np.maximum(run["norm"], 1e-300)
        figures.plot_design(axes, run["t"], norm, index, run["label"] + suffix, semilog=True)
    axes.set_ylabel("estimation error $\\|w - \\hat w\\|$" if observer
                    else "regulation error $\\|e(t)\\| = \\|y - r\\|$" if runs[0]["regulating"] else "plant state $\\|w(t)\\|$")
    axes.set_xlabel("time $t$")
    axes.set_xlim(runs[0]["t"][0], runs[0]["t"][-1])
    axes.grid(which="both", alpha=0.3)
    axes.set_title(title)
    axes.legend()
    norm_file = f"{args.output}_norm.{args.format}"
    figures.save(figure, norm_file, SCRIPT)

    figure, axes = plt.subplots(figsize=(6.4, 4.0))
    for index, run in enumerate(runs):
        count = run["signal"].shape[1]
        for i in range(count):
            component = f" (${'y' if observer else 'u'}_{i + 1}$)" if count > 1 else ""
            figures.plot_design(axes, run["t"], run["signal"][:, i], index, run["label"] + component)
    axes.set_ylabel("measured output $y(t)$" if observer else "boundary input $u(t)$")
    axes.set_xlabel("time $t$")
    axes.set_xlim(runs[0]["t"][0], runs[0]["t"][-1])
    axes.set_title(title)
    axes.legend()
    signal_file = f"{args.output}_u.{args.format}"
    figures.save(figure, signal_file, SCRIPT)
    print(f"wrote {norm_file} and {signal_file}")


if __name__ == "__main__":
    main()
