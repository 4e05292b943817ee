#!/usr/bin/python3
"""Independent reference values of G(s) for the heat_rod plugin (numpy/scipy only).

Problem
-------
    z_t = (a(x) z_x)_x + r(x) z + sum_j b_j(x) u_j   on (0, L),
each end dirichlet (z = 0) or neumann (z_x = 0); a neumann end may carry the flux input
z_x(end) = u instead (then the last input).  b_j = 1/(to_j - from_j) on [from_j, to_j] and
y_i = average of z over [from_i, to_i].  G(s) is q x m: for a distributed input column solve
    s z - (a z')' - r z = b_j   with the homogeneous end conditions,
for the flux column the homogeneous equation with z_x(end) = 1; G_ij = average of z over output i.

Method: the Sturm-Liouville Green's function (no collocation, no finite differences)
--------------------------------------------------------------------------------------
With p = a phi', the homogeneous equation is the first-order system
    phi' = p / a,   p' = (s - r) phi.
phi_L solves it from x = 0 with the left condition (neumann: phi = 1, p = 0; dirichlet: phi = 0,
p = 1), phi_R from x = L backwards with the right one.  K = p_L phi_R - phi_L p_R
(= -a (phi_L phi_R' - phi_L' phi_R)) is constant, and the jump condition -a [g_x] = 1 gives
    g(x, xi) = phi_L(min(x, xi)) phi_R(max(x, xi)) / K,
so z_j(x) = (phi_R(x) A_j(x) + phi_L(x) Abar_j(x)) / K with A_j(x) = int_0^x phi_L b_j and
Abar_j(x) = int_x^L phi_R b_j (no separation into disjoint/overlapping cases is needed: the split
at x = xi is built into A_j and Abar_j), and a z_j' = (p_R A_j + p_L Abar_j) / K.  The flux
column is z = phi_R a(0) / p_R(0) (left flux) or z = phi_L a(L) / p_L(L) (right flux).

Both passes are scipy's DOP853 (complex y, rtol 3e-14, piece by piece):
  1. from L to 0: (phi_R, p_R, Abar_j), stored at the nodes;
  2. from 0 to L: (phi_L, p_L, A_j), on each piece together with (phi_R, p_R, Abar_j) restarted
     from pass 1, and the running integrals int c_i K z_j, int c_i phi_L, int c_i phi_R.
The nodes are every interval end plus a subdivision into pieces of length <= 0.5 / max Re k,
k = sqrt((s - r) / a): phi_R is recessive in the forward direction, and over such a piece its
integration error grows by at most e^1.  On each piece b_j and c_i are constant, so every
integrand is smooth there and the running integrals are as accurate as the ODE.  Each piece
starts from states scaled to |(phi, p)| = 1 (atol 1e-30 on that scale: relative error control
per component, whatever the growth e^{k x} of phi_L and phi_R).

Error estimate: a second run with rtol 3e-13 and 0.7 x the piece length;
    max( max_ij |G - G_check| / max(1, |G_ij|),  Wronskian drift of either run ),
the drift being max |K(node) - K(0)| / |K(0)| over the nodes (K from the forward phi_L and the
backward phi_R: the two passes checked against each other).  Over CONFIGS x S_VALUES the
estimate is at most 3.8e-13 (for 1000j; <= 3.7e-13 elsewhere).

Coefficients a, r are muparser expressions in x translated to numpy (^ -> **, _pi -> pi,
_e -> e, ln and log -> natural log, log2, log10, sqrt, exp, abs, sign, sin ... atanh, and
two-argument min, max).

Self-checks (run this file: /usr/bin/python3 tests/plugins/heat_rod_reference.py, ~25 s)
----------------------------------------------------------------------------------------
Deviations are max_ij |G_ij - G_check_ij| / max(1, |G_check_ij|), the measure of
tests/python/test_heat_rod.py.
(1) Constant a, r, against formulas that use no ODE solver: the eigenfunction series
        G_ij = sum_k <c_i, phi_k><b_j, phi_k> / (s - lambda_k),   lambda_k = r - a mu_k^2,
    phi_k = sqrt(2/L) cos(mu_k x) or sin(mu_k x) (sqrt(1/L) for mu_0 = 0 of neumann/neumann),
    mu_k = (k + 1/2) pi / L (mixed ends), (k + 1) pi / L (dirichlet/dirichlet), k pi / L
    (neumann/neumann), 2^21 terms (terms ~ k^-4, tail < 1e-17), for the distributed columns;
    closed forms (z'' = k^2 z, k = sqrt((s - r) / a)) for the flux columns:
        left flux, right dirichlet:  z = -sinh(k (L - x)) / (k cosh(k L)),
        right flux, left neumann:    z =  cosh(k x) / (k sinh(k L)),
    averaged exactly.  Cases: constant_nd and dd of CONFIGS, a neumann/dirichlet rod with
    a = 1.5, r = 0.3 and left flux, a neumann/neumann rod with a = 0.7, r = -0.5, right flux and
    an output overlapping the input; every s of S_VALUES (36 evaluations).  Largest
    deviation: 2.6e-15.  This also fixes the sign of g (K = p_L phi_R - phi_L p_R).
(2) Every configuration of CONFIGS (variable a in rorpack_heat_1d_3 and nn_reaction), every s of
    S_VALUES: a vertex-centred finite-volume scheme (half cells at neumann ends, fluxes
    a(x_{i+1/2}) (z_{i+1} - z_i) / h, exact cell integrals of b_j, the flux input in the end
    cell's balance, trapezoid outputs) with every interval end on a node, h = L / (20 2^n),
    n = 0..6, solved in extended precision (complex256 Thomas algorithm) and extrapolated in
    h^2 (4 Richardson columns).  Largest deviation per configuration: rorpack_heat_1d_3 5.1e-14,
    constant_nd 1.4e-14, nn_reaction 1.8e-13 (its Richardson table's last correction is
    3.7e-13, so this is the finite volumes' error), dd 2.7e-15.  The finest grid alone deviates
    by up to 2.0e-7, so the agreement is the extrapolation's, not a coincidence of the grid.
Runtime of one transfer_function call (both runs): 0.1-0.2 s for |s| <= 6, 0.25-0.35 s at
50+100j, 0.55-1.2 s at 1000j (the pieces shrink like 1/sqrt|s|).
"""
import re
import time

