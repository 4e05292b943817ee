#!/usr/bin/env python3
"""Independent closed-loop reference for a heat_rod regulation run (e.g. RORPack's heat_1d_3,
scenarios/regulation_rod_rorpack.yaml): rebuilds the loop in numpy/scipy and compares e(t) and u(t)
with the run file.

    rod_loop_reference.py RUN.h5 SCENARIO.yaml

What is INDEPENDENT of pdeode (rebuilt here from the documented formulas, no pdeode code or
matrix is used for it):
  - the discretization of the rod, from plugins/heat_rod/heat_rod_model.h: nodes x_j = j l/N, the
    lumped-mass linear elements with a(x) at the element midpoints, a Neumann end a half cell
    (weight h/2), a Dirichlet node eliminated; B_h = W^-1 (int b_j phi_k)_k and
    C_h = (int c_i phi_k)_k with the hat functions phi_k, integrated exactly (closed forms per
    element), the flux input z_x(0) = u entering as the column -a(0)/W_00 at node 0 (a(l)/W_NN at
    a right end); the initial state is the profile's nodal values at the state nodes;
  - the internal model G1, G2 (docs/regulation.md: per frequency S_k = [[0, w], [-w, 0]], b_k = [0; 1],
    [0], [1] for w = 0, one copy per regulated output, in the listed order: I_p (x) S_k, the pair
    of output 1, then of output 2). The order of the copies is a convention the controller shares
    (it reads eta), so it is confirmed against the file: of the orderings I_p (x) S_k and
    S_k (x) I_p the one whose G1 equals /design/E (= E_a = G1 for a PDE alone) is used;
  - the loop assembly: z' = A_h z + B_h[:, driven] u + B_h[:, undriven] d_z(t),
    eta' = G1 eta + G2 (C_h z - r(t)), the controller's ports fed with the signals its realization
    names (y -> y_a = [C_h z; eta], x -> [eta; z]), u from its output, e = C_h z - r; the
    exogenous signals r(t), d_z(t) and a(x) are evaluated from the scenario's expressions here;
  - the time integration: scipy's Radau with the loop's dense Jacobian at rtol 1e-10,
    atol 1e-12, and, when r and d_z lie in the span of the regulation frequencies (they must, for
    the regulation problem to be the one designed), an exact-in-time solution: the periodic
    particular solution from (i w_k - M)^-1 plus expm(M dt) stepping of the homogeneous rest. It
    measures the Radau reference's own time error.
What is TAKEN from pdeode: the controller realization /design/realization (A + A_left A_right,
B_s, C, D_s: the designed gains K, L and the controller's copy of the cascade) and its initial
state x_c(0) = 0.

Cross-checks against the run file (each to 1e-9 relative; nothing of the file enters the
reference's discretization): A_h against the controller's copy of the PDE (the realization's sparse
controller_z block); G2 C_h against its controller_w <- controller_z block; G1 against /design/E;
the discrete Sylvester equation E Pi - Pi A_h = G2 C_h for /design/Pi_h with this A_h, C_h, and
Pi_h B_h against /design/PiB_h (B_h's driven columns); the initial nodal state against
/trajectory/z/z[0] and C_h z(0) against y(0); x_c(0) = 0 in /trajectory/controller. The flux
column (the undriven input, which no design quantity contains) is checked only through e(t).

Tolerance: the run's BDF integrates at rtol 1e-8, atol 1e-10; against the exact-in-time solution
its e(t) is off by 1.1e-7 of max|e| on scenarios/regulation_rod_rorpack.yaml, and the difference
is that integration error alone: with --set simulation.rtol/atol = 1e-10/1e-12 it is 2.3e-9
(for the scenario's earlier poles at -1.5: 1e-6/1e-8, 1e-10/1e-12, 1e-12/1e-14 gave 9.4e-6,
2.5e-9, 3.2e-11: the models agree to ~1e-11). The Radau reference is off by 2e-11. The bound 1e-5 of max|e| (and of max|u|) assumes the run's default rtol 1e-8 or
tighter: it is >= 100 times the run's integration error there, and below every modelling slip
that was tried, each of which moves e by at least 4e-4 of max|e|: z(0) = 0 at the last state
node 4e-4, a(x) as the element average of its nodal values instead of the midpoint value 7e-4,
the nodal rule for B_h and C_h 0.23, the flux column -a(0)/h instead of -a(0)/(h/2) 0.59, the
disturbance's sign flipped 2.4, the two inputs or the internal model's copies in the other order
O(1e3) or more (the loop is then unstable).

Prints one summary line; exit 0 on agreement, 1 otherwise (2 for an unsupported scenario).
"""
import math
import os
import sys
import time

