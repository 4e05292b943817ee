#!/usr/bin/python3
"""Independent reference values for the beam plugin (mpmath, numpy, scipy).

Problem
-------
Kelvin-Voigt Euler-Bernoulli beam, unit mass per length:
    w_tt + d w_t + EI (w + beta w_t)_xxxx = 0   on (0, L),   EI > 0, 0 < beta <= 1, d of any sign.
Root x = 0: clamped (w = w_x = 0) or pinned (w = 0, (w + beta w_t)_xx = 0).  Free tip x = L
loaded by the input u:
    force:  EI (w + beta w_t)_xx(L) = 0,  EI (w + beta w_t)_xxx(L) = -u   (u > 0: toward w > 0),
    moment: EI (w + beta w_t)_xx(L) = u,  EI (w + beta w_t)_xxx(L) = 0.
Output at x0 = sensor_position L: y = w(x0) (displacement) or w_t(x0) (velocity).
From zero initial state, with p = EI (1 + beta s) and q = k^4 = -(s^2 + d s) / p,
    W'''' = q W,   root conditions,   W''(L) = a2 / p,  W'''(L) = a3 / p,
(a2, a3) = (0, -1) for the force and (1, 0) for the moment, and G(s) = W(x0) or s W(x0).

Method: G(s) (nothing here uses the plugin's exponential basis or its modal formulas)
------------------------------------------------------------------------------------
(a) The reference value.  The 4 x 4 boundary system in the basis cosh kx, sinh kx, cos kx, sin kx
    (k the principal fourth root of q; G is even in k, so any root gives the same G), rows
    W^(n)/k^n so that the entries are O(e^{growth}), solved by mpmath's LU in extended precision:
        dps = 30 + 2 growth / ln 10 + 4 log10(1 / |k L|)^+,   growth = max(|Re k|, |Im k|) L,
    i.e. enough digits for the cancellation of e^{+-growth} terms (|s| = 1e6 has growth ~ 100:
    cosh kL ~ 1e43, beyond any double evaluation that does not rescale) and for the near
    degeneracy of the basis at small |k L|.  The same solve at dps + 20 is its own error estimate.
(b) The check of (a), in double precision and without any closed-form function: shooting on
    W'''' = q W as a first-order system, scaled y_n = W^(n) / c^n (c = max(|k|, 1/L)), with
    scipy's DOP853 (complex y, rtol 1e-13, atol 1e-30).  Two solutions start at x = 0 with the root
    conditions (clamped: W'' = 1 or W''' = 1; pinned: W' = 1 or W''' = 1).  Two of e^{+-kx},
    e^{+-ikx} grow, at rates |Re k| and |Im k| that differ by up to 0.54 |k| (arg k = -pi/8 at
    s = i omega), so plain shooting loses the slower one (at s = 1e6j the 2 x 2 tip system had
    condition ~1e24 and G came out wrong by 100 %).  Hence the span of the two solutions is
    re-orthonormalised by QR at nodes 1/|k| apart (x0 among them); at L the 2 x 2 system of
    W''(L), W'''(L) in the orthonormal basis gives the coefficients, carried back to the node x0
    by the R factors (a_i = R_{i+1}^{-1} a_{i+1}, the stable direction).
The error estimate returned with G is max(|G_a - G_b|, |G_a - G_a(dps + 20)|) / max(1, |G_a|):
(b)'s error bounds it, (a) itself is good to far below that.

Eigenvalues (the homogeneous problem, free tip in both input cases)
------------------------------------------------------------------
kappa_j L by mpmath.findroot (dps 60) of
    clamped-free: 1 + cos x cosh x = 0 as cos x + 1 / cosh x = 0   (start (j - 1/2) pi),
    pinned-free:  tan x = tanh x as sin x - cos x tanh x = 0       (start (j + 1/4) pi),
(the bounded forms: the same roots, and findroot's residual test stays meaningful for large x),
plus for pinned kappa = 0, the rigid rotation W = x, whose quadratic is s^2 + d s = 0: s = 0, -d.
Each kappa gives the roots of s^2 + (d + beta EI kappa^4) s + EI kappa^4 = 0 (computed in mpmath,
the small root as 2c / (-b -+ sqrt(b^2 - 4c)), no cancellation).  eigenvalues() lists those with
Re s > -1/(2 beta), by decreasing real part (then decreasing imaginary part); modes are generated
until d + beta EI kappa^4 > 1/beta (a pair then lies left of -1/(2 beta)) and beta EI kappa^4 > |d|
(a real pair's right root then lies left of -1/(2 beta) as well), after which Re s only decreases.
Self-check: each eigenvalue (kappa > 0) is also found by findroot, in s, of the determinant of the
homogeneous 4 x 4 system (a), started 1e-3 |lambda| away from it.

Residues at the unstable eigenvalues (Re lambda >= 0; of a pair the member with Im > 0)
-------------------------------------------------------------------------------------
(i)  the reference value: (1 / 2 pi i) of the contour integral of G on a circle |s - lambda| = r,
     r = 0.3 x the distance to the nearest other eigenvalue (of every mode, not just those listed)
     and to s = -1/beta, by the trapezoid rule on 64 points, G from (a) at dps 50: the error is
     ~ 0.3^64 ~ 1e-34 relative;
(ii) the check: the symmetric limit (h G(lambda + h) - h G(lambda - h)) / 2 = res + O(h^2) with
     h = 1e-20 max(1, |lambda|), G from (a) at dps 80.
In the self-checks both are compared to the modal formula
    res = b c / (2 lambda + d + beta EI kappa^4)
(b = Y(L) or Y'(L), c = Y(x0) or lambda Y(x0)) with the mode shape Y built here from its root
conditions and normalised by mpmath.quad, int_0^L Y^2 = 1: that confirms the sign conventions the
plugin's modal formula relies on, but the reference values do not use it.

Self-checks (run this file: /usr/bin/python3 tests/plugins/beam_reference.py)
-----------------------------------------------------------------------------
Deviations are |G - G_check| / max(1, |G_check|), the measure of tests/python/test_beam.py.
  1. (a) against (b) for every configuration and s of S_VALUES;
  2. (a) against the closed form G = (sin x cosh x - sinh x cos x) / (p k^3 (1 + cos x cosh x)),
     x = k L, for clamped/force at the tip (x s for the velocity), and against the modal series
     sum_j (4/L) / (s^2 + d s + p kappa_j^4) (clamped-free modes, Y_j(L)^2 = 4/L; 2^20 terms, tail
     below 1e-18), and G(0) = L^3 / (3 EI) (at s = 1e-30);
  3. eigenvalues: frequency equation against the determinant's zeros in s;
  4. residues: contour against the limit and against the modal formula;
  5. no s of S_VALUES within 0.2 of an eigenvalue (the nearest is 0.50 away).
Results (9 configurations x 8 values of s):
  1. (a) vs (b): at most 7.2e-14 (pinned_moment_velocity at s = 10j, 0.8 from the pole
     -0.72 + 9.66j); <= 5.7e-15 in every other configuration; relative to |G| itself <= 6.3e-13
     (at s = 1e6j, where |G| ~ 1e-17 .. 1e-4).  (a) vs (a) at 20 more digits: <= 2.2e-31.
  2. closed form <= 9.9e-32 (both in mpmath), modal series <= 3.4e-16 (a double sum),
     G(1e-30) = L^3 / (3 EI) to 1.8e-32.
  3. eigenvalues: determinant zeros agree to <= 1e-53 relative to max(1, |lambda|).
  4. residues: limit and modal formula agree with the contour to <= 3.4e-34 relative (the
     contour's aliasing, ~0.3^64), 6.2e-34 absolute for the vanishing velocity residues at
     s = 0; at the first stable eigenvalues (4b: moment inputs, interior sensors) <= 2.1e-33.
     So the modal formula b c / (2 lambda + d + beta EI kappa^4), b = Y(L) (force) or +Y'(L)
     (moment), holds with the sign conventions above.
Runtime: ~7 s for all the self-checks; transfer_function ~0.05 s per (configuration, s)
(0.2 s at 1e6j, dps up to 160), eigenvalues 0.01 s, unstable_modes 0.1-0.2 s per configuration.
"""
import functools
import time

