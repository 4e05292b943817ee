#!/usr/bin/env python3
"""The heat plate at large N: design (the discrete Sylvester solve Π_h and the verification's
rightmost eigenvalues), peak memory, and the run, against references measured in the same run.

Scenario: scenarios/heat_plate_rorpack.yaml (Example 5.1's oscillator through RORPack's plate,
state feedback, Theorem 3.4) at N x N cells, (N + 1)^2 PDE states.
  1. `pdeode design --json` as a whole process: wall time (which includes the verification's
     rightmost eigenvalues), its design_seconds (model, discretisation, Π_h, gain) and peak RSS;
  2. the reference: what Π_h cannot do without, three sparse LU factorizations and solves of
     (μI − A_h) for μ ∈ σ(E1) = {i, −i, 0} (0 shifted to 1e-3), by scipy's SuperLU on the same A_h
     (exported through the Python module; the export is not timed); printed as the ratio
     pdeode design / reference;
  3. `pdeode run` as a whole process for N up to --run-max (profiles every 10th row), with the
     integrator's line of the summary, and the ratio run / design.
Run by hand: /usr/bin/python3 tools/bench/bench_heat_plate.py [--sizes 100,200,300,500]
[--run-max 200] [--pdeode build/release/bin/pdeode]. Needs the Python module on PYTHONPATH
(build/release/python) and GNU time (/usr/bin/time, Debian's `time`). The machine's noise:
repeat with --repeat (min / median / max).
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
SCENARIO = os.path.join(ROOT, "scenarios", "heat_plate_rorpack.yaml")
PLATE = dict(length_x=1, length_y=1, input_edge="left", input_from=0, input_to=0.5,
             output_edge="bottom", output_from=0.5, output_to=1)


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


def reference_solves(n):
    import pdeode
    a = pdeode.model("heat_plate", **PLATE).discretize(n).A.tocsc()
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
    parser.add_argument("--sizes", default="100,200,300,500")
    parser.add_argument("--run-max", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--pdeode", default=os.path.join(ROOT, "build", "release", "bin", "pdeode"))
    options = parser.parse_args()
    sizes = [int(text) for text in options.sizes.split(",")]
    print(f"heat plate (scenarios/heat_plate_rorpack.yaml), {options.repeat} run(s) each, min / median / max")
    print(f"{'N':>5} {'states':>8} {'design process [s]':>22} {'design [s]':>20} {'peak RSS [MB]':>14} "
          f"{'scipy 3 LU [s]':>16} {'design / ref':>13}")
    for n in sizes:
        walls, designs, peaks = [], [], []
        for _ in range(options.repeat):
            wall, peak, out = child([options.pdeode, "design", SCENARIO, "--set", f"pde.resolution={n}", "--json"])
            walls.append(wall)
            designs.append(json.loads(out)["design_seconds"])
            peaks.append(peak)
        reference = [reference_solves(n) for _ in range(options.repeat)]
        print(f"{n:>5} {(n + 1) ** 2:>8} {spread(walls):>22} {spread(designs):>20} {max(peaks):>14.0f} "
              f"{spread(reference):>16} {statistics.median(designs) / statistics.median(reference):>13.2f}")
        sys.stdout.flush()
    print()
    print(f"{'N':>5} {'run process [s]':>22} {'peak RSS [MB]':>14} {'run / design process':>21}  integrator")
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            if n > options.run_max:
                continue
            output = os.path.join(folder, f"plate{n}.h5")
            runs, peaks, line = [], [], ""
            for _ in range(options.repeat):
                wall, peak, out = child([options.pdeode, "run", SCENARIO, "--set", f"pde.resolution={n}",
                                         "--set", "storage.profiles.every=10", "-o", output, "--force"])
                runs.append(wall)
                peaks.append(peak)
                line = next((l for l in out.splitlines() if l.startswith("integrator")), "")
            design_wall, _, _ = child([options.pdeode, "design", SCENARIO, "--set", f"pde.resolution={n}", "--json"])
            print(f"{n:>5} {spread(runs):>22} {max(peaks):>14.0f} {statistics.median(runs) / design_wall:>21.1f}  "
                  f"{line[len('integrator'):].strip()}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
