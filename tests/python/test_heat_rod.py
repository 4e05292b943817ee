"""The heat_rod plugin against an independent computation (tests/plugins/heat_rod_reference.py):
G(s) from the Sturm-Liouville Green's function g(x, xi) = phi_L(min) phi_R(max) / K, the two
homogeneous solutions and the running integrals of the Green's representation integrated by
DOP853 from each end (rtol 3e-14; estimated error <= 4e-13 relative to max(1, |G_ij|)).  The
reference was checked against eigenfunction series and cosh/sinh closed forms for constant
coefficients (2.6e-15) and against extended-precision finite volumes with Richardson
extrapolation for every configuration, variable a(x) included (1.8e-13).

Configurations: RORPack's heat_1d_3 (a = 1 + cos(5 pi x / 2) / 2, left flux input, two
distributed inputs and outputs), the constant rod, a neumann/neumann rod with a = 1 + x,
r = -0.5, an output overlapping the input and a right flux input, and a dirichlet/dirichlet rod of
length 2 with one output overlapping both inputs; s from 1j to 1000j away from the spectrum.

Tolerance: |G_ij - G_ref_ij| <= 1e-9 max(1, |G_ij_ref|) elementwise, far above the reference's
own error.
"""
import functools
import os
import sys

import numpy as np
import pytest

import pdeode

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "plugins"))
import heat_rod_reference as reference  # noqa: E402

PARAMETERS = dict(reference.CONFIGS)
IDS = [name for name, _ in reference.CONFIGS]


@functools.lru_cache(maxsize=None)
def expected(name, s):
    """The reference's (G(s), error estimate) for a configuration, computed once."""
    return reference.transfer_function(PARAMETERS[name], s)


@pytest.mark.parametrize("name", IDS)
def test_transfer_function_matches_the_greens_function_reference(name):
    rod = pdeode.model("heat_rod", **PARAMETERS[name])
    for s in reference.S_VALUES:
        want, _ = expected(name, s)
        got = np.asarray(rod.transfer_function(s), dtype=complex)
        assert got.shape == want.shape, (name, s, got.shape)
        bound = 1e-9 * np.maximum(1.0, np.abs(want))
        assert np.all(np.abs(got - want) <= bound), (name, s, got, want)


@pytest.mark.parametrize("name", IDS)
def test_the_reference_is_accurate_far_below_the_tolerance(name):
    for s in reference.S_VALUES:
        _, error = expected(name, s)
        assert error < 1e-11, (name, s, error)
