#!/usr/bin/python3
"""Output regulation of the insulated plate (scenarios/regulation_plate_alone.yaml) against the
peer RORPack on the same problem (its example heat_2d_1: two half-edge inputs, the collocated
half-edge means as outputs, references (-1, cos pi t), frequencies {0, pi}, zero initial state).

    tools/bench/bench_regulation_plate.py [--rorpack DIR] [--repeat 3] [--build build/release]
                                          [--resolution 100] [--rtol 1e-8,1e-5,1e-4]

pdeode: the whole `pdeode run` process (design, verification, simulation to t = 16, run file) on a
(N + 1)² node plate, N = --resolution, at each of --rtol (atol = rtol / 100). RORPack (when
--rorpack names a checkout of it, e.g. v1.0.0): the whole process of its example script
heat_2d_1.py (a 31 x 31 cosine-modal model, 961 states, pre-stabilized by u = -y, the PassiveRC
controller, solve_ivp BDF at its default rtol 1e-3, atol 1e-6), with its plotting and animation
calls replaced by no-ops (and, where python-control is missing, as on Debian 12, a stand-in for
it that refuses every use: PassiveRC does not use it), so that both sides are timed from start
to their last trajectory sample. Prints min / median / max of --repeat processes each, ||e(16)|| of each side,
and pdeode's median as a fraction of RORPack's.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# Runs RORPack's own example with its figures switched off and reports ||e(t_end)||.
RORPACK_DRIVER = r"""
import os, runpy, sys, types
checkout = sys.argv[1]
try:
    import control  # noqa: F401  (python-control: RORPack's reduced-order controller only)
except ImportError:
    # Debian 12 has no python-control; heat_2d_1's PassiveRC never calls it, so a module that
    # refuses every use lets RORPack's controller module import.
    stub = types.ModuleType("control")
    def missing(name):
        raise RuntimeError(f"python-control is not installed (control.{name})")
    stub.__getattr__ = missing
    sys.modules["control"] = stub
sys.path[:0] = [checkout, os.path.join(checkout, "examples")]
import rorpack.plotting as plotting
for name in dir(plotting):
    if name.startswith(("plot_", "animate_")):
        setattr(plotting, name, lambda *args, **kwargs: None)
names = runpy.run_path(os.path.join(checkout, "examples", "heat_2d_1.py"), run_name="__main__")
import numpy as np
print("ERROR_AT_END", float(np.linalg.norm(np.asarray(names["error"])[:, -1])))
"""


def timed(command, env=None):
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"bench_regulation_plate: {' '.join(command[:3])} failed:\n{done.stderr[-2000:]}")
    return seconds, done.stdout


def spread(values):
    return f"{min(values):.2f} / {statistics.median(values):.2f} / {max(values):.2f} s"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rorpack", help="a checkout of RORPack (its examples/heat_2d_1.py is run)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    parser.add_argument("--resolution", type=int, default=100)
    parser.add_argument("--rtol", type=lambda text: [float(v) for v in text.split(",")], default=[1e-8, 1e-5, 1e-4],
                        help="pdeode's tolerances, comma-separated (atol = rtol / 100; default 1e-8,1e-5,1e-4: the "
                             "scenario's, one whose ||e(16)|| lies 20x below RORPack's, and one 3.5x below it)")
    args = parser.parse_args()
    cli = os.path.join(args.build, "bin", "pdeode")
    scenario = os.path.join(ROOT, "scenarios", "regulation_plate_alone.yaml")

    n = args.resolution + 1
    pdeode = {}  # rtol -> (seconds, ||e(16)||)
    with tempfile.TemporaryDirectory() as scratch:
        output = os.path.join(scratch, "plate.h5")
        for rtol in args.rtol:
            seconds = []
            for _ in range(args.repeat):
                elapsed, _ = timed([cli, "run", scenario, "-o", output, "--force",
                                    "--set", f"pde.resolution={args.resolution}",
                                    "--set", f"simulation.rtol={rtol:g}", "--set", f"simulation.atol={rtol / 100:g}"])
                seconds.append(elapsed)
            with h5py.File(output, "r") as run:
                error = float(np.linalg.norm(run["trajectory/regulation_error"][-1]))
            pdeode[rtol] = (seconds, error)
            print(f"pdeode   {n} x {n} nodes (twice: the plate and the controller's copy), rtol {rtol:g}, atol {rtol / 100:g}: "
                  f"{spread(seconds)}; ||e(16)|| = {error:.3g}")
    if not args.rorpack:
        print("RORPack  not run (give --rorpack DIR, a checkout of RORPack)")
        return
    env = dict(os.environ, MPLBACKEND="Agg")
    rorpack_seconds, rorpack_error = [], None
    for _ in range(args.repeat):
        seconds, out = timed([sys.executable, "-c", RORPACK_DRIVER, args.rorpack], env)
        rorpack_seconds.append(seconds)
        rorpack_error = float(out.split("ERROR_AT_END")[1].split()[0])
    print(f"RORPack  heat_2d_1 (961-state modal model, PassiveRC): {spread(rorpack_seconds)}; "
          f"||e(16)|| = {rorpack_error:.3g}")
    for rtol, (seconds, _) in pdeode.items():
        ratio = statistics.median(seconds) / statistics.median(rorpack_seconds)
        print(f"pdeode at rtol {rtol:g} / RORPack (medians): {ratio:.3f} ({1 / ratio:.1f}x faster)")

if __name__ == "__main__":
    main()
