#!/usr/bin/env python3
"""The heat plate at large N: design (the discrete Sylvester solve Π_h and the verification's
rightmost eigenvalues), peak memory, and the run to t_end = 20, against references measured in
the same run.

Scenarios (--scenario), both Example 5.1's oscillator through a plate of N x N cells,
(N + 1)^2 PDE nodes:
  ex51     scenarios/heat_plate_ex51.yaml on the unit square (length_y = 1): Theorem 3.7 output
           feedback with the paper's poles, an observer copy of the plate in the loop (the default);
  rorpack  scenarios/heat_plate_rorpack.yaml: RORPack's plate, Theorem 3.4 state feedback.
  1. `pdeode design --json` as a whole process: wall time (which includes the verification's
     rightmost eigenvalues), its design_seconds (model, discretisation, Π_h, gains) and peak RSS;
  2. the reference: what Π_h cannot do without, three sparse LU factorizations and solves of
     (μI − A_h) for μ ∈ σ(E1) = {i, −i, 0} (0 shifted to 1e-3), by scipy's SuperLU on the same A_h
     (exported through the Python module; the export is not timed); printed as the ratio
     pdeode design / reference;
  3. `pdeode run --json` as a whole process for N up to --run-max (profiles every 10th row): wall
     time, peak RSS, its design and simulation seconds (the simulation includes the verification),
     the integrator's figures, and the ratio run / design process.
Run by hand: /usr/bin/python3 tools/bench/bench_heat_plate.py [--scenario ex51|rorpack]
[--sizes 100,200,300,500] [--run-max 200] [--pdeode build/release/bin/pdeode]. Needs the Python
module on PYTHONPATH (build/release/python) and GNU time (/usr/bin/time, Debian's `time`). The
machine's noise: repeat with --repeat (min / median / max).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# file, overrides, and the plate's parameters for the reference's A_h.
SCENARIOS = {
    "ex51": ("heat_plate_ex51.yaml", ["pde.parameters.length_y=1"],
             dict(length_x=1, length_y=1, input_edge="right", input_from=0.25, input_to=0.75,
                  output_edge="left")),
    "rorpack": ("heat_plate_rorpack.yaml", [],
                dict(length_x=1, length_y=1, input_edge="left", input_from=0, input_to=0.5,
                     output_edge="bottom", output_from=0.5, output_to=1)),
}


def child(command):
    """Runs `command`; returns (wall seconds, peak RSS in MB, stdout). The peak is GNU time's %M:
    the rusage of a child forked from this interpreter would count the interpreter's own pages."""
    start = time.perf_counter()
    done = subprocess.run(["/usr/bin/time", "-f", "peak_kb %M"] + command, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"bench_heat_plate: {' '.join(command)} failed:\n{done.stderr}")
    peak = [line for line in done.stderr.splitlines() if line.startswith("peak_kb ")][-1]
    return wall, int(peak.split()[1]) / 1024.0, done.stdout


def reference_solves(plate, n):
    import pdeode
    a = pdeode.model("heat_plate", **plate).discretize(n).A.tocsc()
    identity = sp.identity(a.shape[0], format="csc")
    start = time.perf_counter()
    for mu in (1j, -1j, 1e-3):
        lu = spl.splu((mu * identity - a).astype(complex).tocsc())
        lu.solve(np.ones(a.shape[0], dtype=complex))
    return time.perf_counter() - start


def spread(values):
    return "{:.2f} / {:.2f} / {:.2f}".format(min(values), statistics.median(values), max(values))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", choices=sorted(SCENARIOS), default="ex51")
    parser.add_argument("--sizes", default="100,200,300,500")
    parser.add_argument("--run-max", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--pdeode", default=os.path.join(ROOT, "build", "release", "bin", "pdeode"))
    options = parser.parse_args()
    sizes = [int(text) for text in options.sizes.split(",")]
    name, overrides, plate = SCENARIOS[options.scenario]
    scenario = os.path.join(ROOT, "scenarios", name)
    sets = [item for override in overrides for item in ("--set", override)]
    print(f"heat plate: scenarios/{name} {' '.join(overrides)}, {options.repeat} run(s) each, min / median / max")
    print(f"{'N':>5} {'nodes':>8} {'design process [s]':>22} {'design [s]':>20} {'peak RSS [MB]':>14} "
          f"{'scipy 3 LU [s]':>16} {'design / ref':>13}")
    for n in sizes:
        walls, designs, peaks = [], [], []
        for _ in range(options.repeat):
            wall, peak, out = child([options.pdeode, "design", scenario, "--set", f"pde.resolution={n}", "--json"]
                                    + sets)
            walls.append(wall)
            designs.append(json.loads(out)["design_seconds"])
            peaks.append(peak)
        reference = [reference_solves(plate, n) for _ in range(options.repeat)]
        print(f"{n:>5} {(n + 1) ** 2:>8} {spread(walls):>22} {spread(designs):>20} {max(peaks):>14.0f} "
              f"{spread(reference):>16} {statistics.median(designs) / statistics.median(reference):>13.2f}")
        sys.stdout.flush()
    print()
    print(f"{'N':>5} {'loop states':>11} {'run process [s]':>22} {'design [s]':>11} {'simulation [s]':>15} "
          f"{'peak RSS [MB]':>14} {'run / design':>13}  integrator; verification")
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            if n > options.run_max:
                continue
            output = os.path.join(folder, f"plate{n}.h5")
            runs, peaks, summary = [], [], {}
            for _ in range(options.repeat):
                wall, peak, out = child([options.pdeode, "run", scenario, "--set", f"pde.resolution={n}",
                                         "--set", "storage.profiles.every=10", "-o", output, "--force", "--json"]
                                        + sets)
                runs.append(wall)
                peaks.append(peak)
                summary = json.loads(out)
            design_wall, _, _ = child([options.pdeode, "design", scenario, "--set", f"pde.resolution={n}", "--json"]
                                      + sets)
            integrator = summary.get("integrator", {})
            verification = summary.get("verification", {})
            print(f"{n:>5} {integrator.get('states', 0):>11} {spread(runs):>22} {summary['design_seconds']:>11.1f} "
                  f"{summary['simulation_seconds']:>15.1f} {max(peaks):>14.0f} "
                  f"{statistics.median(runs) / design_wall:>13.1f}  {integrator.get('steps')} steps, "
                  f"{integrator.get('linear_setups')} factorizations"
                  + (f", {integrator['linear_iterations']} GMRES iterations" if integrator.get('linear_iterations') else "")
                  + f"; {verification.get('verdict')}, abscissa {verification.get('spectral_abscissa'):.6f}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
