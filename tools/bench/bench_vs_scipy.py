#!/usr/bin/env python3
"""pdeode against "a page of scipy" and against a lower bound, on the paper's two examples.

Case A: Example 5.1 (scenarios/natarajan_ex51.yaml: heat-rod actuator, output feedback) at
N = 400, rtol 1e-8, t_end 20. B: Example 5.2 (scenarios/natarajan_ex52.yaml: observer through the
damped-wave string), N = 200, pdeode's automatic rk4; C: the same with pdeode's `erk` at rtol 1e-8.
  1. the whole `pdeode run` process, wall clock, --repeat times (min / median / max), with the
     `integrator` and `time` lines of its summary;
  2. the scipy reference, timed as a whole fresh interpreter (this script with --reference):
     pdeode's discrete closed loop rebuilt in scipy.sparse from the plugins' finite differences
     (plugins/diffusion, plugins/damped_wave) and the run file's /design gains
     (docs/hdf5-layout.md), solved by solve_ivp (BDF with the sparse Jacobian; A: also BDF without
     a Jacobian, "BDF-fd", as a page of scipy usually calls it; B, C: also RK45),
     rtol 1e-8, atol 1e-10, at pdeode's output times; w (and w_hat) compared with /trajectory.
     A reference run is killed after --limit seconds;
  3. reference / pdeode (median over median), and pdeode's simulation time over the lower bound
     steps x one RHS (one CSR mat-vec of the rebuilt matrix: scipy.sparse's C++ csr_matvec kernel
     timed in a tight loop).
Run: /usr/bin/python3 tools/bench/bench_vs_scipy.py [--repeat 5] [--pdeode PATH] [--limit 120]
"""
import time
T_START = time.perf_counter()  # the reference's clock starts before its imports

import argparse  # noqa: E402
import json  # noqa: E402
import os  # noqa: E402
import re  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASES = {
    "A": dict(title="Example 5.1, N = 400 (heat-rod actuator, output feedback)",
              scenario="scenarios/natarajan_ex51.yaml", sets=["pde.resolution=400"], methods=["BDF", "BDF-fd"]),
    "B": dict(title="Example 5.2, N = 200 (damped-wave sensor, observer; pdeode's auto: rk4, fixed step)",
              scenario="scenarios/natarajan_ex52.yaml", sets=[], methods=["BDF", "RK45"]),
    "C": dict(title="Example 5.2, N = 200, pdeode's adaptive explicit pair at rtol 1e-8",
              scenario="scenarios/natarajan_ex52.yaml", sets=["simulation.integrator=erk"],
              methods=["RK45"], model="B"),  # C: RK45 only (BDF is B's), reused
}
REFERENCES = {}  # (model, method) -> (times, result)
DESIGN_KEYS = ("K_w", "K_z", "L_w", "Pi2L")


def heat_rod(n):
    """plugins/diffusion, a = 1, ℓ = 1: z_x(0) = 0, z_x(1) = u (ghost-node half cells), y = z(0)."""
    h = 1.0 / n
    up, low = np.ones(n), np.ones(n)
    up[0] = low[-1] = 2.0
    a = sp.diags([low, -2.0 * np.ones(n + 1), up], [-1, 0, 1]) / h**2
    b = sp.csr_matrix(([2.0 / h], ([n], [0])), shape=(n + 1, 1))
    return a.tocsr(), b, sp.csr_matrix(([1.0], ([0], [0])), shape=(1, n + 1))


def string(n, nu=0.5):
    """plugins/damped_wave, c = k = 1, d = 0: z_x(0) = z_t(0), z(1) = u, y = z(0); states
    [z_0..z_{N-1}, v_0..v_{N-1}], summation-by-parts stencil, numerical viscosity ν c h²/ℓ."""
    h, m, beta = 1.0 / n, n, nu / n**2
    inv_mass = [2.0 / h] + [1.0 / h] * (m - 1)
    t = [(j, m + j, 1.0) for j in range(m)]              # z' = v
    b = []
    for e in range(n):                                   # edge (e, e + 1)
        for s, o in ((e, e + 1), (e + 1, e)):
            if s >= m:
                continue
            t.append((m + s, s, -inv_mass[s] / h))
            if o < m:
                t.append((m + s, o, inv_mass[s] / h))
            else:
                b.append((m + s, 0, inv_mass[s] / h))   # z_N = u
            if e + 1 < m:                                # both velocities are states
                t += [(m + s, m + s, -beta / h * inv_mass[s]), (m + s, m + o, beta / h * inv_mass[s])]
    t.append((m, m, -inv_mass[0]))                       # (h/2) v_0' gets -z_x(0) = -v_0
    coo = lambda tr, shape: sp.csr_matrix(([v for *_, v in tr], tuple(zip(*tr))[:2]), shape=shape)
    return coo(t, (2 * m, 2 * m)), coo(b, (2 * m, 1)), coo([(0, 0, 1.0)], (1, 2 * m))