import numpy as np
from scipy.integrate import solve_ivp

DEFAULTS = {
    "length": 1.0, "a": "1", "r": "0", "left": "neumann", "right": "dirichlet",
    "inputs": 2, "input1_from": 0.3, "input1_to": 0.4, "input2_from": 0.6, "input2_to": 0.7,
    "outputs": 2, "output1_from": 0.1, "output1_to": 0.2, "output2_from": 0.8, "output2_to": 0.9,
    "flux_input": "none",
}

CONFIGS = [
    ("rorpack_heat_1d_3", {"a": "1+0.5*cos(5*_pi*x/2)", "flux_input": "left"}),
    ("constant_nd", {"a": "1"}),
    ("nn_reaction", {"left": "neumann", "right": "neumann", "a": "1+x", "r": "-0.5",
                     "inputs": 1, "input1_from": 0.2, "input1_to": 0.7,
                     "outputs": 2, "output1_from": 0.5, "output1_to": 0.9,
                     "output2_from": 0.0, "output2_to": 0.1, "flux_input": "right"}),
    ("dd", {"left": "dirichlet", "right": "dirichlet", "a": "2", "length": 2,
            "inputs": 2, "input1_from": 0.6, "input1_to": 0.8, "input2_from": 1.2, "input2_to": 1.4,
            "outputs": 1, "output1_from": 0.5, "output1_to": 1.5}),
]

S_VALUES = [1j, -1j, 0.05 + 3j, 1.0, 2 + 1j, -0.3 + 2.5j, 6j, 50 + 100j, 1000j]

RTOL, RTOL_CHECK = 3e-14, 3e-13
ATOL = 1e-30  # on states normalised to |(phi, p)| = 1 at each piece's start

# ---------------------------------------------------------------------------------------------
# muparser expressions -> numpy
# ---------------------------------------------------------------------------------------------
_NAMES = {
    "x": None, "_pi": np.pi, "_e": np.e,
    "sin": np.sin, "cos": np.cos, "tan": np.tan, "asin": np.arcsin, "acos": np.arccos,
    "atan": np.arctan, "sinh": np.sinh, "cosh": np.cosh, "tanh": np.tanh, "asinh": np.arcsinh,
    "acosh": np.arccosh, "atanh": np.arctanh, "exp": np.exp, "sqrt": np.sqrt, "ln": np.log,
    "log": np.log, "log10": np.log10, "log2": np.log2, "abs": np.abs, "sign": np.sign,
    "min": np.minimum, "max": np.maximum,
}
_NUMBER = r"\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?"
_TOKEN = re.compile(rf"\s*(?:({_NUMBER})|([A-Za-z_]\w*)|(.))")


