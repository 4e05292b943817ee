"""The beam plugin against an independent computation (tests/plugins/beam_reference.py).

G(s): the 4 x 4 boundary system of p W'''' + (s^2 + d s) W = 0 (p = EI (1 + beta s)) in the
cosh/sinh/cos/sin basis, solved by mpmath in 30 + 2 growth / ln 10 digits (growth = the largest
of |Re kL|, |Im kL|: about 100 at s = 1e6j, where cosh kL ~ 1e43), where the plugin uses an
exponential basis in double precision.  It is checked by DOP853 shooting (the span of the
two root solutions re-orthonormalised by QR every 1/|k|, rtol 1e-13): the two agree to 7.2e-14
relative to max(1, |G|) over CONFIGS x S_VALUES (6.3e-13 relative to |G| itself), and the mpmath
solve agrees with itself at 20 more digits to 2e-31.  For clamped/force at the tip it also
matches the closed form (sin x cosh x - sinh x cos x) / (p k^3 (1 + cos x cosh x)) to 1e-31,
the modal series sum_j (4/L) / (s^2 + d s + p kappa_j^4) to 3.4e-16, and G(0) = L^3 / (3 EI).

Eigenvalues: kappa_j L by mpmath.findroot of 1 + cos x cosh x = 0 (clamped) or tan x = tanh x
(pinned; plus the rigid rotation kappa = 0: s = 0, -d), then the roots of
s^2 + (d + beta EI kappa^4) s + EI kappa^4 = 0; the list is every eigenvalue right of
Re s = -1/(2 beta).  Checked against the zeros in s of the boundary determinant (1e-53).
Residues at the unstable eigenvalues (Re >= 0; a pair by its member with Im > 0): the trapezoid
rule on a circle around the pole in mpmath (error ~ 0.3^64), checked against the limit
h (G(lambda + h) - G(lambda - h)) / 2, h = 1e-20, and against the modal formula
b c / (2 lambda + d + beta EI kappa^4) with mode shapes normalised by quadrature (both to 3.4e-34
relative, the contour's aliasing error; 6.2e-34 absolute where the residue vanishes).

Configurations: every combination of root (clamped, pinned), input (force, moment) and output
(displacement, velocity), sensors at the tip and inside, the flutter cantilever (d = -0.5,
beta = 0.02: one unstable pair; force/velocity at the tip and moment/displacement inside), and
pinned beams whose rigid rotation gives the eigenvalue 0 (and -d > 0 when d < 0); s from
-0.05 + 0.5j to 1e6j, at least 0.5 from every eigenvalue.

Tolerances, all far above the reference's own error:
  G(s)          |G - G_ref| <= 1e-9 max(1, |G_ref|) (the plugin works in double precision; the
                reference's error estimate is asserted below 1e-11);
  eigenvalues   |lambda - lambda_ref| <= 1e-10 max(1, |lambda_ref|), at most EIGENVALUE_COUNT of
                them: exactly min(count, number right of -1/(2 beta)), by decreasing real part, the
                rightmost ones (room for the plugin's double-precision Newton iteration on the
                frequency equation and the rounding of the quadratic's roots);
  residues      |res - res_ref| <= 1e-8 |res_ref| + 1e-12 (the absolute floor for the velocity
                output at the rigid rotation's s = 0, whose residue vanishes: lambda Y(x0) = 0;
                the reference's contour returns ~1e-34 there); a residue is a product of
                double-precision mode values at a double-precision eigenvalue, so 1e-8 leaves
                ample room and still catches a wrong sign, normalisation or sensor position.
Runtime: the reference over all configurations takes ~6 s (cached with functools.lru_cache).
"""
import functools
import os
import sys

import numpy as np
import pytest

import pdeode

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "plugins"))
import beam_reference as reference  # noqa: E402

PARAMETERS = {name: dict(reference.DEFAULTS, **params) for name, params in reference.CONFIGS}
IDS = [name for name, _ in reference.CONFIGS]
EIGENVALUE_COUNT = 8


@functools.lru_cache(maxsize=None)
def expected(name, s):
    """The reference's (G(s), error estimate) for a configuration, computed once."""
    return reference.transfer_function(PARAMETERS[name], s)


def beam(name):
    return pdeode.model("beam", **PARAMETERS[name])


def close(got, want, relative_tolerance):
    return abs(complex(got) - complex(want)) <= relative_tolerance * max(1.0, abs(complex(want)))


@pytest.mark.parametrize("name", IDS)
def test_transfer_function_matches_the_extended_precision_boundary_solve(name):
    model = beam(name)
    for s in reference.S_VALUES:
        want, _ = expected(name, s)
        got = np.asarray(model.transfer_function(s), dtype=complex)
        assert got.shape == want.shape, (name, s, got.shape)
        bound = 1e-9 * np.maximum(1.0, np.abs(want))
        assert np.all(np.abs(got - want) <= bound), (name, s, got, want)


@pytest.mark.parametrize("name", IDS)
def test_known_eigenvalues_match_the_frequency_equation(name):
    want = reference.eigenvalues(PARAMETERS[name])
    got = np.asarray(beam(name).eigenvalues(EIGENVALUE_COUNT), dtype=complex).ravel()
    n = min(EIGENVALUE_COUNT, len(want))
    assert len(got) == n, (name, got, want)
    assert np.all(np.diff(got.real) <= 1e-10 * np.maximum(1.0, np.abs(got[1:]))), (name, got)
    matched = set()
    for z in got:
        distance = np.abs(want - z)
        distance[list(matched)] = np.inf
        j = int(np.argmin(distance))
        assert close(z, want[j], 1e-10), (name, z, want)
        matched.add(j)
    # the rightmost ones: every reference eigenvalue clearly right of the n-th was returned
    cut = want[n - 1].real
    for j, w in enumerate(want):
        if w.real > cut + 1e-10 * max(1.0, abs(w)):
            assert j in matched, (name, w, got)


@pytest.mark.parametrize("name", IDS)
def test_unstable_modes_and_their_residues(name):
    want = reference.unstable_modes(PARAMETERS[name])
    got = beam(name).unstable_modes()
    assert len(got) == len(want), (name, got, want)
    for mode in want:
        lam = mode["eigenvalue"]
        matches = [g for g in got if close(g["eigenvalue"], lam, 1e-10)]
        assert len(matches) == 1, (name, lam, got)
        g = matches[0]
        assert bool(g["pair"]) == mode["pair"], (name, lam, g)
        if mode["pair"]:
            assert complex(g["eigenvalue"]).imag > 0, (name, g)
        output_coupling = np.asarray(g["output_coupling"], dtype=complex).ravel()
        input_coupling = np.asarray(g["input_coupling"], dtype=complex).ravel()
        assert output_coupling.shape == input_coupling.shape == (1,), (name, g)
        residue = complex(output_coupling[0] * input_coupling[0])
        assert abs(residue - mode["residue"]) <= 1e-8 * abs(mode["residue"]) + 1e-12, (
            name, lam, residue, mode["residue"])


@pytest.mark.parametrize("name", IDS)
def test_the_reference_is_accurate_far_below_the_tolerance(name):
    for s in reference.S_VALUES:
        _, error = expected(name, s)
        assert error < 1e-11, (name, s, error)
    assert reference.eigenvalue_deviation(PARAMETERS[name]) < 1e-20
    assert reference.residue_deviation(PARAMETERS[name]) < 1e-20
