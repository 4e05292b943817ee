#!/usr/bin/env python3
"""A pdeode loop taken into scipy: the frequency response of Example 5.1's closed loop from a
disturbance d added to the boundary input (u = K x_c + d) to the measured output y = w1, against
the open loop's (the cascade alone, unstable: its response is drawn where it exists).

    PYTHONPATH=build/release/python python3 examples/closed_loop_in_scipy.py [-o response.pdf]

pdeode.closed_loop gives the discretised loop x' = A x + B d, y = C x + D d as scipy.sparse
matrices; T(i w) = C (i w I - A)^-1 B + D is one sparse solve per frequency. The same matrices
go to python-control as control.ss(*loop.dense()).
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import scipy.sparse  # noqa: E402
import scipy.sparse.linalg  # noqa: E402

import pdeode  # noqa: E402

SCENARIO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "natarajan_ex51.yaml"


def frequency_response(loop, omegas):
    n = loop.A.shape[0]
    identity = scipy.sparse.identity(n, format="csc")
    b = loop.B.toarray().astype(complex)
    d = loop.D.toarray()
    response = []
    for omega in omegas:
        x = scipy.sparse.linalg.spsolve((1j * omega * identity - loop.A).tocsc(), b).reshape(n, -1)
        response.append((loop.C @ x + d)[0, 0])
    return np.array(response)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="response.pdf", help="figure file (.pdf, .svg or .png)")
    args = parser.parse_args()

    omegas = np.logspace(-2, 2, 300)
    closed = pdeode.closed_loop(SCENARIO)
    opened = pdeode.closed_loop(SCENARIO, overrides={"simulation.loop": "open"})
    print(f"closed loop: {closed.A.shape[0]} states, blocks {', '.join(closed.blocks)}")
    print(f"open loop:   {opened.A.shape[0]} states, blocks {', '.join(opened.blocks)}")
    t_closed = frequency_response(closed, omegas)
    t_open = frequency_response(opened, omegas)
    print(f"|T(i 0.01)| closed {abs(t_closed[0]):.4g}, open {abs(t_open[0]):.4g}")

    figure, axes = plt.subplots(figsize=(4.5, 2.8), layout="constrained")
    axes.loglog(omegas, np.abs(t_open), color="0.45", linestyle=":", label="open loop (cascade)")
    axes.loglog(omegas, np.abs(t_closed), color="C0", linestyle="-", label="closed loop (Theorem 3.7)")
    axes.set_xlabel(r"frequency $\omega$ (rad per unit time)")
    axes.set_ylabel(r"$|T_{d \to y}(i\omega)|$")
    axes.set_xlim(omegas[0], omegas[-1])
    axes.legend(frameon=False)
    figure.savefig(args.output, dpi=200)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