import mpmath as mp
import numpy as np
from scipy.integrate import solve_ivp

DEFAULTS = {
    "length": 1.0, "stiffness": 1.0, "kelvin_voigt": 0.01, "damping": 0.1,
    "root": "clamped", "input": "force", "output": "displacement", "sensor_position": 1.0,
}

CONFIGS = [
    ("clamped_force_tip", {}),
    ("clamped_moment_mid", {"input": "moment", "sensor_position": 0.5}),
    ("pinned_force_tip", {"root": "pinned"}),
    ("pinned_moment_velocity", {"root": "pinned", "input": "moment", "output": "velocity",
                                "sensor_position": 0.3, "damping": 0.5, "stiffness": 2.0,
                                "length": 1.5}),
    ("flutter_velocity", {"output": "velocity", "damping": -0.5, "kelvin_voigt": 0.02}),
    ("pinned_rigid_unstable", {"root": "pinned", "damping": -0.2, "sensor_position": 0.7}),
    ("clamped_moment_velocity", {"input": "moment", "output": "velocity", "sensor_position": 0.8,
                                 "length": 1.2, "stiffness": 0.5, "kelvin_voigt": 0.05,
                                 "damping": 0.3}),
    ("pinned_force_velocity", {"root": "pinned", "output": "velocity", "sensor_position": 0.6,
                               "kelvin_voigt": 0.005, "damping": 1.0}),
    ("flutter_moment_mid", {"input": "moment", "sensor_position": 0.6, "damping": -0.5,
                            "kelvin_voigt": 0.02}),
]