def closed_loop(case, design, n):
    """x' = M x + forcing sin 5t as pdeode assembles it (docs/pipeline.md): the cascade [w; z_h]
    and its Luenberger copy x̂' = (A + L C) x̂ + B u - L y, with u = K x̂ (A) or u = sin 5t (B)."""
    e, f = sp.csr_matrix([[0.0, 1.0], [-1.0, 0.0]]), sp.csr_matrix([[0.0], [1.0]])
    g = sp.csr_matrix([[1.0, 0.0]])
    l_w = design["L_w"]
    if case == "A":
        ah, bh, ch = heat_rod(n)
        acas = sp.bmat([[e, f @ ch], [None, ah]])
        bcas = sp.vstack([sp.csr_matrix((2, 1)), bh])
        ccas = sp.hstack([g, sp.csr_matrix((1, n + 1))])
        # the moved mode λ = 0: the ζ row of L_w acts along V = ones (C_h V = 1)
        lc = sp.csr_matrix(np.vstack([l_w[:2], np.full((n + 1, 1), l_w[2, 0])])) @ ccas
        bk = bcas @ sp.csr_matrix(np.hstack([design["K_w"], design["K_z"]]))
        m, forcing = sp.bmat([[acas, bk], [-lc, acas + lc + bk]]), None
    else:
        ah, bh, ch = string(n)
        acas = sp.bmat([[e, None], [bh @ g, ah]])
        bcas = sp.vstack([f, sp.csr_matrix((ah.shape[0], 1))]).toarray().ravel()
        lc = sp.csr_matrix(np.vstack([l_w, design["Pi2L"]])) @ sp.hstack([sp.csr_matrix((1, 2)), ch])
        m, forcing = sp.bmat([[acas, None], [-lc, acas + lc]]), np.concatenate([bcas, bcas])
    m = m.tocsr()
    m.eliminate_zeros()
    return m, forcing, acas.shape[0]


def read_run(path):
    with h5py.File(path, "r") as run:
        design = {k: run["design"][k][()] for k in DESIGN_KEYS if k in run["design"]}
        traj = {k: run["trajectory"][k][()] for k in ("t", "w", "w_hat") if k in run["trajectory"]}
        return design, int(run["design"].attrs["resolution"]), traj


def reference(args):
    design, n, traj = read_run(args.run_file)
    m, forcing, half = closed_loop(args.reference, design, n)
    x0 = np.zeros(m.shape[0])
    x0[:2] = traj["w"][0]
    rhs = (lambda t, x: m @ x) if forcing is None else (lambda t, x: m @ x + forcing * np.sin(5.0 * t))
    # "BDF-fd": BDF as a page of scipy usually calls it, without a Jacobian: solve_ivp then
    # estimates a dense one by finite differences (one RHS per state) and factorizes it densely.
    jac = {"jac": m.tocsc()} if args.method == "BDF" else {}
    method = "BDF" if args.method == "BDF-fd" else args.method
    t_out, t_built = traj["t"][:].reshape(-1), time.perf_counter()
    sol = solve_ivp(rhs, (t_out[0], t_out[-1]), x0, method=method, t_eval=t_out, rtol=1e-8,
                    atol=1e-10, **jac)
    print(json.dumps(dict(ok=bool(sol.success), nfev=int(sol.nfev), nlu=int(sol.nlu),
                          w=sol.y[:2].T.tolist(), w_hat=sol.y[half:half + 2].T.tolist(),
                          build=t_built - T_START, solve=time.perf_counter() - t_built)))


def spread(times):
    return "%.3f / %.3f / %.3f s" % (min(times), statistics.median(times), max(times))


def run_pdeode(binary, case, out, repeat):
    cmd = [binary, "run", os.path.join(ROOT, case["scenario"]), "-o", out, "--force"]
    for s in case["sets"]:
        cmd += ["--set", s]
    walls, sims = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        integrator = re.search(r"^integrator\s+(.*)$", done.stdout, re.M).group(1)
        timing = re.search(r"^time\s+(.*simulation)$", done.stdout, re.M).group(1)
        sims.append(float(re.search(r"([\d.e+-]+) s simulation", timing).group(1)))
    steps, rhs = (int(re.search(r"(\d+) " + word, integrator).group(1)) for word in ("steps", "RHS"))
    return walls, sims, integrator, timing, steps, rhs


def run_reference(key, method, run_file, repeat, limit):
    cmd = [sys.executable, os.path.abspath(__file__), "--reference", key, "--method", method,
           "--run-file", run_file]
    walls, result = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=limit, check=True)
        except subprocess.TimeoutExpired:
            return walls, None
        walls.append(time.perf_counter() - t0)
        result = json.loads(done.stdout.strip().splitlines()[-1])
    return walls, result