def coefficient(expression):
    """A muparser expression in x as a numpy function of x (scalar or array)."""
    pieces = []
    for number, name, other in _TOKEN.findall(str(expression).strip()):
        if number:
            pieces.append(number)
        elif name:
            if name not in _NAMES:
                raise ValueError(f"unknown name {name!r} in {expression!r}")
            pieces.append("_" + name if name != "x" else "x")
        elif other in "+-*/(),":
            pieces.append(other)
        elif other == "^":
            pieces.append("**")
        elif other.strip():
            raise ValueError(f"unsupported character {other!r} in {expression!r}")
    code = compile(" ".join(pieces), str(expression), "eval")
    namespace = {"_" + k: v for k, v in _NAMES.items() if v is not None}

    def f(x):
        return eval(code, {"__builtins__": {}}, dict(namespace, x=x)) + 0.0 * x

    return f


# ---------------------------------------------------------------------------------------------
# parameters
# ---------------------------------------------------------------------------------------------
def problem(params):
    """The parameters (strings or numbers) as numbers, functions and interval lists."""
    p = dict(DEFAULTS, **params)
    number = {k: float(p[k]) for k in p if k.endswith(("_from", "_to")) or k == "length"}
    rod = {
        "L": number["length"], "a": coefficient(p["a"]), "r": coefficient(p["r"]),
        "left": str(p["left"]).lower(), "right": str(p["right"]).lower(),
        "flux": str(p["flux_input"]).lower(),
        "inputs": [(number[f"input{j}_from"], number[f"input{j}_to"])
                   for j in range(1, int(float(p["inputs"])) + 1)],
        "outputs": [(number[f"output{i}_from"], number[f"output{i}_to"])
                    for i in range(1, int(float(p["outputs"])) + 1)],
    }
    for end in ("left", "right"):
        if rod[end] not in ("neumann", "dirichlet"):
            raise ValueError(f"{end} = {rod[end]!r}")
    if rod["flux"] not in ("none", "left", "right") or (
            rod["flux"] != "none" and rod[rod["flux"]] != "neumann"):
        raise ValueError(f"flux_input = {rod['flux']!r} needs a neumann end")
    return rod


def densities(intervals, x):
    """1/(to - from) on each interval, evaluated at a point x inside a piece (not at its ends)."""
    return np.array([1.0 / (t - f) if f < x < t else 0.0 for f, t in intervals], dtype=complex)


def nodes(rod, s, fraction):
    """All interval ends, pieces subdivided to length <= fraction / max Re k."""
    ends = [0.0, rod["L"]] + [e for pair in rod["inputs"] + rod["outputs"] for e in pair]
    ends = np.unique(np.clip(ends, 0.0, rod["L"]))
    x = np.linspace(0.0, rod["L"], 2001)
    growth = np.max(np.sqrt((s - rod["r"](x)) / rod["a"](x) + 0j).real)
    h = fraction / max(growth, 1e-300)
    out = [ends[0]]
    for lo, hi in zip(ends[:-1], ends[1:]):
        n = max(1, int(np.ceil((hi - lo) / h)))
        out.extend(lo + (hi - lo) * np.arange(1, n + 1) / n)
    out[-1] = rod["L"]
    return np.array(out)


def initial(bc):
    """(phi, a phi') at an end: neumann phi' = 0, dirichlet phi = 0."""
    return np.array([1.0, 0.0] if bc == "neumann" else [0.0, 1.0], dtype=complex)


# ---------------------------------------------------------------------------------------------
# the two passes
# ---------------------------------------------------------------------------------------------
def integrate(rhs, lo, hi, y0, rtol):
    sol = solve_ivp(rhs, (lo, hi), y0, method="DOP853", rtol=rtol, atol=ATOL)
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y[:, -1]


def scale(state):
    """1 / |(phi, p)|: the factor that makes a piece's start state O(1)."""
    return 1.0 / np.hypot(abs(state[0]), abs(state[1]))