S_VALUES = [1j, 0.3 + 2j, 10j, 100j, 1e3j, 1e4j, 1e6j, -0.05 + 0.5j]

RTOL, ATOL = 1e-13, 1e-30
CONTOUR_POINTS = 64


# ---------------------------------------------------------------------------------------------
# parameters
# ---------------------------------------------------------------------------------------------
def problem(params):
    """The parameters as numbers and lower-case choices (DEFAULTS for the missing ones)."""
    p = dict(DEFAULTS, **params)
    beam = {
        "L": float(p["length"]), "EI": float(p["stiffness"]), "beta": float(p["kelvin_voigt"]),
        "d": float(p["damping"]), "root": str(p["root"]).lower(), "input": str(p["input"]).lower(),
        "output": str(p["output"]).lower(), "xi": float(p["sensor_position"]),
    }
    if beam["root"] not in ("clamped", "pinned"):
        raise ValueError(f"root = {beam['root']!r}")
    if beam["input"] not in ("force", "moment"):
        raise ValueError(f"input = {beam['input']!r}")
    if beam["output"] not in ("displacement", "velocity"):
        raise ValueError(f"output = {beam['output']!r}")
    if not (0.0 < beam["xi"] <= 1.0 and 0.0 < beam["beta"] <= 1.0 and beam["EI"] > 0):
        raise ValueError(f"parameters out of range: {beam}")
    beam["x0"] = beam["xi"] * beam["L"]
    return beam


def _key(params):
    return tuple(sorted(dict(DEFAULTS, **params).items()))


def tip_load(beam):
    """(a2, a3): p W''(L) = a2, p W'''(L) = a3."""
    return (0, -1) if beam["input"] == "force" else (1, 0)


# ---------------------------------------------------------------------------------------------
# (a) the 4 x 4 boundary system in the cosh/sinh/cos/sin basis, mpmath
# ---------------------------------------------------------------------------------------------
def _basis(k, x):
    """Rows n = 0..3 of (d/dx)^n / k^n of (cosh kx, sinh kx, cos kx, sin kx)."""
    ch, sh, c, sn = mp.cosh(k * x), mp.sinh(k * x), mp.cos(k * x), mp.sin(k * x)
    return [[ch, sh, c, sn], [sh, ch, -sn, c], [ch, sh, -c, -sn], [sh, ch, sn, -c]]


def _wavenumber(beam, s):
    """(p, q, k) in the working precision; k the principal fourth root of q."""
    s = mp.mpc(s)
    p = beam["EI"] * (1 + beam["beta"] * s)
    q = -(s * s + beam["d"] * s) / p
    return p, q, mp.root(q, 4)


