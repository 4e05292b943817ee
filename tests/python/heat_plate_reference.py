#!/usr/bin/env python3
"""Independent reference values for the ``heat_plate`` plugin (numpy/scipy only).

Problem
-------
    z_t = a (z_xx + z_yy) + r z   on (0, Lx) x (0, Ly),
each edge neumann (dz/dn = 0), dirichlet (z = 0) or robin (dz/dn + beta z = 0,
beta > 0).  Input: boundary flux b(tau) u(t) on a segment of a non-dirichlet
edge, output: average of z over a segment of a non-dirichlet edge.  The scalar
transfer function is evaluated from the double eigenfunction series

    G(s) = a * sum_{j,k} p_j q_k / (s - r + a kx_j^2 + a ky_k^2),

where phi_jk = X_j(x) Y_k(y) are the L2-orthonormal eigenfunctions and
p_j = [input factor of X_j] * [output factor of X_j] (likewise q_k for Y_k).
The input factor is the point value at the edge for the direction normal to the
input edge and the integral over the segment for the tangential direction; the
output factor is the point value resp. the segment *average*.  No 1-D transfer
function is evaluated in closed form (the closed-form rod formula 1/(sqrt(s)
sinh(sqrt(s))) is only used as a self-test).

1-D eigenpairs
--------------
On (0, L) write X(x) = cos(kappa x - alpha) / N with tan(alpha) = beta_low/kappa
(alpha = 0 neumann, pi/2 dirichlet) and the same phase gamma at x = L.  Both end
conditions hold iff  Phi(kappa) = kappa L - alpha(kappa) - gamma(kappa) = m pi.
Phi' = L + sum beta/(kappa^2+beta^2) > 0, and alpha + gamma lies in [0, pi], so
Phi(m pi/L) <= m pi <= Phi((m+1) pi/L): exactly one root kappa_m in each
[m pi/L, (m+1) pi/L], m = 0, 1, ...  It lies at the left end for
neumann/neumann (kappa_m = m pi/L, kappa_0 = 0), at the right end for
dirichlet/dirichlet, at (m + 1/2) pi/L for neumann/dirichlet; whenever a robin
end is involved it is strictly inside and is found with scipy.optimize.brentq on
that bracket (sign change asserted).  No negative eigenvalues of -d^2/dx^2 occur
because beta >= 0.  Normalisation:
    N^2 = int_0^L cos^2(kappa x - alpha) dx = L/2 + (sin 2alpha + sin 2gamma)/(4 kappa)
        = L/2 + (1/2) sum_robin-ends beta/(kappa^2 + beta^2)      (N^2 = L for kappa = 0),
point values X(0) = cos(alpha)/N, X(L) = (-1)^m cos(gamma)/N, and
int_c^d X = [sin(kappa d - alpha) - sin(kappa c - alpha)]/(kappa N).

Summation and accuracy argument
-------------------------------
* Outer/inner split.  Let delta_x (delta_y) be the distance between the x- (y-)
  projections of the input and output sets.  For fixed outer index k the inner
  sum F_k = sum_j p_j / (s - r + a ky_k^2 + a kx_j^2) is the 1-D Green's function
  of (nu - d^2/dx^2), nu ~ ky_k^2, between the x-projections, hence
  |F_k| ~ exp(-ky_k delta_x).  The outer direction is chosen as the one whose
  *other* direction has the larger separation, and the outer sum is cut where
  exp(-kappa delta) < exp(-34) (exp(-51) for the check run).  This covers every
  configuration with max(delta_x, delta_y) > 0 (opposite edges, perpendicular
  edges with a segment away from the corner, disjoint segments on one edge).
* Inner sum (normal-type direction, slow: terms ~ 1/j^2, ~ (-1)^j/j^2 or
  oscillating).  Every inner term is sum_theta e^{i j theta} g_theta(j) with
  g_theta smooth with an asymptotic expansion in powers of 1/j (kappa_j, the
  phases alpha, gamma, 1/N^2 are analytic in 1/j), and theta = pi*(f1 +- f2)
  where f are the locations (edge = 0 or 1, segment ends) as fractions of L.
  For rational fractions with common denominator D all e^{i j theta} have period
  Q = 2D.  Sums over blocks of Q consecutive terms are therefore smooth in the
  block number, so by Euler-Maclaurin the partial sums after M blocks satisfy
  S_M = S + c1/M + c2/M^2 + ...; Richardson extrapolation on
  M = M0, 2 M0, ..., 16 M0 removes c1..c4.  M0 Q >= 16 * (largest outer
  kappa) * L_inner / pi keeps every row in its asymptotic regime.
* If both separations vanish (overlapping segments on one edge, perpendicular
  segments both touching the common corner) the outer sum is algebraic as well
  and gets the same block-Richardson treatment.  This path is slow (~10-30 s per
  evaluation) and somewhat less accurate (observed 1e-11 .. 1e-13); none of the
  configurations below uses it.
* Error estimate: the whole computation is repeated with doubled inner cut-offs
  and 1.5x the outer exponent; est_error = max(|G_fine - G_coarse|, Richardson
  estimate of the fine run, 2e-14 max(1, |G|) rounding floor).  The fine value
  is reported.  For the configurations below est_error <= 2.2e-14.  Checks made
  while writing this file: config 1 agrees with the rod's closed form to 5e-15
  (self-test below); all configurations agree with a plain summation of 2^22
  inner terms (no extrapolation) to <= 1.1e-14, and with an independent Q1
  finite-element solution (h -> h/8, Richardson in h) to the FEM's own accuracy
  (1e-11 .. 5e-10).  Runtime of the script: ~2 s.

Run ``python3 tests/python/heat_plate_reference.py`` to print a JSON object;
``transfer_function(params, s)`` and ``pib1(params)`` are importable.
"""