def backward_pass(rod, s, x, rtol):
    """(phi_R, p_R, Abar_1..m) at every node, from x = L down to 0."""
    m = len(rod["inputs"])
    states = np.zeros((len(x), 2 + m), dtype=complex)
    states[-1, :2] = initial(rod["right"])
    for k in range(len(x) - 1, 0, -1):
        b = densities(rod["inputs"], 0.5 * (x[k - 1] + x[k]))

        def rhs(t, y, b=b):
            return np.concatenate(([y[1] / rod["a"](t), (s - rod["r"](t)) * y[0]], -b * y[0]))

        sigma = scale(states[k])
        states[k - 1] = integrate(rhs, x[k], x[k - 1], sigma * states[k], rtol) / sigma
    return states


def forward_pass(rod, s, x, right, rtol):
    """Running integrals int c_i K z_j, int c_i phi_L, int c_i phi_R over [0, L]; K at the nodes.

    State: phi_L, p_L, A_1..m, then per piece restarted phi_R, p_R, Abar_1..m, and the running
    integrals Z (q x m, of c_i (phi_R A_j + phi_L Abar_j)), FL (q), FR (q)."""
    m, q = len(rod["inputs"]), len(rod["outputs"])
    left = np.concatenate((initial(rod["left"]), np.zeros(m)))
    totals = np.zeros(q * m + 2 * q, dtype=complex)
    wronskian = [left[1] * right[0, 0] - left[0] * right[0, 1]]
    for k in range(len(x) - 1):
        middle = 0.5 * (x[k] + x[k + 1])
        b, c = densities(rod["inputs"], middle), densities(rod["outputs"], middle)

        def rhs(t, y, b=b, c=c):
            phi_l, p_l, a_l = y[0], y[1], y[2:2 + m]
            phi_r, p_r, a_r = y[2 + m], y[3 + m], y[4 + m:4 + 2 * m]
            inv_a, reaction = 1.0 / rod["a"](t), s - rod["r"](t)
            z = phi_r * a_l + phi_l * a_r
            return np.concatenate(([p_l * inv_a, reaction * phi_l], b * phi_l,
                                   [p_r * inv_a, reaction * phi_r], -b * phi_r,
                                   np.outer(c, z).ravel(), c * phi_l, c * phi_r))

        sl, sr = scale(left), scale(right[k])
        y0 = np.concatenate((sl * left, sr * right[k], np.zeros_like(totals)))
        y = integrate(rhs, x[k], x[k + 1], y0, rtol)
        unscale = np.concatenate((np.full(q * m, 1.0 / (sl * sr)), np.full(q, 1.0 / sl),
                                  np.full(q, 1.0 / sr)))
        left, totals = y[:2 + m] / sl, totals + y[4 + 2 * m:] * unscale
        wronskian.append(left[1] * right[k + 1, 0] - left[0] * right[k + 1, 1])
    return totals, left, np.array(wronskian)


def green(rod, s, rtol, fraction):
    """G(s) by the Green's function, and the relative Wronskian drift over the nodes."""
    m, q = len(rod["inputs"]), len(rod["outputs"])
    x = nodes(rod, s, fraction)
    right = backward_pass(rod, s, x, rtol)
    totals, left_end, wronskian = forward_pass(rod, s, x, right, rtol)
    K = wronskian[0]
    columns = [totals[:q * m].reshape(q, m) / K]
    if rod["flux"] == "left":  # z = phi_R a(0) / p_R(0)
        columns.append((totals[q * m + q:] * rod["a"](0.0) / right[0, 1])[:, None])
    elif rod["flux"] == "right":  # z = phi_L a(L) / p_L(L)
        columns.append((totals[q * m:q * m + q] * rod["a"](rod["L"]) / left_end[1])[:, None])
    drift = np.max(np.abs(wronskian - K)) / abs(K)
    return np.hstack(columns), drift


def transfer_function(params, s):
    """(G(s) as a q x m complex array, error estimate relative to max(1, |G_ij|))."""
    rod, s = problem(params), complex(s)
    g, drift = green(rod, s, RTOL, 0.5)
    check, drift_check = green(rod, s, RTOL_CHECK, 0.35)
    error = np.max(np.abs(g - check) / np.maximum(1.0, np.abs(g)))
    return g, float(max(error, drift, drift_check))