def digits_needed(beam, s):
    """Working digits for (a) at s: 30 + cancellation of e^{+-growth} + small-|kL| degeneracy."""
    with mp.workdps(20):
        _, _, k = _wavenumber(beam, s)
        growth = max(abs(mp.re(k)), abs(mp.im(k))) * beam["L"]
        small = max(0.0, 4 * float(mp.log10(1 / max(abs(k) * beam["L"], mp.mpf(10) ** -60))))
    return int(30 + 2 * float(growth) / np.log(10) + small)


def boundary_matrix(beam, k):
    """The homogeneous 4 x 4 system: root rows, then W''(L)/k^2, W'''(L)/k^3."""
    at0, atL = _basis(k, mp.mpf(0)), _basis(k, mp.mpf(beam["L"]))
    root_rows = (0, 1) if beam["root"] == "clamped" else (0, 2)
    return mp.matrix([at0[root_rows[0]], at0[root_rows[1]], atL[2], atL[3]])


def g_mpmath(beam, s, dps):
    """G(s) by (a) at dps digits, as an mpc."""
    with mp.workdps(dps):
        s = mp.mpc(s)
        p, _, k = _wavenumber(beam, s)
        a2, a3 = tip_load(beam)
        rhs = mp.matrix([0, 0, a2 / (p * k ** 2), a3 / (p * k ** 3)])
        coef = mp.lu_solve(boundary_matrix(beam, k), rhs)
        w = sum(coef[i] * _basis(k, mp.mpf(beam["x0"]))[0][i] for i in range(4))
        return +(s * w if beam["output"] == "velocity" else w)


def g_a(beam, s, extra=0):
    return g_mpmath(beam, s, digits_needed(beam, s) + extra)


# ---------------------------------------------------------------------------------------------
# (b) shooting with DOP853 in double precision
# ---------------------------------------------------------------------------------------------
def shooting_nodes(beam, s, fraction):
    """0, x0, L and a subdivision into pieces of length <= fraction / |k| (at most e^fraction of
    growth of one exponential against another over a piece)."""
    L, x0 = beam["L"], beam["x0"]
    p = beam["EI"] * (1 + beam["beta"] * complex(s))
    k = abs(-(complex(s) ** 2 + beam["d"] * complex(s)) / p) ** 0.25
    h = fraction / max(k, 1.0 / L)
    out = [0.0]
    for lo, hi in ((0.0, x0), (x0, L)):
        if hi > lo:
            n = max(1, int(np.ceil((hi - lo) / h)))
            out.extend(lo + (hi - lo) * np.arange(1, n + 1) / n)
    out[-1] = L
    return np.array(out)


def g_shooting(beam, s, rtol=RTOL, fraction=1.0):
    """G(s) by (b): the two root solutions carried as an orthonormal basis of their span
    (re-orthonormalised by QR at every node, the R factors kept for the way back to x0)."""
    s = complex(s)
    L, x0 = beam["L"], beam["x0"]
    p = beam["EI"] * (1 + beam["beta"] * s)
    q = -(s * s + beam["d"] * s) / p
    c = max(abs(q) ** 0.25, 1.0 / L)
    ratio = q / c ** 4

    def rhs(_x, y):  # two stacked solutions, y_n = W^(n) / c^n
        y = y.reshape(4, 2)
        return (c * np.stack([y[1], y[2], y[3], ratio * y[0]])).ravel()

    basis = np.zeros((4, 2), dtype=complex)  # columns: the two solutions
    if beam["root"] == "clamped":
        basis[2, 0] = basis[3, 1] = 1.0
    else:
        basis[1, 0] = basis[3, 1] = 1.0
    x = shooting_nodes(beam, s, fraction)
    sensor = int(np.argmin(np.abs(x - x0)))
    bases, factors = [basis], []
    for lo, hi in zip(x[:-1], x[1:]):
        sol = solve_ivp(rhs, (lo, hi), bases[-1].ravel(), method="DOP853", rtol=rtol, atol=ATOL)
        if not sol.success:
            raise RuntimeError(sol.message)
        q_factor, r_factor = np.linalg.qr(sol.y[:, -1].reshape(4, 2))
        bases.append(q_factor)
        factors.append(r_factor)
    a2, a3 = tip_load(beam)
    system = np.array([c ** 2 * bases[-1][2], c ** 3 * bases[-1][3]])
    coef = np.linalg.solve(system, np.array([a2 / p, a3 / p], dtype=complex))
    # Q_{i+1} a = Y_{i+1} R^{-1} a: the same solution is Q_i R_{i+1}^{-1} a at node i
    for r_factor in reversed(factors[sensor:]):
        coef = np.linalg.solve(r_factor, coef)
    w = bases[sensor][0] @ coef
    return s * w if beam["output"] == "velocity" else w


