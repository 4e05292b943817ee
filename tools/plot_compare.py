#!/usr/bin/python3
"""Overlay plots of the run files of one `pdeode compare`.

    tools/plot_compare.py RUN.h5 [RUN.h5 ...] -o PREFIX

Writes PREFIX_norm.png (|w(t)|, or the observer error |w - w_hat|, log scale) and PREFIX_u.png
(the PDE's boundary input u(t) of actuator runs, or the measured output y(t) of sensor runs),
one curve per design, labelled by the file's /design method attribute. The layout of the files
is docs/hdf5-layout.md. Uses Debian's python3-h5py and python3-matplotlib.
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text_attribute(obj, name, default=""):
    value = obj.attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else str(value)


def read_run(path):
    try:
        run = h5py.File(path, "r")
    except OSError as error:
        sys.exit(f"plot_compare.py: error: {path}: cannot open as HDF5 ({error})")
    with run:
        if "trajectory" not in run:
            sys.exit(f"plot_compare.py: error: {path}: no /trajectory group")
        trajectory = run["trajectory"]
        observer = "error" in trajectory
        tracked = trajectory["error"][:] if observer else trajectory["w"][:]
        signal = trajectory["y"][:] if observer else trajectory["u"][:]
        label = text_attribute(run["design"], "method", path) if "design" in run else path
        return {
            "label": label,
            "status": text_attribute(run, "status", "?"),
            "t": trajectory["t"][:].reshape(-1),
            "norm": np.linalg.norm(tracked, axis=1),
            "signal": signal,
            "observer": observer,
            "name": text_attribute(run, "scenario_file", path),
        }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="run files written by `pdeode compare`")
    parser.add_argument("-o", "--output", required=True, help="prefix of the PNG files")
    args = parser.parse_args()
    runs = [read_run(path) for path in args.files]
    observer = runs[0]["observer"]

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for run in runs:
        suffix = "" if run["status"] == "complete" else f" ({run['status']})"
        ax.semilogy(run["t"], np.maximum(run["norm"], 1e-300), label=run["label"] + suffix)
    ax.set_title(("$|w - \\hat w|(t)$" if observer else "$|w(t)|$") + f" — {runs[0]['name']}")
    ax.set_xlabel("t")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.savefig(args.output + "_norm.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for run in runs:
        for i in range(run["signal"].shape[1]):
            index = f"$_{i + 1}$" if run["signal"].shape[1] > 1 else ""
            ax.plot(run["t"], run["signal"][:, i], label=run["label"] + index)
    ax.set_title(("measured output $y(t)$" if observer else "boundary input $u(t)$") + f" — {runs[0]['name']}")
    ax.set_xlabel("t")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(args.output + "_u.png", dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}_norm.png and {args.output}_u.png")


if __name__ == "__main__":
    main()