# ---------------------------------------------------------------------------------------------
# self-checks: constant coefficients in closed form, finite volumes with Richardson
# ---------------------------------------------------------------------------------------------
def modes(rod, k):
    """mu_k and the antiderivative of the L2-normalised eigenfunction phi_k (indices k), for
    constant a, r: phi_k = cos(mu_k x) (neumann left end) or sin(mu_k x) (dirichlet)."""
    L, left, right = rod["L"], rod["left"], rod["right"]
    shift = {("neumann", "neumann"): 0.0, ("dirichlet", "dirichlet"): 1.0}.get((left, right), 0.5)
    mu = (k + shift) * np.pi / L
    norm = np.where(mu == 0, np.sqrt(1.0 / L), np.sqrt(2.0 / L))
    safe = np.where(mu == 0, 1.0, mu)
    if left == "neumann":
        return mu, lambda x: norm * np.where(mu == 0, x, np.sin(mu * x) / safe)
    return mu, lambda x: -norm * np.cos(mu * x) / safe


def series(rod, s, terms=2 ** 21, chunk=2 ** 17):
    """Distributed columns of G by the eigenfunction series (constant a, r)."""
    a, r = float(rod["a"](0.0)), float(rod["r"](0.0))
    g = np.zeros((len(rod["outputs"]), len(rod["inputs"])), dtype=complex)
    for start in range(0, terms, chunk):
        mu, primitive = modes(rod, np.arange(start, start + chunk, dtype=float))
        weight = 1.0 / (s - (r - a * mu ** 2))
        avg = [(primitive(t) - primitive(f)) / (t - f) for f, t in rod["outputs"] + rod["inputs"]]
        c, b = np.array(avg[:g.shape[0]]), np.array(avg[g.shape[0]:])
        g += (c * weight) @ b.T
    return g


def flux_closed_form(rod, s):
    """Flux column for constant a, r: left flux with a dirichlet right end, or right flux with a
    neumann left end; z'' = k^2 z."""
    a, r, L = float(rod["a"](0.0)), float(rod["r"](0.0)), rod["L"]
    k = np.sqrt((s - r) / a + 0j)
    out = []
    for f, t in rod["outputs"]:
        if rod["flux"] == "left" and rod["right"] == "dirichlet":
            integral = (np.cosh(k * (L - t)) - np.cosh(k * (L - f))) / (k * k * np.cosh(k * L))
        elif rod["flux"] == "right" and rod["left"] == "neumann":
            integral = (np.sinh(k * t) - np.sinh(k * f)) / (k * k * np.sinh(k * L))
        else:
            raise NotImplementedError
        out.append(integral / (t - f))
    return np.array(out)[:, None]


def exact_constant(params, s):
    rod = problem(params)
    g = series(rod, s)
    return np.hstack([g, flux_closed_form(rod, s)]) if rod["flux"] != "none" else g


def tridiagonal_solve(diag, off, rhs):
    """Symmetric tridiagonal system (diag, off = super = sub diagonal), Thomas algorithm in the
    precision of its arguments (complex256 here), rhs with one column per input."""
    n = len(diag)
    upper, y = np.empty(n, dtype=diag.dtype), np.empty_like(rhs)
    pivot = diag[0]
    upper[0], y[0] = off[0] / pivot if n > 1 else 0, rhs[0] / pivot
    for i in range(1, n):
        pivot = diag[i] - off[i - 1] * upper[i - 1]
        upper[i] = off[i] / pivot if i < n - 1 else 0
        y[i] = (rhs[i] - off[i - 1] * y[i - 1]) / pivot
    for i in range(n - 2, -1, -1):
        y[i] -= upper[i] * y[i + 1]
    return y