# ---------------------------------------------------------------------------------------------
# G(s) with its error estimate (cached)
# ---------------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _transfer(key, s):
    beam = problem(dict(key))
    a = g_a(beam, s)
    a_fine = g_a(beam, s, extra=20)
    b = g_shooting(beam, s)
    scale = max(1.0, abs(complex(a)))
    error = max(abs(complex(a) - b), float(abs(a - a_fine))) / scale
    return (complex(a), float(error), float(abs(complex(a) - b) / scale),
            float(abs(a - a_fine) / scale), float(abs(complex(a) - b) / abs(complex(a))))


def transfer_function(params, s):
    """(G(s) as a 1 x 1 complex array, error estimate relative to max(1, |G|))."""
    g, error, _, _, _ = _transfer(_key(params), complex(s))
    return np.array([[g]]), error


# ---------------------------------------------------------------------------------------------
# eigenvalues
# ---------------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def frequency_root(root, j):
    """kappa_j L (j = 1, 2, ...) to 50 digits: clamped-free or pinned-free beam."""
    with mp.workdps(60):
        if root == "clamped":
            x = mp.findroot(lambda x: mp.cos(x) + 1 / mp.cosh(x), (j - mp.mpf(0.5)) * mp.pi)
        else:
            x = mp.findroot(lambda x: mp.sin(x) - mp.cos(x) * mp.tanh(x),
                            (j + mp.mpf(0.25)) * mp.pi)
        return +x


def modal_roots(beam, kappa):
    """The two roots of s^2 + (d + beta EI kappa^4) s + EI kappa^4 = 0 (mpc, Im >= 0 first)."""
    with mp.workdps(60):
        c = beam["EI"] * kappa ** 4
        b = beam["d"] + beam["beta"] * c
        disc = b * b - 4 * c
        if disc < 0:
            root = mp.mpc(-b / 2, mp.sqrt(-disc) / 2)
            return [root, mp.conj(root)]
        if c == 0:
            return [mp.mpf(0), mp.mpf(-b)]
        big = -(b + mp.sqrt(disc)) / 2 if b >= 0 else -(b - mp.sqrt(disc)) / 2
        return [c / big, big]


def modes(beam, extra=0):
    """[(kappa, [roots])]: the rigid rotation (pinned), then j = 1, 2, ... until every further
    mode's roots are left of -1/(2 beta) (then extra more modes)."""
    out = [(mp.mpf(0), modal_roots(beam, mp.mpf(0)))] if beam["root"] == "pinned" else []
    j, beyond = 1, 0
    while beyond <= extra:
        with mp.workdps(60):  # kappa to the digits of kappa L
            kappa = frequency_root(beam["root"], j) / beam["L"]
            c = beam["EI"] * kappa ** 4
        out.append((kappa, modal_roots(beam, kappa)))
        if beam["d"] + beam["beta"] * c > 1 / beam["beta"] and beam["beta"] * c > abs(beam["d"]):
            beyond += 1
        j += 1
    return out


@functools.lru_cache(maxsize=None)
def _eigenvalues(key):
    """(kappa, lambda) in mpmath for every eigenvalue right of -1/(2 beta), ordered."""
    beam = problem(dict(key))
    limit = -1 / (2 * beam["beta"])
    pairs = [(kappa, r) for kappa, roots in modes(beam) for r in roots if mp.re(r) > limit]
    return tuple(sorted(pairs, key=lambda t: (-float(mp.re(t[1])), -float(mp.im(t[1])))))


def eigenvalues(params):
    """Every eigenvalue right of Re s = -1/(2 beta), by decreasing real part, then decreasing
    imaginary part (numpy array)."""
    return np.array([complex(lam) for _, lam in _eigenvalues(_key(params))], dtype=complex)


