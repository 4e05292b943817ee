"""pdeode.plugins and pdeode.model: the PDE's exact and discrete views from Python.

The diffusion rod z_t = z_xx on (0, 1), z_x(0) = 0, z_x(1) = u, y = z(0) has, in closed form,
G(s) = 1 / (sqrt(s) sinh sqrt(s)) and the eigenvalues -(k pi)^2, k = 0, 1, ...  The exported
sparse matrices are checked against both with scipy alone: G_h(s) = C (sI - A)^-1 B + D converges
to G(s) at the declared order 2, and sigma(A_h) approaches the closed-form eigenvalues.
"""
import os

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import pdeode

ROD = {"input_type": "flux", "free_end_bc": "neumann", "output_type": "value"}


def exact_rod(s):
    root = np.sqrt(complex(s))
    return 1.0 / (root * np.sinh(root))


def discrete_transfer(system, s):
    n = system.A.shape[0]
    resolvent = scipy.sparse.linalg.spsolve((s * scipy.sparse.identity(n, format="csc") - system.A).tocsc(),
                                            system.B.toarray().astype(complex))
    return (system.C @ resolvent.reshape(n, -1) + system.D.toarray())[0, 0]


def test_plugins_lists_the_built_in_ones():
    found = {p.name: p for p in pdeode.plugins()}
    for name in ("diffusion", "transport", "damped_wave", "heat_two_port", "heat_rod", "beam"):
        assert name in found, name
        assert os.path.isfile(found[name].file)
        assert found[name].version
    names = [entry["name"] for entry in found["diffusion"].parameters]
    assert "input_type" in names and "a" in names


def test_exact_view_is_the_closed_form():
    rod = pdeode.model("diffusion", ROD)
    for s in (1.0, 2.0 + 3.0j, -0.5 + 4.0j):
        assert rod.transfer_function(s)[0, 0] == pytest.approx(exact_rod(s), rel=1e-12)
    expected = -(np.pi * np.arange(5)) ** 2
    np.testing.assert_allclose(rod.eigenvalues(5).real, expected, rtol=1e-12, atol=1e-12)
    assert rod.info["input_names"] == ["z_x(1)"] and rod.info["output_names"] == ["z(0)"]
    assert rod.info["stable_part_abscissa"] == pytest.approx(-np.pi ** 2)


def test_discrete_view_converges_at_order_two():
    rod = pdeode.model("diffusion", **ROD)
    s = 1.0 + 2.0j
    errors = []
    for n in (40, 80, 160):
        system = rod.discretize(n)
        assert scipy.sparse.issparse(system.A) and system.A.shape[0] == system.A.shape[1]
        errors.append(abs(discrete_transfer(system, s) - exact_rod(s)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 1.8) & (orders < 2.2)), orders


def test_discrete_spectrum_gram_and_profiles():
    system = pdeode.model("diffusion", **ROD).discretize(100)
    eigenvalues = np.sort(np.linalg.eigvals(system.A.toarray()).real)[::-1][:4]
    # Second-order differences: |lambda_h - lambda| ~ lambda (k pi h)^2 / 12, below 1e-3 relative here.
    np.testing.assert_allclose(eigenvalues, -(np.pi * np.arange(4)) ** 2, rtol=1e-3, atol=1e-10)
    gram = system.gram.toarray()
    np.testing.assert_allclose(gram, gram.T, atol=0)
    assert np.linalg.eigvalsh(gram).min() > 0
    z = system.profiles["z"]
    assert z.shape == (system.nodes.size, system.A.shape[0])
    assert system.nodes[0] == 0.0 and system.nodes[-1] == pytest.approx(1.0)


def test_model_errors_are_input_errors():
    with pytest.raises(pdeode.InputError, match="parameters.a"):
        pdeode.model("diffusion", a=-1)
    with pytest.raises(pdeode.InputError, match="input_type"):
        pdeode.model("diffusion", input_type="sideways")
    with pytest.raises(pdeode.InputError, match="unknown plugin 'no_such_plugin'"):
        pdeode.model("no_such_plugin")
    rod = pdeode.model("diffusion")
    for bad in (1, 0, -5, 2.5, 10**8):
        with pytest.raises(pdeode.InputError, match="resolution"):
            rod.discretize(bad)


def test_unstable_modes_carry_the_residue_of_g():
    # Example 5.1's rod: lambda = 0 with C phi <B, psi> = 1 (the residue of 1/(sqrt(s) sinh sqrt(s)) at 0).
    rod = pdeode.model("diffusion")
    modes = rod.unstable_modes()
    assert len(modes) == 1 and not modes[0]["pair"]
    assert modes[0]["eigenvalue"] == 0
    residue = modes[0]["output_coupling"][0] * modes[0]["input_coupling"][0]
    assert abs(residue - 1.0) < 1e-12
    # A fluttering beam's pair: C phi <B, psi> against a contour integral of G around it.
    beam = pdeode.model("beam", damping=-0.5)
    (pair,) = beam.unstable_modes()
    assert pair["pair"] and pair["eigenvalue"].real > 0
    lam = pair["eigenvalue"]
    circle = lam + 0.05 * np.exp(2j * np.pi * (np.arange(256) + 0.5) / 256)
    contour = np.mean([complex(beam.transfer_function(s)[0, 0]) * (s - lam) for s in circle])
    claimed = complex(pair["output_coupling"][0] * pair["input_coupling"][0])
    assert abs(contour - claimed) < 1e-10 * abs(claimed)
    assert pdeode.model("heat_two_port", reaction=-1).unstable_modes() == []


def test_transfer_function_takes_arrays_and_schema_defaults_are_typed():
    rod = pdeode.model("diffusion", ROD)
    s = np.array([[1.0, 2.0 + 3.0j, -0.5 + 4.0j], [0.5j, 3.0, 1.0 - 1.0j]])
    values = rod.transfer_function(s)
    assert values.shape == (2, 3, 1, 1)
    for index in np.ndindex(s.shape):
        assert values[index][0, 0] == rod.transfer_function(complex(s[index]))[0, 0]
        assert values[index][0, 0] == pytest.approx(exact_rod(s[index]), rel=1e-12)
    with pytest.raises(pdeode.InputError, match="expected a number"):
        rod.transfer_function(["1"])
    # The defaults have their parameter's type: what `pdeode plugins --verbose` prints as text.
    parameters = {p["name"]: p for p in {p.name: p for p in pdeode.plugins()}["diffusion"].parameters}
    assert parameters["length"]["type"] == "real" and isinstance(parameters["length"]["default"], float)
    assert parameters["length"]["default"] == float(parameters["length"]["default_text"])
    assert parameters["a"]["type"] == "expression in x" and parameters["a"]["default"] == "1"
    assert parameters["input_type"]["type"] == "choice" and isinstance(parameters["input_type"]["default"], str)
    for entry in parameters.values():
        expected = {"real": float, "integer": int, "boolean": bool, "choice": str, "expression in x": str}[entry["type"]]
        assert type(entry["default"]) is expected, entry