import functools
import json
import math
import time
from fractions import Fraction

import numpy as np
from scipy.optimize import brentq
from scipy.signal import place_poles

EDGES = ("left", "right", "bottom", "top")
BCS = ("neumann", "dirichlet", "robin")

DEFAULT_PARAMETERS = {
    "length_x": 1.0, "length_y": 1.0, "diffusivity": 1.0, "reaction": 0.0,
    "left": "neumann", "right": "neumann", "bottom": "neumann", "top": "neumann",
    "left_robin": 0.0, "right_robin": 0.0, "bottom_robin": 0.0, "top_robin": 0.0,
    "input_edge": "right", "input_from": 0.0, "input_to": 1.0,
    "output_edge": "left", "output_from": 0.0, "output_to": 1.0,
}

N_LEVELS = 5          # Richardson levels: cut-offs M0 * 2^i, i = 0..4
OUTER_EXPONENT = 34.0  # outer cut-off: exp(-kappa * delta) < exp(-34)


# ----------------------------------------------------------------------------
# parameters
# ----------------------------------------------------------------------------
def _normalise(params):
    p = dict(DEFAULT_PARAMETERS)
    p.update(params)
    for key in ("length_x", "length_y", "diffusivity"):
        p[key] = float(p[key])
        if not p[key] > 0:
            raise ValueError(f"{key} must be > 0")
    p["reaction"] = float(p["reaction"])
    for e in EDGES:
        if p[e] not in BCS:
            raise ValueError(f"{e}: unknown boundary condition {p[e]!r}")
        p[e + "_robin"] = float(p[e + "_robin"])
        if p[e] == "robin" and not p[e + "_robin"] > 0:
            raise ValueError(f"{e}_robin must be > 0")
        if p[e] != "robin":
            p[e + "_robin"] = 0.0
    for io in ("input", "output"):
        if p[io + "_edge"] not in EDGES:
            raise ValueError(f"{io}_edge must be one of {EDGES}")
        if p[p[io + "_edge"]] == "dirichlet":
            raise ValueError(f"{io} edge must not be dirichlet")
        p[io + "_from"] = float(p[io + "_from"])
        p[io + "_to"] = float(p[io + "_to"])
        if not 0.0 <= p[io + "_from"] < p[io + "_to"] <= 1.0:
            raise ValueError(f"need 0 <= {io}_from < {io}_to <= 1")
    return p