# ---------------------------------------------------------------------------------------------
# residues at the unstable eigenvalues
# ---------------------------------------------------------------------------------------------
def _others(beam, lam):
    """Distance from lam to the nearest other eigenvalue (of all modes) and to -1/beta."""
    values = [r for _, roots in modes(beam, extra=3) for r in roots]
    far = [abs(complex(r) - complex(lam)) for r in values]
    far = [f for f in far if f > 1e-12 * max(1.0, abs(complex(lam)))]
    return min(far + [abs(complex(lam) + 1 / beam["beta"])])


def residue_contour(beam, lam, points=CONTOUR_POINTS, dps=50):
    """(1 / 2 pi i) of the contour integral of G around lam (trapezoid rule)."""
    r = 0.3 * _others(beam, lam)
    with mp.workdps(dps):
        lam = mp.mpc(lam)
        total = mp.mpc(0)
        for n in range(points):
            z = r * mp.expjpi(mp.mpf(2 * n) / points)
            s = lam + z
            total += g_mpmath(beam, s, max(dps, digits_needed(beam, s) + 10)) * z
        return total / points


def residue_limit(beam, lam, dps=80):
    """(h G(lam + h) - h G(lam - h)) / 2 with h = 1e-20 max(1, |lam|)."""
    with mp.workdps(dps):
        lam = mp.mpc(lam)
        h = mp.mpf(10) ** -20 * max(1, abs(lam))
        plus = g_mpmath(beam, lam + h, dps + digits_needed(beam, lam))
        minus = g_mpmath(beam, lam - h, dps + digits_needed(beam, lam))
        return h * (plus - minus) / 2


@functools.lru_cache(maxsize=None)
def _unstable(key):
    beam = problem(dict(key))
    out = []
    for kappa, roots in modes(beam):
        for lam in roots:
            if mp.re(lam) >= 0 and mp.im(lam) >= 0:
                pair = mp.im(lam) > 0
                out.append((lam, pair, kappa))
    result = []
    for lam, pair, kappa in sorted(out, key=lambda t: -float(mp.re(t[0]))):
        res = residue_contour(beam, lam)
        result.append({"eigenvalue": complex(lam), "pair": bool(pair), "kappa": kappa,
                       "exact": lam, "residue": complex(res), "residue_mp": res})
    return tuple(result)


def unstable_modes(params):
    """[{eigenvalue, pair, residue}] for Re lambda >= 0 (a pair by its member with Im > 0),
    by decreasing real part; residue = res_lambda G from the contour integral."""
    return [{k: m[k] for k in ("eigenvalue", "pair", "residue")} for m in _unstable(_key(params))]


# ---------------------------------------------------------------------------------------------
# self-checks
# ---------------------------------------------------------------------------------------------
def closed_form(beam, s, dps=None):
    """Clamped/force at the tip: (sin x cosh x - sinh x cos x) / (p k^3 (1 + cos x cosh x))."""
    assert beam["root"] == "clamped" and beam["input"] == "force" and beam["xi"] == 1.0
    with mp.workdps(dps or digits_needed(beam, s)):
        s = mp.mpc(s)
        p, _, k = _wavenumber(beam, s)
        x = k * beam["L"]
        numerator = mp.sin(x) * mp.cosh(x) - mp.sinh(x) * mp.cos(x)
        g = numerator / (p * k ** 3 * (1 + mp.cos(x) * mp.cosh(x)))
        return +(s * g if beam["output"] == "velocity" else g)


def modal_series(beam, s, terms=2 ** 20):
    """Clamped/force at the tip: sum_j (4/L) / (s^2 + d s + p kappa_j^4) (x s for the velocity)."""
    assert beam["root"] == "clamped" and beam["input"] == "force" and beam["xi"] == 1.0
    L = beam["L"]
    exact = [float(frequency_root("clamped", j)) for j in range(1, 21)]
    x = np.concatenate((exact, (np.arange(21, terms + 1) - 0.5) * np.pi))  # error 2 e^{-x} < 1e-26
    kappa4 = (x / L) ** 4
    s = complex(s)
    p = beam["EI"] * (1 + beam["beta"] * s)
    g = np.sum((4.0 / L) / (s * s + beam["d"] * s + p * kappa4))
    return s * g if beam["output"] == "velocity" else g


