#!/usr/bin/env python3
"""The paper's Figures 2 and 3 as single panels, from the scenarios of its Examples 5.1 and 5.2.

    PYTHONPATH=build/release/python python3 examples/paper_figure.py 2 [-o figure2.pdf]
    PYTHONPATH=build/release/python python3 examples/paper_figure.py 3 [-o figure3.pdf]

Figure 2: the plant state w = [w1, w2] of Example 5.1 under the output-feedback controller of
Theorem 3.7 (an oscillator driven through a Neumann-Neumann heat rod).
Figure 3: the estimation error e = w - w_hat of Example 5.2 with the observer of Theorem 4.4 (an
oscillator observed through a damped string, u(t) = sin 5t).
The format follows the file name (.pdf, .svg, .png). Prints the norm of the plotted signal at a
few times.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pdeode  # noqa: E402

SCENARIOS = pathlib.Path(__file__).resolve().parents[1] / "scenarios"
FIGURES = {
    2: dict(scenario="natarajan_ex51.yaml", variable="w", symbol="w", times=(0, 5, 10, 20),
            labels=("$w_1$", "$w_2$"), ylabel="plant state $w(t)$",
            title="Example 5.1: output feedback through a heat rod"),
    3: dict(scenario="natarajan_ex52.yaml", variable="error", symbol="e", times=(0, 5, 10, 15),
            labels=(r"$e_1 = w_1 - \hat w_1$", r"$e_2 = w_2 - \hat w_2$"), ylabel="estimation error $e(t)$",
            title="Example 5.2: observer through a damped string"),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", type=int, choices=sorted(FIGURES), help="the paper's figure number")
    parser.add_argument("-o", "--output", help="figure file (.pdf, .svg or .png; default figureN.pdf)")
    parser.add_argument("--resolution", type=int, default=None, help="pde.resolution (default: the scenario's)")
    args = parser.parse_args()
    spec = FIGURES[args.figure]
    output = args.output or f"figure{args.figure}.pdf"

    overrides = {"pde.resolution": args.resolution} if args.resolution else None
    run = pdeode.run(SCENARIOS / spec["scenario"], overrides=overrides)
    t = run["t"].values
    values = run[spec["variable"]].values
    for when in spec["times"]:
        norm = np.linalg.norm(run[spec["variable"]].sel(t=when).values)
        print(f"|{spec['symbol']}({when:g})| = {norm:.4g}")

    figure, axes = plt.subplots(figsize=(4.5, 2.8), layout="constrained")
    for column, (label, style) in enumerate(zip(spec["labels"], ("-", "--"))):
        axes.plot(t, values[:, column], color=f"C{column}", linestyle=style, label=label)
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    axes.set_xlabel("time $t$")
    axes.set_ylabel(spec["ylabel"])
    axes.set_xlim(t[0], t[-1])
    axes.legend(frameon=False)
    axes.set_title(spec["title"], fontsize="medium")
    figure.savefig(output, dpi=200)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