# ----------------------------------------------------------------------------
# 1-D eigenpairs
# ----------------------------------------------------------------------------
def _phase(bc, beta, kappa):
    """alpha(kappa) in [0, pi/2]: tan(alpha) = beta/kappa (vectorised)."""
    kappa = np.asarray(kappa, dtype=float)
    if bc == "neumann":
        return np.zeros_like(kappa)
    if bc == "dirichlet":
        return np.full_like(kappa, np.pi / 2)
    return np.arctan2(beta, kappa)


def _phase_scalar(bc, beta, kappa):
    if bc == "neumann":
        return 0.0
    if bc == "dirichlet":
        return math.pi / 2
    return math.atan2(beta, kappa)


def _robin_weight(bc, beta, kappa):
    """-d alpha/d kappa = beta/(kappa^2+beta^2) for robin ends, 0 otherwise."""
    if bc == "robin":
        return beta / (kappa ** 2 + beta ** 2)
    return np.zeros_like(kappa)


@functools.lru_cache(maxsize=None)
def _eigenvalues_1d(L, bc0, b0, bc1, b1, n):
    """kappa_m, m = 0..n-1, with kappa_m L - alpha - gamma = m pi."""
    m = np.arange(n, dtype=float)
    if bc0 == "neumann" and bc1 == "neumann":
        return m * np.pi / L
    if bc0 == "dirichlet" and bc1 == "dirichlet":
        return (m + 1) * np.pi / L
    if "robin" not in (bc0, bc1):  # neumann + dirichlet
        return (m + 0.5) * np.pi / L
    kap = np.empty(n)
    for i in range(n):
        def f(k, i=i):
            return k * L - _phase_scalar(bc0, b0, k) - _phase_scalar(bc1, b1, k) - i * math.pi
        lo, hi = i * math.pi / L, (i + 1) * math.pi / L
        flo, fhi = f(lo), f(hi)
        assert flo < 0 < fhi, (i, flo, fhi)  # one root strictly inside
        kap[i] = brentq(f, lo, hi, xtol=1e-15, rtol=8.9e-16)
    # one vectorised Newton polish and a residual check
    res = kap * L - _phase(bc0, b0, kap) - _phase(bc1, b1, kap) - m * np.pi
    kap -= res / (L + _robin_weight(bc0, b0, kap) + _robin_weight(bc1, b1, kap))
    res = kap * L - _phase(bc0, b0, kap) - _phase(bc1, b1, kap) - m * np.pi
    assert np.all(np.abs(res) <= 1e-12 * np.maximum(1.0, m)), np.abs(res).max()
    return kap


@functools.lru_cache(maxsize=None)
def _modes_1d(L, bc0, b0, bc1, b1, n):
    kap = _eigenvalues_1d(L, bc0, b0, bc1, b1, n)
    al = _phase(bc0, b0, kap)
    ga = _phase(bc1, b1, kap)
    norm2 = L / 2 + 0.5 * (_robin_weight(bc0, b0, kap) + _robin_weight(bc1, b1, kap))
    if bc0 == "neumann" and bc1 == "neumann":
        norm2[0] = L  # constant mode
    return kap, al, ga, np.sqrt(norm2)


def _factor(modes, loc, L, average):
    """Point value (loc = ('point', 0|1)) or segment integral/average of X_m."""
    kap, al, ga, N = modes
    if loc[0] == "point":
        if loc[1] == 0:
            return np.cos(al) / N
        sign = np.where(np.arange(kap.size) % 2 == 0, 1.0, -1.0)
        return sign * np.cos(ga) / N  # cos(kappa L - alpha) = (-1)^m cos(gamma)
    c, d = loc[1] * L, loc[2] * L
    with np.errstate(divide="ignore", invalid="ignore"):
        val = (np.sin(kap * d - al) - np.sin(kap * c - al)) / (kap * N)
    val = np.where(kap == 0, (d - c) / N, val)
    return val / (d - c) if average else val