def matvec_seconds(m):
    """One y = M x: scipy.sparse's C++ CSR kernel (no Python operator overhead), best of 20 loops."""
    x, y = np.random.default_rng(1).standard_normal(m.shape[1]), np.zeros(m.shape[0])
    try:
        from scipy.sparse import _sparsetools
        call, how = (lambda: _sparsetools.csr_matvec(m.shape[0], m.shape[1], m.indptr, m.indices,
                                                     m.data, x, y)), "scipy.sparse csr_matvec kernel"
    except ImportError:
        call, how = (lambda: m @ x), "scipy.sparse M @ x, Python call overhead included"
    best = float("inf")
    for _ in range(20):
        t0 = time.perf_counter()
        for _ in range(5000):
            call()
        best = min(best, (time.perf_counter() - t0) / 5000)
    return best, how


def bench(key, args, folder):
    case, run_file = CASES[key], os.path.join(folder, "case_%s.h5" % key)
    walls, sims, integrator, timing, steps, rhs = run_pdeode(args.pdeode, case, run_file, args.repeat)
    sim = statistics.median(sims)
    print("\n== case %s: %s" % (key, case["title"]))
    print("pdeode run     %s (whole process, %d runs: min / median / max)" % (spread(walls), args.repeat))
    print("  integrator   %s\n  time         %s (last run); simulation: %s"
          % (integrator, timing, spread(sims)))
    (design, n, traj), model = read_run(run_file), case.get("model", key)
    m, _, _ = closed_loop(model, design, n)
    print("reference      pdeode's discrete closed loop rebuilt in scipy.sparse (plugin finite "
          "differences + /design gains; %d states, %d nonzeros), solve_ivp rtol 1e-8 atol 1e-10 to "
          "t = %g; timed: the whole `python3 %s --reference %s` process"
          % (m.shape[0], m.nnz, traj["t"][:].reshape(-1)[-1], os.path.relpath(__file__, ROOT), model))
    for method in case["methods"]:
        fresh = (model, method) not in REFERENCES
        if fresh:
            REFERENCES[model, method] = run_reference(model, method, run_file, args.repeat, args.limit)
        ref_walls, result = REFERENCES[model, method]
        if result is None:
            print("  %-6s       capped: a run did not finish in %g s (killed); %d finished"
                  % (method, args.limit, len(ref_walls)))
            continue
        dw = np.abs(np.array(result["w"]) - traj["w"])
        agree = "max |w(t_end) - pdeode's| %.1e, over all output times %.1e" % (dw[-1].max(), dw.max())
        if "w_hat" in traj:
            agree += "; w_hat: %.1e" % np.abs(np.array(result["w_hat"]) - traj["w_hat"]).max()
        print("  %-6s       %s (whole process%s; solve_ivp alone %.3f s, imports + build %.3f s)%s"
              % (method, spread(ref_walls), "" if fresh else ", the runs above", result["solve"],
                 result["build"], "" if result["ok"] else " FAILED"))
        print("               nfev %d, LU %d; %s" % (result["nfev"], result["nlu"], agree))
        print("               reference / pdeode (median / median, whole processes) = %.1f; "
              "solve_ivp / pdeode simulation = %.2g"
              % (statistics.median(ref_walls) / statistics.median(walls), result["solve"] / sim))
    mv, how = matvec_seconds(m)
    print("lower bound    %d steps x %.2f us (one mat-vec, %s) = %.2f ms (pdeode's %d RHS x mat-vec"
          " = %.2f ms)" % (steps, mv * 1e6, how, steps * mv * 1e3, rhs, rhs * mv * 1e3))
    print("               pdeode simulation (median) / lower bound = %.0f" % (sim / (steps * mv)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="repetitions of each timing (5)")
    parser.add_argument("--pdeode", default=os.path.join(ROOT, "build", "release", "bin", "pdeode"),
                        help="the pdeode binary (default: build/release/bin/pdeode of this tree)")
    parser.add_argument("--limit", type=float, default=120.0,
                        help="seconds after which a reference run is killed (120)")
    parser.add_argument("--cases", default="ABC", help="the cases to run (ABC)")
    parser.add_argument("--reference", choices=["A", "B"], help=argparse.SUPPRESS)
    parser.add_argument("--method", default="BDF", help=argparse.SUPPRESS)
    parser.add_argument("--run-file", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.reference:
        return reference(args)
    print("pdeode vs scipy %s (numpy %s, Python %s); %d CPUs, load average %.2f at start"
          % (scipy.__version__, np.__version__, sys.version.split()[0], os.cpu_count(),
             os.getloadavg()[0]))
    with tempfile.TemporaryDirectory(prefix="bench_vs_scipy_") as folder:
        for key in args.cases:
            bench(key, args, folder)


if __name__ == "__main__":
    main()