def mode_shape(beam, kappa):
    """Y(x) satisfying the root and free-tip conditions at kappa, with int_0^L Y^2 = 1 (mpmath)."""
    L = beam["L"]
    if kappa == 0:  # the pinned rigid rotation
        norm = mp.sqrt(3 / mp.mpf(L) ** 3)
        return (lambda x: norm * x), (lambda x: norm)
    m = boundary_matrix(beam, kappa)
    # null vector: drop the last row, fix coefficient 4 = 1 (or 3 when that fails)
    for fixed in (3, 2):
        rest = [i for i in range(4) if i != fixed]
        a = mp.matrix([[m[r, c] for c in rest] for r in range(3)])
        b = mp.matrix([-m[r, fixed] for r in range(3)])
        try:
            sol = mp.lu_solve(a, b)
            break
        except ZeroDivisionError:
            continue
    coef = [mp.mpf(0)] * 4
    coef[fixed] = 1
    for i, c in zip(rest, sol):
        coef[i] = c

    def raw(x, n=0):
        return sum(coef[i] * _basis(kappa, x)[n][i] for i in range(4)) * kappa ** n

    norm = 1 / mp.sqrt(mp.quad(lambda x: raw(x) ** 2, mp.linspace(0, L, 9)))
    return (lambda x: norm * raw(x)), (lambda x: norm * raw(x, 1))


def residue_modal(beam, lam, kappa):
    """b c / (2 lambda + d + beta EI kappa^4), the modal formula (self-check only)."""
    with mp.workdps(40):
        lam = mp.mpc(lam)
        y, dy = mode_shape(beam, kappa)
        b = y(beam["L"]) if beam["input"] == "force" else dy(beam["L"])
        c = y(beam["x0"]) * (lam if beam["output"] == "velocity" else 1)
        return b * c / (2 * lam + beam["d"] + beam["beta"] * beam["EI"] * kappa ** 4)


def eigenvalue_by_determinant(beam, lam):
    """A zero in s of det(boundary_matrix(k(s))), started 1e-3 |lam| away from lam."""
    with mp.workdps(50):
        lam = mp.mpc(lam)
        f = lambda s: mp.det(boundary_matrix(beam, _wavenumber(beam, s)[2]))  # noqa: E731
        start = lam * (1 + mp.mpf(1e-3) * mp.expjpi(mp.mpf(1) / 3))
        return mp.findroot(f, start, tol=mp.mpf(10) ** -60, verify=False)


def eigenvalue_deviation(params):
    """max |lambda_det - lambda| / max(1, |lambda|) over the listed eigenvalues with kappa > 0
    (lambda_det: the determinant's zero in s; the rigid rotation's k = 0 is its branch point)."""
    beam, dev = problem(params), 0.0
    for kappa, lam in _eigenvalues(_key(params)):
        if kappa != 0:
            z = eigenvalue_by_determinant(beam, lam)
            with mp.workdps(50):
                dev = max(dev, float(abs(z - lam) / max(1, abs(lam))))
    return dev


def residue_deviations(beam, lam, kappa, res):
    """(limit, modal formula) against the contour value res: relative, absolute when res ~ 0."""
    lim, modal = residue_limit(beam, lam), residue_modal(beam, lam, kappa)
    with mp.workdps(50):
        scale = abs(res) if abs(res) > 1e-20 else 1
        return float(abs(lim - res) / scale), float(abs(modal - res) / scale)


def residue_deviation(params):
    """max over the unstable modes of |limit - contour| / |contour| (absolute where it vanishes)."""
    beam = problem(params)
    return max([residue_deviations(beam, m["exact"], m["kappa"], m["residue_mp"])[0]
                for m in _unstable(_key(params))], default=0.0)


def relative(g, exact):
    return abs(complex(g) - complex(exact)) / max(1.0, abs(complex(exact)))


