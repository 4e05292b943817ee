#!/usr/bin/python3
"""Plot a pdeode run file.

    tools/plot.py FILE.h5 [-o FIGURE.png]

Draws, from the layout in docs/hdf5-layout.md:
  - the plant state w(t) (actuator runs, the paper's Figure 2) or the estimation error
    e = w - w_hat (observer runs, the paper's Figure 3), with |.| on a log scale beside it;
  - the control u(t) (actuator runs) or the measured output y(t) (sensor runs);
  - the first PDE profile as a space-time image.
Uses Debian's python3-h5py and python3-matplotlib (installed by tools/setup.sh).
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_text_attribute(obj, name, default=""):
    value = obj.attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else str(value)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="a run file written by `pdeode run`")
    parser.add_argument("-o", "--output", help="PNG to write (default: FILE with .png)")
    args = parser.parse_args()
    output = args.output or (args.file[:-3] if args.file.endswith(".h5") else args.file) + ".png"
    try:
        run = h5py.File(args.file, "r")
    except OSError as error:
        sys.exit(f"plot.py: error: {args.file}: cannot open as HDF5 ({error})")
    with run:
        if "trajectory" not in run:
            sys.exit(f"plot.py: error: {args.file}: no /trajectory group (a design-only file?)")
        status = read_text_attribute(run, "status", "?")
        trajectory = run["trajectory"]
        t = trajectory["t"][:].reshape(-1)  # layout 2: 1-D; layout 1: (T, 1)
        observer = "error" in trajectory
        tracked = trajectory["error"][:] if observer else trajectory["w"][:]
        label = "e" if observer else "w"
        signal_name, signal = ("y", trajectory["y"][:]) if observer else ("u", trajectory["u"][:])
        profile_name, profile = None, None
        # Layout 2 keeps the profiles' axes t and x beside them in the z group.
        names = sorted(set(trajectory["z"].keys()) - {"t", "x"}) if "z" in trajectory else []
        if names:
            profile_name = names[0]
            profile = trajectory["z"][profile_name][:]
            # storage.profiles.every = k: profile row i is output row i k (a killed run's
            # datasets may also differ in length by a chunk).
            t_profile = t[:: int(trajectory["z"][profile_name].attrs.get("every", 1))]
            rows = min(t_profile.size, profile.shape[0])
            t_profile, profile = t_profile[:rows], profile[:rows]
        x = run["grid/x"][:] if "grid/x" in run else None
        title = read_text_attribute(run, "scenario_file", args.file)

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax = axes[0, 0]
    for i in range(tracked.shape[1]):
        ax.plot(t, tracked[:, i], label=f"${label}_{i + 1}$")
    ax.set_title("estimation error $w - \\hat w$" if observer else "plant state $w(t)$")
    ax.set_xlabel("t")
    ax.legend()
    ax.grid(alpha=0.3)

    ax = axes[0, 1]
    norm = np.linalg.norm(tracked, axis=1)
    ax.semilogy(t, np.maximum(norm, 1e-300))
    ax.set_title(f"$|{label}(t)|$")
    ax.set_xlabel("t")
    ax.grid(alpha=0.3, which="both")

    ax = axes[1, 0]
    for i in range(signal.shape[1]):
        ax.plot(t, signal[:, i], label=f"${signal_name}_{i + 1}$")
    ax.set_title("measured output $y(t)$" if observer else "control $u(t)$")
    ax.set_xlabel("t")
    ax.legend()
    ax.grid(alpha=0.3)

    ax = axes[1, 1]
    if profile is not None and x is not None and profile.shape[1] == x.size and profile.shape[0] > 1:
        image = ax.pcolormesh(x, t_profile, profile, shading="auto", cmap="RdBu_r")
        fig.colorbar(image, ax=ax)
        ax.set_title(f"PDE profile {profile_name}(x, t)")
        ax.set_xlabel("x")
        ax.set_ylabel("t")
    else:
        ax.set_axis_off()
    fig.suptitle(f"{title}   [status: {status}]")
    fig.savefig(output, dpi=110)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
