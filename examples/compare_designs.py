#!/usr/bin/env python3
"""Sylvester against backstepping on one plant and one PDE, from Python: an unstable oscillator
driven through a heat rod with a Dirichlet input (scenarios/compare_heat_dirichlet.yaml).

    PYTHONPATH=build/release/python python3 examples/compare_designs.py [-o compare.pdf]

Designs both, runs both, prints a table (the verified spectral abscissa, the fitted decay rate,
the control energy) and draws |w(t)| on a log scale and the boundary input u(t), one line style
per design. `pdeode compare` does the same from the command line, with robustness margins.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pdeode  # noqa: E402

SCENARIO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "compare_heat_dirichlet.yaml"
STYLES = {"sylvester": dict(color="C0", linestyle="-"), "backstepping": dict(color="C3", linestyle="--")}
LABELS = {"sylvester": "Sylvester (Theorem 3.4, filtered input)", "backstepping": "backstepping (Krstic 2009)"}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="compare.pdf", help="figure file (.pdf, .svg or .png)")
    args = parser.parse_args()

    runs = {}
    print(f"{'design':<13} {'abscissa':>9} {'fit rate':>9} {'energy':>8}  law")
    for method in ("sylvester", "backstepping"):
        design = pdeode.design(SCENARIO, overrides={"design.method": method})
        run = pdeode.run(design)
        metrics = run.pdeode.metrics
        print(f"{method:<13} {design.verification.spectral_abscissa:9.4f} "
              f"{metrics['decay_rate_fit']:9.4f} {metrics['control_energy']:8.4f}  {design.law}")
        runs[method] = (design, run)

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(4.5, 4.6), sharex=True, layout="constrained")
    for method, (design, run) in runs.items():
        t = run["t"].values
        label = LABELS[method]
        top.semilogy(t, np.linalg.norm(run["w"].values, axis=1), label=label, **STYLES[method])
        bottom.plot(t, run["u"].values[:, 0], label=label, **STYLES[method])
    top.set_ylabel(r"plant state $\|w(t)\|$")
    top.legend(frameon=False, fontsize="small")
    bottom.set_ylabel("boundary input $u(t)$")
    bottom.set_xlabel("time $t$")
    bottom.set_xlim(t[0], t[-1])
    figure.savefig(args.output, dpi=200)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