def main():
    start_all = time.perf_counter()
    worst = {}

    def note(what, value):
        worst[what] = max(worst.get(what, 0.0), value)

    print("1. G(s): (a) mpmath 4x4 cosh/sinh/cos/sin vs (b) DOP853 shooting; "
          "(a) vs (a) at +20 digits")
    for name, params in CONFIGS:
        beam = problem(params)
        per = []
        start = time.perf_counter()
        for s in S_VALUES:
            g, error = transfer_function(params, s)
            _, _, ab, aa, ab_rel = _transfer(_key(params), complex(s))
            per.append(ab)
            note("(a) vs (b)", ab)
            note("(a) vs (b), relative to |G|", ab_rel)
            note("(a) vs (a)+20 digits", aa)
            print(f"  {name:24s} s = {s!s:12s} G = {g[0, 0]: .15e}  "
                  f"a-b {ab:.1e} (/|G| {ab_rel:.1e})"
                  f"  a-a' {aa:.1e}  dps {digits_needed(beam, s)}")
        elapsed = time.perf_counter() - start
        print(f"  {name:24s} largest (a)-(b) {max(per):.1e}   ({elapsed:.2f} s)")

    print("2. closed form (in mpmath), modal series, G(0) (clamped/force at the tip)")
    for name, params in CONFIGS:
        beam = problem(params)
        if not (beam["root"] == "clamped" and beam["input"] == "force" and beam["xi"] == 1.0):
            continue
        for s in S_VALUES:
            g = g_a(beam, s)
            with mp.workdps(digits_needed(beam, s)):
                cf = float(abs(g - closed_form(beam, s)) / max(1, abs(g)))
            ms = relative(g, modal_series(beam, s))
            note("closed form", cf)
            note("modal series", ms)
            print(f"  {name:24s} s = {s!s:12s} closed form {cf:.1e}  modal series {ms:.1e}")
        if beam["output"] == "displacement":
            with mp.workdps(80):
                g0 = g_mpmath(beam, mp.mpf(10) ** -30, 80)
                static = mp.mpf(beam["L"]) ** 3 / (3 * beam["EI"])
                dev = float(abs(g0 - static) / static)
            note("G(0)", dev)
            print(f"  {name:24s} G(1e-30) = {mp.nstr(g0, 25)} vs L^3/(3 EI): {dev:.1e}")

    print("3. eigenvalues right of -1/(2 beta): frequency equation vs zeros of the determinant")
    for name, params in CONFIGS:
        beam = problem(params)
        values = eigenvalues(params)
        dev = eigenvalue_deviation(params)
        note("eigenvalues", dev)
        print(f"  {name:24s} {len(values)} eigenvalues, determinant deviation {dev:.1e}")
        print("   ", np.array2string(values[:8], precision=12, max_line_width=140))

    print("4. residues at the unstable eigenvalues: contour (reference) vs symmetric limit "
          "vs modal formula")

    for name, params in CONFIGS:
        beam = problem(params)
        for m in _unstable(_key(params)):
            d1, d2 = residue_deviations(beam, m["exact"], m["kappa"], m["residue_mp"])
            note("residue: limit", d1)
            note("residue: modal", d2)
            print(f"  {name:24s} lambda = {m['eigenvalue']:.15g} pair {m['pair']!s:5s} "
                  f"res = {m['residue']:.15g}  limit {d1:.1e}  modal {d2:.1e}")
    print("4b. the same at the first two eigenvalues with Im >= 0 of every configuration")
    for name, params in CONFIGS:
        beam = problem(params)
        for kappa, lam in [e for e in _eigenvalues(_key(params)) if mp.im(e[1]) >= 0][:2]:
            res = residue_contour(beam, lam)
            d1, d2 = residue_deviations(beam, lam, kappa, res)
            note("residue: limit", d1)
            note("residue: modal", d2)
            print(f"  {name:24s} lambda = {complex(lam):.12g} res = {complex(res):.12g}  "
                  f"limit {d1:.1e}  modal {d2:.1e}")

    print("5. distance of S_VALUES from the spectrum")
    for name, params in CONFIGS:
        beam = problem(params)
        values = [complex(r) for _, roots in modes(beam, extra=3) for r in roots]
        gap = min(abs(s - v) for s in S_VALUES for v in values)
        print(f"  {name:24s} nearest {gap:.3f}")
        assert gap > 0.2, name
    print("largest:", {k: f"{v:.1e}" for k, v in worst.items()})
    print(f"total {time.perf_counter() - start_all:.1f} s")


if __name__ == "__main__":
    main()