# ----------------------------------------------------------------------------
# summation helpers
# ----------------------------------------------------------------------------
def _richardson(S):
    """Richardson on the last axis, partial sums at cut-offs M0 * 2^i.

    Returns (extrapolated value, error estimate)."""
    S = np.asarray(S)
    table = [S]
    R = S
    for n in range(1, S.shape[-1]):
        R = R[..., 1:] + (R[..., 1:] - R[..., :-1]) / (2.0 ** n - 1.0)
        table.append(R)
    best = table[-1][..., 0]
    return best, np.abs(best - table[-2][..., -1])


def _denominator(f):
    fr = Fraction(f).limit_denominator(1000)
    return fr.denominator if abs(float(fr) - f) < 1e-13 else None


def _period(fractions):
    """Common period Q of e^{i j pi (f1 +- f2)} (Q = 2 * lcm of denominators)."""
    D = 1
    for f in fractions:
        d = _denominator(f)
        if d is None:
            return 1, False
        D = D * d // math.gcd(D, d)
    return 2 * D, True


def _direction(p, axis):
    """Geometry of one direction for the input and the output."""
    L = p["length_x"] if axis == "x" else p["length_y"]
    low, high = ("left", "right") if axis == "x" else ("bottom", "top")
    locs = {}
    for io in ("input", "output"):
        e = p[io + "_edge"]
        if e == low:
            locs[io] = ("point", 0)
        elif e == high:
            locs[io] = ("point", 1)
        else:
            locs[io] = ("seg", p[io + "_from"], p[io + "_to"])
    intervals = {io: (loc[1], loc[1]) if loc[0] == "point" else (loc[1], loc[2])
                 for io, loc in locs.items()}
    (a1, b1), (a2, b2) = intervals["input"], intervals["output"]
    sep = max(0.0, a2 - b1, a1 - b2) * L
    fracs = [f for loc in locs.values() for f in loc[1:]]
    Q, rational = _period(fracs)
    bc = (p[low], p[low + "_robin"], p[high], p[high + "_robin"])
    return {"L": L, "locs": locs, "sep": sep, "Q": Q, "rational": rational, "bc": bc}


def _products(d, n):
    modes = _modes_1d(d["L"], *d["bc"], n)
    fin = _factor(modes, d["locs"]["input"], d["L"], average=False)
    fout = _factor(modes, d["locs"]["output"], d["L"], average=True)
    return modes[0], fin * fout