if os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
    os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)

import h5py  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg as la  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import yaml  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

TOLERANCE = 1e-5          # max |e_ref - e_run| / max |e_run| (and the same for u)
CROSS_CHECK = 1e-9        # relative bound of the discretization / internal-model cross-checks
RTOL, ATOL = 1e-10, 1e-12

# heat_rod's defaults (heat_rod_model.h, HeatRodConfig): RORPack's heat_1d_3 geometry with a = 1.
DEFAULTS = {"length": 1.0, "a": "1", "r": "0", "left": "neumann", "right": "dirichlet",
            "inputs": 2, "outputs": 2, "flux_input": "none",
            "input1_from": 0.3, "input1_to": 0.4, "input2_from": 0.6, "input2_to": 0.7,
            "output1_from": 0.1, "output1_to": 0.2, "output2_from": 0.8, "output2_to": 0.9}


class Unsupported(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# Scenario
# ----------------------------------------------------------------------------------------------
_NAMESPACE = {name: getattr(np, name) for name in
              ("sin", "cos", "tan", "exp", "sqrt", "abs", "arcsin", "arccos", "arctan", "sinh",
               "cosh", "tanh", "log", "log10", "floor", "ceil", "sign")}
_NAMESPACE.update({"asin": np.arcsin, "acos": np.arccos, "atan": np.arctan, "ln": np.log,
                   "_pi": math.pi, "_e": math.e, "min": np.minimum, "max": np.maximum})


def expression(text, variable):
    """A muparser expression of one variable as a numpy function (^ is the power)."""
    code = compile(str(text).replace("^", "**"), f"<{text}>", "eval")

    def f(value):
        result = eval(code, {"__builtins__": {}}, dict(_NAMESPACE, **{variable: value}))
        return np.broadcast_to(np.asarray(result, dtype=float), np.shape(value)).copy()
    return f


def load_scenario(path):
    with open(path) as stream:
        doc = yaml.safe_load(stream)
    pde, regulation, simulation = doc.get("pde", {}), doc.get("regulation"), doc.get("simulation", {})
    if pde.get("plugin") != "heat_rod" or pde.get("role", "actuator") != "actuator":
        raise Unsupported("only the heat_rod plugin as an actuator")
    if doc.get("plant") or regulation is None:
        raise Unsupported("only a regulating rod without an ODE plant (docs/regulation.md, 'A PDE alone')")
    for key in ("disturbance", "output"):
        if regulation.get(key):
            raise Unsupported(f"regulation.{key}")
    for key in ("disturbance",):
        if simulation.get(key):
            raise Unsupported(f"simulation.{key}")
    if doc.get("perturb"):
        raise Unsupported("perturb")
    parameters = dict(DEFAULTS, **(pde.get("parameters") or {}))
    profiles = simulation.get("initial_profiles") or {}
    disturbance = regulation.get("pde_disturbance") or {}
    return {
        "N": int(pde.get("resolution")),
        "parameters": parameters,
        "frequencies": [float(w) for w in regulation["frequencies"]],
        "reference": [str(s) for s in regulation.get("reference", [])],
        "undriven": [int(i) for i in disturbance.get("inputs", [])],
        "disturbance": [str(s) for s in disturbance.get("signals", [])],
        "t_end": float(simulation["t_end"]),
        "z0": str(profiles.get("z", "0")),
    }


# ----------------------------------------------------------------------------------------------
# The rod's discrete model (heat_rod_model.h, "Discrete")
# ----------------------------------------------------------------------------------------------
def hat_integrals(x, lo, hi):
    """(int_lo^hi phi_k dx)_k for the hat functions of the grid x, exactly."""
    out = np.zeros(x.size)
    for k in range(x.size - 1):               # element [x_k, x_k+1]: phi_k falls, phi_k+1 rises
        xl, xr = x[k], x[k + 1]
        p, q = max(lo, xl), min(hi, xr)
        if q <= p:
            continue
        h = xr - xl
        out[k] += ((xr - p) ** 2 - (xr - q) ** 2) / (2 * h)
        out[k + 1] += ((q - xl) ** 2 - (p - xl) ** 2) / (2 * h)
    return out


def discretize(parameters, N, a_at="midpoints", quadrature="exact"):
    """A_h, B_h (all inputs: distributed first, then the flux input), C_h on the state nodes.
    (`a_at`, `quadrature` exist to show that the comparison has teeth; the reference uses the
    defaults, which are heat_rod's documented scheme.)"""
    P = parameters
    length = float(P["length"])
    a, r = expression(P["a"], "x"), expression(P["r"], "x")
    x = np.arange(N + 1) * length / N
    h = length / N
    ends = (str(P["left"]).lower(), str(P["right"]).lower())
    for end in ends:
        if end not in ("neumann", "dirichlet"):
            raise Unsupported(f"end condition {end}")
    weight = np.full(N + 1, h)
    weight[0] = weight[N] = h / 2
    a_element = a(x[:-1] + h / 2) if a_at == "midpoints" else 0.5 * (a(x[:-1]) + a(x[1:]))  # else: average
    if np.any(a(np.linspace(0, length, 1001)) <= 0):
        raise Unsupported("a <= 0")
    K = np.zeros((N + 1, N + 1))                # stiffness int a phi_j' phi_k'
    for k in range(N):
        s = a_element[k] / h
        K[k, k] += s
        K[k + 1, k + 1] += s
        K[k, k + 1] -= s
        K[k + 1, k] -= s
    A_full = -K / weight[:, None] + np.diag(r(x))  # lumped mass: r z enters as r(x_k) z_k
    keep = np.arange(N + 1)
    if ends[0] == "dirichlet":
        keep = keep[1:]
    if ends[1] == "dirichlet":
        keep = keep[:-1]

    def integrals(lo, hi):
        if quadrature == "exact":
            return hat_integrals(x, lo, hi)
        inside = ((x >= lo) & (x <= hi)).astype(float)   # the nodal (trapezoid-like) rule
        return inside * weight

    columns = []
    for j in range(1, int(P["inputs"]) + 1):
        lo, hi = float(P[f"input{j}_from"]), float(P[f"input{j}_to"])
        columns.append(integrals(lo, hi) / (hi - lo) / weight)
    flux = str(P["flux_input"]).lower()
    if flux in ("left", "right"):
        column = np.zeros(N + 1)
        if flux == "left":
            if ends[0] != "neumann":
                raise Unsupported("flux input at a Dirichlet end")
            column[0] = -a(np.array([0.0]))[0] / weight[0]
        else:
            if ends[1] != "neumann":
                raise Unsupported("flux input at a Dirichlet end")
            column[N] = a(np.array([length]))[0] / weight[N]
        columns.append(column)
    rows = []
    for i in range(1, int(P["outputs"]) + 1):
        lo, hi = float(P[f"output{i}_from"]), float(P[f"output{i}_to"])
        rows.append(integrals(lo, hi) / (hi - lo))
    return {"x": x, "keep": keep, "A": A_full[np.ix_(keep, keep)],
            "B": np.array(columns).T[keep], "C": np.array(rows)[:, keep]}


def internal_model(frequencies, p, order="per_output"):
    """G1, G2 of eta' = G1 eta + G2 e (docs/regulation.md): per frequency S_k = [0], b_k = [1] for
    w_k = 0 and S_k = [[0, w_k], [-w_k, 0]], b_k = [0; 1] otherwise, one copy per regulated output.
    The copies' order inside a frequency is a convention the controller shares (it reads eta):
      order = "kron"        G1 block S_k (x) I_p, G2 block b_k (x) I_p (stacked);
      order = "per_output"  G1 block I_p (x) S_k, G2 block I_p (x) b_k: the pair of output 1, then
                            of output 2 (docs/regulation.md).
    G2 is n_eta x p."""
    blocks1, blocks2 = [], []
    I = np.eye(p)
    for w in frequencies:
        S, b = (np.zeros((1, 1)), np.ones((1, 1))) if w == 0 else \
            (np.array([[0.0, w], [-w, 0.0]]), np.array([[0.0], [1.0]]))
        if order == "kron":
            blocks1.append(np.kron(S, I)); blocks2.append(np.kron(b, I))
        else:
            blocks1.append(np.kron(I, S)); blocks2.append(np.kron(I, b))
    return la.block_diag(*blocks1), np.vstack(blocks2)


def choose_internal_model(frequencies, p, run):
    """The ordering whose G1 is /design/E (the PDE alone: E_a = G1) and whose G2 C_h is the
    controller's copy of it; per_output when the file cannot tell."""
    for order in ("kron", "per_output"):
        G1, G2 = internal_model(frequencies, p, order)
        E = run.get("E")
        if E is not None and E.shape == G1.shape and np.array_equal(E, G1):
            return G1, G2, order
    G1, G2 = internal_model(frequencies, p, "per_output")
    return G1, G2, "per_output (not confirmed by /design/E)"


# ----------------------------------------------------------------------------------------------
# The run file
# ----------------------------------------------------------------------------------------------
def sparse(group):
    return sp.csc_matrix((group["data"][:], group["indices"][:], group["indptr"][:]),
                         shape=(int(group.attrs["rows"]), int(group.attrs["cols"]))).toarray()


def attr(obj, name, default=None):
    value = obj.attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else value


def read_run(path):
    with h5py.File(path, "r") as f:
        status = attr(f, "status")
        if status != "complete":
            raise Unsupported(f"run file status {status!r}")
        g = f["design/realization"]
        if attr(g, "output") != "control":
            raise Unsupported("the realization is not a controller")
        A = sparse(g["A"])
        if "A_left" in g:
            A = A + sparse(g["A_left"]) @ sparse(g["A_right"])
        ports = [(attr(g[f"input_{i}"], "signal"), sparse(g[f"input_{i}/B"]), sparse(g[f"input_{i}/D"]))
                 for i in range(int(attr(g, "inputs")))]
        blocks = {}
        for line in attr(g, "blocks", "").splitlines():
            name, offset, size = line.split()
            blocks[name] = (int(offset), int(size))
        run = {"A_c": A, "A_c_sparse": sparse(g["A"]), "C_c": sparse(g["C"]), "ports": ports, "blocks": blocks,
               "t": f["trajectory/t"][:].ravel(), "e": f["trajectory/regulation_error"][:],
               "u": f["trajectory/u"][:], "y": f["trajectory/y"][:]}
        for name, key in (("eta", "trajectory/internal_model"), ("controller", "trajectory/controller"),
                          ("E", "design/E"), ("Pi_h", "design/Pi_h"), ("PiB_h", "design/PiB_h"),
                          ("z_nodes", "grid/node_index"), ("d_z", "trajectory/pde_disturbance"),
                          ("reference", "trajectory/reference")):
            if key in f:
                run[name] = f[key][:]
        if "trajectory/z/z" in f:
            run["z_profiles"] = f["trajectory/z/z"][0]
            run["z_profile_nodes"] = f["grid/node_index"][:] if "grid/node_index" in f else None
        run["moved"] = attr(f["design"], "record_summary", "")
    return run


# ----------------------------------------------------------------------------------------------
# The closed loop
# ----------------------------------------------------------------------------------------------
def assemble(disc, G1, G2, run, undriven):
    """The loop X' = M X + F q(t), X = [z; eta; x_c], q = [r; d_z]; u = U X, e = E X - r."""
    A_h, B_h, C_h = disc["A"], disc["B"], disc["C"]
    n_z, p, n_eta, n_c = A_h.shape[0], C_h.shape[0], G1.shape[0], run["A_c"].shape[0]
    m_all = B_h.shape[1]
    undriven0 = [i - 1 for i in undriven]
    driven0 = [j for j in range(m_all) if j not in undriven0]
    B_u, B_d = B_h[:, driven0], B_h[:, undriven0]
    n = n_z + n_eta + n_c
    iz, ie, ic = slice(0, n_z), slice(n_z, n_z + n_eta), slice(n_z + n_eta, n)
    if run["C_c"].shape != (len(driven0), n_c):
        raise Unsupported(f"the realization's output has {run['C_c'].shape[0]} rows, "
                          f"the rod {len(driven0)} driven inputs")
    # The signals the realization may read, as maps of X.
    Y = np.zeros((p, n)); Y[:, iz] = C_h
    H = np.zeros((n_eta, n)); H[:, ie] = np.eye(n_eta)
    Z = np.zeros((n_z, n)); Z[:, iz] = np.eye(n_z)
    signals = []
    for name, B, D in run["ports"]:
        if name == "y":   # y_a = [C_h z; eta] (the PDE alone: G = 0, H_r = I; the controller knows eta)
            S = np.vstack([Y, H]) if B.shape[1] == p + n_eta else Y
        elif name == "x":  # the cascade state [w_a; z_h] = [eta; z]
            S = np.vstack([H, Z])
        else:
            raise Unsupported(f"realization port {name}")
        if S.shape[0] != B.shape[1]:
            raise Unsupported(f"port {name}: {B.shape[1]} columns for a signal of {S.shape[0]}")
        signals.append((S, B, D))
    U = np.zeros((len(driven0), n)); U[:, ic] = run["C_c"]
    for S, _, D in signals:
        U += D @ S
    M = np.zeros((n, n))
    M[iz, iz] = A_h
    M[iz] += B_u @ U
    M[ie, iz] = G2 @ C_h
    M[ie, ie] = G1
    M[ic, ic] = run["A_c"]
    for S, B, _ in signals:
        M[ic] += B @ S
    F = np.zeros((n, p + len(undriven0)))      # q = [r; d_z]
    F[ie, :p] = -G2
    F[iz, p:] = B_d
    E = Y
    return {"M": M, "F": F, "U": U, "E": E, "p": p, "slices": (iz, ie, ic), "n": n}


def exogenous(scenario, p):
    refs = scenario["reference"] + ["0"] * (p - len(scenario["reference"]))
    if len(scenario["disturbance"]) != len(scenario["undriven"]):
        raise Unsupported("pde_disturbance: as many signals as inputs")
    funcs = [expression(s, "t") for s in refs + scenario["disturbance"]]

    def q(t):
        t = np.asarray(t, dtype=float)
        return np.array([f(t) for f in funcs])
    return q


def simulate_radau(loop, q, X0, t_out):
    M, F = loop["M"], loop["F"]
    solution = solve_ivp(lambda t, X: M @ X + F @ q(t), (t_out[0], t_out[-1]), X0, method="Radau",
                         t_eval=t_out, jac=M, rtol=RTOL, atol=ATOL)
    if not solution.success:
        raise RuntimeError(f"Radau: {solution.message}")
    return solution.y.T, solution.nfev


def simulate_exact(loop, q, frequencies, X0, t_out):
    """Exact in time when q is a combination of cos/sin(w_k t), else None."""
    M, F = loop["M"], loop["F"]
    t_end = t_out[-1]
    samples = np.linspace(0.0, t_end, 257)
    basis, terms = [], []
    for w in sorted(set(frequencies)):
        if w == 0:
            basis.append(np.ones_like(samples)); terms.append((w, "c"))
        else:
            basis += [np.cos(w * samples), np.sin(w * samples)]; terms += [(w, "c"), (w, "s")]
    basis = np.array(basis).T
    values = q(samples).T
    coefficients, *_ = np.linalg.lstsq(basis, values, rcond=None)
    if np.max(np.abs(basis @ coefficients - values)) > 1e-12 * max(1.0, np.max(np.abs(values))):
        return None
    amplitude = {}                               # q = Re sum_w c_w e^{i w t}, c_w = a_w - i b_w
    for (w, kind), row in zip(terms, coefficients):
        amplitude.setdefault(w, np.zeros(values.shape[1], complex))
        amplitude[w] += row if kind == "c" else -1j * row
    n = M.shape[0]
    responses = {w: np.linalg.solve(1j * w * np.eye(n) - M, F @ c) for w, c in amplitude.items()}

    def particular(t):
        return sum((v * np.exp(1j * w * t)).real for w, v in responses.items())
    steps = np.diff(t_out)
    dt = t_end / (t_out.size - 1)
    uniform = np.max(np.abs(steps - dt)) < 1e-12
    Phi = la.expm(M * dt) if uniform else None
    Yh = X0 - particular(t_out[0])
    out = np.empty((t_out.size, n))
    out[0] = X0
    for k in range(1, t_out.size):
        Yh = (Phi if uniform else la.expm(M * steps[k - 1])) @ Yh
        out[k] = Yh + particular(t_out[k])
    return out


# ----------------------------------------------------------------------------------------------
def relative(a, b):
    scale = np.max(np.abs(b))
    return np.max(np.abs(a - b)) / (scale if scale > 0 else 1.0)


def cross_checks(disc, G1, G2, run, z0_nodal, n_eta):
    """(name, relative difference) of this model against what the run file stores."""
    A_h, B_h, C_h = disc["A"], disc["B"], disc["C"]
    n_z = A_h.shape[0]
    checks = []
    blocks = run["blocks"]
    if "controller_z" in blocks and "controller_w" in blocks:
        oz, nz = blocks["controller_z"]
        ow, nw = blocks["controller_w"]
        if nz == n_z and nw == n_eta:
            copy = run["A_c_sparse"][oz:oz + nz, oz:oz + nz]
            checks.append(("A_h vs the controller's PDE copy", relative(A_h, copy)))
            checks.append(("G2 C_h vs the controller's w<-z block",
                           relative(G2 @ C_h, run["A_c_sparse"][ow:ow + nw, oz:oz + nz])))
    if "E" in run and run["E"].shape == G1.shape:
        checks.append(("G1 vs /design/E", relative(G1, run["E"])))
    if "Pi_h" in run and run["Pi_h"].shape == (n_eta, n_z):
        Pi = run["Pi_h"]
        residual = run["E"] @ Pi - Pi @ A_h - G2 @ C_h       # E Pi - Pi A_h = F C_h (F = G2 H_r = G2)
        checks.append(("Sylvester residual of Pi_h with A_h, C_h",
                       np.max(np.abs(residual)) / np.max(np.abs(Pi @ A_h))))
        if "PiB_h" in run:
            m = run["PiB_h"].shape[1]
            checks.append(("Pi_h B_h vs /design/PiB_h", relative(Pi @ B_h[:, :m], run["PiB_h"])))
    if run.get("z_profiles") is not None:
        nodes = run["z_profile_nodes"]
        stored = dict(zip(nodes.tolist(), run["z_profiles"].tolist()))
        common = [k for k in disc["keep"].tolist() if k in stored]
        mine = dict(zip(disc["keep"].tolist(), z0_nodal.tolist()))
        checks.append(("z(0) vs /trajectory/z/z[0]",
                       relative(np.array([mine[k] for k in common]), np.array([stored[k] for k in common]))))
    checks.append(("C_h z(0) vs y(0)", relative(C_h @ z0_nodal, run["y"][0])))
    if "controller" in run:
        checks.append(("x_c(0) = 0 (stored)", float(np.max(np.abs(run["controller"][0])))))
    return checks


def main(argv):
    if len(argv) != 3:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    started = time.perf_counter()
    try:
        scenario = load_scenario(argv[2])
        run = read_run(argv[1])
        disc = discretize(scenario["parameters"], scenario["N"])
        p = disc["C"].shape[0]
        G1, G2, order = choose_internal_model(scenario["frequencies"], p, run)
        loop = assemble(disc, G1, G2, run, scenario["undriven"])
    except Unsupported as error:
        print(f"rod_loop_reference: unsupported: {error}")
        return 2
    n_eta = G1.shape[0]
    iz, ie, ic = loop["slices"]
    z0 = expression(scenario["z0"], "x")(disc["x"][disc["keep"]])
    X0 = np.zeros(loop["n"])
    X0[iz] = z0
    t = run["t"]
    if abs(t[0]) > 0 or abs(t[-1] - scenario["t_end"]) > 1e-9:
        print(f"rod_loop_reference: the run covers [{t[0]}, {t[-1]}], the scenario [0, {scenario['t_end']}]")
        return 1
    q = exogenous(scenario, p)

    checks = cross_checks(disc, G1, G2, run, z0, n_eta)
    abscissa = np.max(np.linalg.eigvals(loop["M"]).real)

    X, nfev = simulate_radau(loop, q, X0, t)
    radau_seconds = time.perf_counter() - started
    r_t = q(t)[:p].T
    e_ref = X @ loop["E"].T - r_t
    u_ref = X @ loop["U"].T
    X_exact = simulate_exact(loop, q, scenario["frequencies"], X0, t)

    e_diff = relative(e_ref, run["e"])
    u_diff = relative(u_ref, run["u"])
    eta_diff = relative(X[:, ie], run["eta"]) if "eta" in run else float("nan")
    lines = [f"  {name:45s} {value:.2e}" for name, value in checks]
    bad_checks = [name for name, value in checks if not value <= CROSS_CHECK]
    exact_note = "exact: n/a"
    if X_exact is not None:
        e_exact = X_exact @ loop["E"].T - r_t
        radau_error = relative(e_ref, e_exact)
        exact_note = (f"Radau vs exact {radau_error:.1e}, run vs exact {relative(e_exact, run['e']):.1e}")
        lines.append(f"  {'reference: Radau vs exact-in-time e':45s} {radau_error:.2e}")
    lines.append(f"  {'internal model ordering':45s} {order}")
    lines.append(f"  {'loop spectral abscissa':45s} {abscissa:.5f}")
    lines.append(f"  {'eta: max diff / max|eta|':45s} {eta_diff:.2e}")
    ok = e_diff <= TOLERANCE and u_diff <= TOLERANCE and not bad_checks
    seconds = time.perf_counter() - started
    if os.environ.get("ROD_REFERENCE_VERBOSE") or bad_checks:
        print("\n".join(lines))
    if bad_checks:
        print(f"rod_loop_reference: cross-check(s) above {CROSS_CHECK:.0e}: {', '.join(bad_checks)}")
    print(f"rod_loop_reference: {'ok' if ok else 'MISMATCH'}: max|e_ref - e_run|/max|e| = {e_diff:.2e}, "
          f"max|u_ref - u_run|/max|u| = {u_diff:.2e} (tolerance {TOLERANCE:.0e}); {exact_note}; "
          f"{loop['n']} states, {t.size} times, Radau {nfev} RHS, {seconds:.2f} s "
          f"(Radau done at {radau_seconds:.2f} s); cross-checks <= "
          f"{max(v for _, v in checks):.1e}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