def finite_volume(rod, s, n_cells):
    """G(s) on a vertex-centred finite-volume grid of n_cells cells (interval ends on nodes),
    solved in extended precision: in double the diagonal s h + 2 a / h loses ~ eps a / (h^2 |s|)."""
    wide = np.clongdouble
    L = rod["L"]
    h = np.longdouble(L) / n_cells
    x = np.arange(n_cells + 1, dtype=np.longdouble) * h
    a_half = rod["a"]((x[:-1] + 0.5 * h).astype(float)).astype(np.longdouble) / h
    cell = np.full(n_cells + 1, h, dtype=np.longdouble)
    cell[[0, -1]] = 0.5 * h
    diag = (wide(s) - rod["r"](x.astype(float)).astype(np.longdouble)) * cell
    diag[:-1] += a_half
    diag[1:] += a_half
    rhs = []
    for f, t in rod["inputs"]:  # exact cell integrals of b_j
        lo, hi = np.maximum(x - 0.5 * h, 0), np.minimum(x + 0.5 * h, L)
        rhs.append(np.clip(np.minimum(hi, t) - np.maximum(lo, f), 0, None) / np.longdouble(t - f))
    if rod["flux"] == "left":  # -(a z')(0) = -a(0) enters the first cell's balance
        rhs.append(-rod["a"](0.0) * (np.arange(n_cells + 1) == 0))
    elif rod["flux"] == "right":
        rhs.append(rod["a"](L) * (np.arange(n_cells + 1) == n_cells))
    rhs = np.array(rhs, dtype=wide).T
    lo = 0 if rod["left"] == "neumann" else 1
    hi = n_cells + 1 if rod["right"] == "neumann" else n_cells
    z = np.zeros_like(rhs)
    z[lo:hi] = tridiagonal_solve(diag[lo:hi], -a_half[lo:hi - 1], rhs[lo:hi])
    rows = []
    for f, t in rod["outputs"]:  # trapezoid rule on the nodes of [f, t]
        i, j = int(round(f / L * n_cells)), int(round(t / L * n_cells))
        w = np.full(j - i + 1, h)
        w[[0, -1]] *= 0.5
        rows.append(w @ z[i:j + 1] / np.longdouble(t - f))
    return np.array(rows).astype(complex)


def richardson(params, s, levels=7, columns=4, base=20):
    """Finite volumes on h = L / (base 2^n), n < levels, extrapolated in h^2 (columns times);
    (value, last correction, finest unextrapolated value)."""
    rod = problem(params)
    table = [finite_volume(rod, s, base * 2 ** n) for n in range(levels)]
    raw = table[-1]
    for column in range(1, columns + 1):
        table = [(4 ** column * fine - coarse) / (4 ** column - 1)
                 for coarse, fine in zip(table[:-1], table[1:])]
    return table[-1], np.max(np.abs(table[-1] - table[-2])), raw


CONSTANT_CHECKS = [
    ("constant_nd", dict(CONFIGS[1][1])),
    ("dd", dict(CONFIGS[3][1])),
    ("nd_flux_left", {"a": "1.5", "r": "0.3", "flux_input": "left"}),
    ("nn_flux_right", {"right": "neumann", "a": "0.7", "r": "-0.5", "flux_input": "right",
                       "input1_from": 0.2, "input1_to": 0.7,
                       "output1_from": 0.5, "output1_to": 0.9}),
]


def relative(g, exact):
    return float(np.max(np.abs(g - exact) / np.maximum(1.0, np.abs(exact))))


def main():
    np.set_printoptions(precision=17, linewidth=120)
    worst = {"estimate": 0.0, "closed form": 0.0, "finite volumes": 0.0, "finest grid": 0.0}
    for name, params in CONFIGS:
        for s in S_VALUES:
            start = time.perf_counter()
            g, error = transfer_function(params, s)
            elapsed = time.perf_counter() - start
            fv, correction, raw = richardson(params, s)
            worst["estimate"] = max(worst["estimate"], error)
            worst["finite volumes"] = max(worst["finite volumes"], relative(g, fv))
            worst["finest grid"] = max(worst["finest grid"], relative(g, raw))
            print(f"{name:18s} s = {s!s:12s} estimate {error:.1e} ({elapsed:.2f} s), FV "
                  f"{relative(g, fv):.1e} (last correction {correction:.1e}, finest grid "
                  f"{relative(g, raw):.1e})")
    for name, params in CONSTANT_CHECKS:
        for s in S_VALUES:
            deviation = relative(transfer_function(params, s)[0], exact_constant(params, s))
            worst["closed form"] = max(worst["closed form"], deviation)
            print(f"closed form  {name:16s} s = {s!s:12s} {deviation:.1e}")
    print("largest:", {k: f"{v:.1e}" for k, v in worst.items()})
    for s in (1j, 2 + 1j):
        print(f"rorpack_heat_1d_3, s = {s}:")
        print(repr(transfer_function(CONFIGS[0][1], s)[0]))


if __name__ == "__main__":
    main()