def _series(p, s, level, drop_zero_mode=False):
    """One evaluation of the accelerated double series; returns (G, richardson err)."""
    a, r = p["diffusivity"], p["reaction"]
    dx, dy = _direction(p, "x"), _direction(p, "y")
    if dx["sep"] >= dy["sep"]:
        outer, inner = dy, dx
    else:
        outer, inner = dx, dy
    delta = inner["sep"]  # separation governing the decay of the outer sum
    LO, LI = outer["L"], inner["L"]
    if delta > 0:
        T = OUTER_EXPONENT * (1.0 + 0.5 * level)
        K_out = int(math.ceil(T * LO / (math.pi * delta))) + 4
        K_levels = None
    else:  # algebraic outer convergence: block Richardson in the outer sum too
        QO = outer["Q"]
        M0o = int(math.ceil(32 * 2 ** level / QO))
        K_levels = QO * M0o * 2 ** np.arange(N_LEVELS)
        K_out = int(K_levels[-1])
    QI = inner["Q"]
    N0 = max(1024.0, 16.0 * K_out * LI / LO) * 2 ** level
    M0 = int(math.ceil(N0 / QI))
    N_levels = QI * M0 * 2 ** np.arange(N_LEVELS)
    N_max = int(N_levels[-1])

    kO, qO = _products(outer, K_out)
    kI, pI = _products(inner, N_max)
    z = complex(s) - r
    aI2 = a * kI ** 2
    rows = []
    chunk = max(1, int(4e6 // N_max))
    for k0 in range(0, K_out, chunk):
        kk = kO[k0:k0 + chunk]
        den = (z + a * kk[:, None] ** 2) + aI2[None, :]
        drop = drop_zero_mode and k0 == 0 and kO[0] == 0 and kI[0] == 0
        if drop:
            den[0, 0] = 1.0
        if np.any(den == 0):
            raise ZeroDivisionError("s is an eigenvalue of the plate")
        terms = pI[None, :] / den
        if drop:
            terms[0, 0] = 0.0
        rows.append(np.cumsum(terms, axis=1)[:, N_levels - 1])
    S = np.concatenate(rows, axis=0)  # (K_out, N_LEVELS) inner partial sums
    if K_levels is None:
        G, err = _richardson(a * (qO[:, None] * S).sum(axis=0))
        return complex(G), float(err)
    F, errF = _richardson(S)
    outer_partial = np.cumsum(a * qO * F)[K_levels - 1]
    G, err = _richardson(outer_partial)
    return complex(G), float(err + a * np.sum(np.abs(qO) * errF))


def transfer_function(params, s, drop_zero_mode=False):
    """G(s) of the heat_plate plugin; returns (G, estimated absolute error).

    With drop_zero_mode=True the constant neumann mode (j, k) = (0, 0) is left
    out of the series (stable part used for Pi B1; valid also at s = 0)."""
    p = _normalise(params)
    g0, _ = _series(p, s, 0, drop_zero_mode)
    g1, e1 = _series(p, s, 1, drop_zero_mode)
    # floor: rounding level of the summed/extrapolated partial sums
    return g1, max(abs(g1 - g0), e1, 2e-14 * max(1.0, abs(g1)))


# ----------------------------------------------------------------------------
# Pi B1 of the oscillator driven through the plate
# ----------------------------------------------------------------------------
OSC_E = np.array([[0.0, 1.0], [-1.0, 0.0]])
OSC_F = np.array([[0.0], [1.0]])


def _pib1_parts(params, E=OSC_E, F=OSC_F):
    p = _normalise(params)
    if any(p[e] != "neumann" for e in EDGES) or p["reaction"] != 0.0:
        raise ValueError("pib1 needs all-neumann edges and reaction = 0 "
                         "(single unstable eigenvalue 0, constant mode)")
    E, F = np.asarray(E, float), np.asarray(F, float).reshape(-1, 1)
    n = E.shape[0]
    a, Lx, Ly = p["diffusivity"], p["length_x"], p["length_y"]
    e_in = p["input_edge"]
    L_in = Ly if e_in in ("left", "right") else Lx
    seg_in = (p["input_to"] - p["input_from"]) * L_in
    C_phi = 1.0                      # phi = 1
    B_psi = a * seg_in / (Lx * Ly)   # psi = 1/(Lx Ly)
    E1 = np.zeros((n + 1, n + 1))
    E1[:n, :n] = E
    E1[:n, n:] = F * C_phi
    F1 = np.vstack([F, [[0.0]]])
    J1 = np.zeros((n + 1, 1))
    J1[n, 0] = B_psi
    mu, V = np.linalg.eig(E1)
    W = np.linalg.inv(V)
    pib = np.zeros((n + 1, 1), dtype=complex)
    err = 0.0
    for i, m in enumerate(mu):
        P = np.outer(V[:, i], W[i, :])
        if abs(m) < 1e-12:
            gs, e = transfer_function(p, 0.0, drop_zero_mode=True)
        else:
            g, e = transfer_function(p, m)
            gs = g - C_phi * B_psi / m
        v = P @ F1
        pib += v * gs
        err += float(np.abs(v).max()) * e
    return E1, F1, J1, pib, err


def pib1(params, E=OSC_E, F=OSC_F):
    """Pi B1 = sum_mu P_mu F1 G_s(mu) (real array, shape (n+1,))."""
    _, _, _, pib, _ = _pib1_parts(params, E, F)
    assert np.abs(pib.imag).max() < 1e-9
    return pib.real.ravel()


def stabilizing_gain(params, poles=(-0.5, -1.0, -1.5)):
    """K with eig(E1 + (Pi B1 + J1) K) = poles (K = -place_poles(...).gain_matrix)."""
    E1, _, J1, pib, _ = _pib1_parts(params)
    Bc = pib.real + J1
    return -place_poles(E1, Bc, np.asarray(poles)).gain_matrix


# ----------------------------------------------------------------------------
# configurations and main
# ----------------------------------------------------------------------------
def _cfg(**kw):
    p = dict(DEFAULT_PARAMETERS)
    p.update(kw)
    return p


CONFIGS = [
    ("rod_check", _cfg(input_edge="right", output_edge="left")),
    ("example_5_1_plate", _cfg(length_y=0.5, input_edge="right", input_from=0.25,
                               input_to=0.75, output_edge="left")),
    ("rorpack_like", _cfg(input_edge="left", input_from=0.0, input_to=0.5,
                          output_edge="bottom", output_from=0.5, output_to=1.0)),
    ("mixed_edges", _cfg(length_x=1.5, length_y=1.0, diffusivity=0.7, reaction=0.2,
                         left="robin", left_robin=2.0, right="neumann",
                         bottom="dirichlet", top="robin", top_robin=0.5,
                         input_edge="right", input_from=0.2, input_to=0.9,
                         output_edge="top", output_from=0.1, output_to=0.6)),
    ("same_edge", _cfg(reaction=-0.3, input_edge="bottom", input_from=0.0, input_to=0.4,
                       output_edge="bottom", output_from=0.6, output_to=1.0)),
]

S_VALUES = [1j, -1j, 0.5 + 2j, -3 + 0.5j, 2.0]

ROD_PIB1 = np.array([0.0192366, -0.1646375, 0.0])


def rod_transfer_function(s):
    q = np.sqrt(complex(s))
    return 1.0 / (q * np.sinh(q))


def _self_tests():
    out = {}
    # brentq roots against the vectorised residual on a robin/robin pair
    kap = _eigenvalues_1d(1.3, "robin", 0.7, "robin", 3.0, 200)
    assert np.all(np.diff(kap) > 0) and kap[0] > 0
    # orthonormality of a mixed robin/dirichlet basis (numerical quadrature)
    L = 1.5
    modes = _modes_1d(L, "robin", 2.0, "dirichlet", 0.0, 6)
    x = np.linspace(0, L, 20001)
    X = np.cos(modes[0][:, None] * x[None, :] - modes[1][:, None]) / modes[3][:, None]
    w = np.full(x.size, x[1] - x[0])
    w[0] = w[-1] = w[0] / 2
    gram = (X * w) @ X.T
    out["orthonormality_max_dev"] = float(np.abs(gram - np.eye(6)).max())
    assert out["orthonormality_max_dev"] < 1e-6
    # rod check
    worst = 0.0
    for s in S_VALUES:
        g, e = transfer_function(CONFIGS[0][1], s)
        worst = max(worst, abs(g - rod_transfer_function(s)))
    out["rod_G_max_abs_dev"] = worst
    assert worst < 1e-10, worst
    pr = pib1(CONFIGS[0][1])
    out["rod_pib1"] = pr.tolist()
    out["rod_pib1_max_abs_dev_from_7_digit_values"] = float(np.abs(pr - ROD_PIB1).max())
    assert out["rod_pib1_max_abs_dev_from_7_digit_values"] < 1e-7
    return out


def main():
    t0 = time.time()
    result = {"configs": []}
    for name, params in CONFIGS:
        rows = []
        for s in S_VALUES:
            g, e = transfer_function(params, s)
            s = complex(s)
            rows.append([s.real, s.imag, g.real, g.imag, e])
        result["configs"].append({"name": name, "parameters": params, "G": rows})
    E1, F1, J1, pib, err = _pib1_parts(CONFIGS[1][1])
    result["pib1"] = {
        "config": CONFIGS[1][0],
        "E1": E1.tolist(), "F1": F1.ravel().tolist(), "J1": J1.ravel().tolist(),
        "PiB1": pib.real.ravel().tolist(),
        "PiB1_max_imag": float(np.abs(pib.imag).max()),
        "est_error": err,
        "poles": [-0.5, -1.0, -1.5],
    }
    K = stabilizing_gain(CONFIGS[1][1])
    result["K"] = K.ravel().tolist()
    Bc = pib.real + J1
    result["closed_loop_eigenvalues"] = sorted(np.linalg.eigvals(E1 + Bc @ K).real.tolist())
    result["self_tests"] = _self_tests()
    result["runtime_seconds"] = round(time.time() - t0, 2)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
