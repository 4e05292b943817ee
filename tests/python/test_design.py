"""pdeode.design against numbers computed here independently of pdeode (numpy/scipy, closed forms).

Example 5.1 (actuator, Theorem 3.7): after the rod's eigenvalue 0 is moved into the ODE,
E1 = [[0,1,0],[-1,0,1],[0,0,0]], F1 = [0,1,0]', J1 = [0,0,1]', and the stable part of the rod has
G_s(s) = 1/(sqrt(s) sinh sqrt(s)) - 1/s (G_s(0) = -1/6 by its Laurent series). With E1 = V diag(l) V^-1,
Pi B1 = V diag(G_s(l_i)) V^-1 F1. K then places sigma(E1 + (Pi B1 + J1) K) at {-0.5, -1, -1.5}:
single input, so the gain is unique and scipy's place_poles must give the same one.

Example 5.2 (sensor, Theorem 4.4): C Pi = [cos 1, -sin 1] (the string is a unit delay, G = e^-s);
L places sigma(E + L C Pi) at {-1, -2}.
"""
import numpy as np
import pytest
import scipy.linalg
import scipy.signal

import pdeode


def stable_rod(s):
    if s == 0:
        return -1.0 / 6.0
    root = np.sqrt(complex(s))
    return 1.0 / (root * np.sinh(root)) - 1.0 / s


E1 = np.array([[0.0, 1, 0], [-1, 0, 1], [0, 0, 0]])
F1 = np.array([0.0, 1, 0])
J1 = np.array([0.0, 0, 1])


def independent_pib():
    eigenvalues, vectors = np.linalg.eig(E1)
    pib = vectors @ np.diag([stable_rod(l) for l in eigenvalues]) @ np.linalg.solve(vectors, F1)
    return pib.real


def test_example51_matches_independent_design(scenario):
    d = pdeode.design(scenario("natarajan_ex51"))
    pib = independent_pib()
    # The exact Pi B1 comes from the contour projection (its error estimate is ~1e-17).
    np.testing.assert_allclose(d.PiB.ravel(), pib, atol=1e-12)
    k = -scipy.signal.place_poles(E1, (pib + J1).reshape(3, 1), [-0.5, -1.0, -1.5]).gain_matrix
    np.testing.assert_allclose(d.K, k, rtol=1e-10)
    # The paper's L is exact: sigma(E + L G) = {-0.5, -1, -1.5} with G = [1, 0, 0].
    np.testing.assert_allclose(d.L.ravel(), [-3.0, -1.75, -0.75], atol=1e-12)
    closed = np.linalg.eigvals(E1 + d.L @ np.array([[1.0, 0, 0]]))
    np.testing.assert_allclose(np.sort(closed.real), [-1.5, -1.0, -0.5], atol=1e-12)
    assert d.method == "sylvester"
    assert d.type == "output" and d.role == "actuator"
    assert d.resolution == 200
    assert d.verification.ok
    assert d.verification.promised_abscissa == pytest.approx(-0.5)
    # numpy types: complex eigenvalue arrays, real matrices
    assert d.achieved_eigs_K.dtype == np.complex128
    np.testing.assert_allclose(np.sort(d.achieved_eigs_K.real), [-1.5, -1.0, -0.5], atol=1e-9)
    assert "K" in d.record and "K" in dir(d)


def test_example52_sensor_design(scenario):
    d = pdeode.design(scenario("natarajan_ex52"))
    cpi = np.array([np.cos(1.0), -np.sin(1.0)])
    np.testing.assert_allclose(d.CPi.ravel(), cpi, atol=1e-10)
    e = np.array([[0.0, 1], [-1, 0]])
    l = -scipy.signal.place_poles(e.T, cpi.reshape(2, 1), [-1.0, -2.0]).gain_matrix.T
    np.testing.assert_allclose(d.L, l, rtol=1e-8)
    assert d.role == "sensor" and d.type == "observer"


def test_overrides_and_record_names(scenario):
    d = pdeode.design(scenario("natarajan_ex51"), overrides={"pde.resolution": 50,
                                                             "design.controller.poles": [-1, -2, -3]})
    assert d.resolution == 50
    assert d.scenario.overrides == ["pde.resolution=50", "design.controller.poles=[-1, -2, -3]"]
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(E1 + (independent_pib() + J1).reshape(3, 1) @ d.K).real),
                               [-3, -2, -1], atol=1e-9)
    with pytest.raises(AttributeError, match="record entry 'no_such'"):
        d.no_such


def test_backstepping_design(scenario):
    d = pdeode.design(scenario("compare_heat_dirichlet"), overrides={"design.method": "backstepping"})
    assert d.method == "backstepping"
    assert d.verification.ok
    assert d.K.shape[0] == 1


def test_strict_refuses_a_missed_promise(scenario):
    # Repeated poles: the Schur placement is accurate, but a triple pole of a non-normal loop is
    # ill-conditioned: the discretization's O(h^2) splits it by O(h^(2/3)), 5e-2 at N = 50.
    repeated = {"design.controller.poles": [-1, -1, -1], "design.observer.poles": [-1, -1, -1],
                "pde.resolution": 50}
    loose = pdeode.design(scenario("natarajan_ex51"), overrides=repeated)
    assert not loose.verification.ok and loose.verification.findings
    with pytest.raises(pdeode.DesignError, match="verification"):
        pdeode.design(scenario("natarajan_ex51"), overrides=repeated, strict=True)


def test_open_loop_has_no_design(scenario):
    with pytest.raises(pdeode.InputError, match="open"):
        pdeode.design(scenario("natarajan_ex51"), overrides={"simulation.loop": "open"})


def test_lqr_stores_the_riccati_solution(scenario):
    # X_K solves the CARE of (E1, Pi B1 + J1, Q, R) and K = -R^-1 B' X (pdeode's sign: E1 + B K).
    q = np.diag([1.0, 2.0, 3.0])
    d = pdeode.design(scenario("natarajan_ex51"),
                      overrides={"design.controller": pdeode.replace({"lqr": {"Q": q.tolist(), "R": [[0.5]]}})})
    b = (independent_pib() + J1).reshape(3, 1)
    x = scipy.linalg.solve_continuous_are(E1, b, q, np.array([[0.5]]))
    np.testing.assert_allclose(d.X_K, x, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d.K, -(b.T @ x) / 0.5, rtol=1e-9)
    assert d.gain_method_K == "lqr"
    assert "X_L" not in d.record  # the observer's poles are placed, not LQR


def test_a_stored_design_is_read_back_and_drives_the_same_run(scenario, tmp_path):
    small = {"pde.resolution": 50, "simulation.t_end": 3}
    path = tmp_path / "original.h5"
    original = pdeode.run(scenario("natarajan_ex51"), output=path, overrides=small)
    stored = pdeode.load_design(path)  # with the file's own scenario and overrides
    assert stored.scenario.overrides == ["pde.resolution=50", "simulation.t_end=3"]
    made = pdeode.design(scenario("natarajan_ex51"), overrides=small)
    assert set(stored.record) == set(made.record)
    for name, value in made.record.items():
        np.testing.assert_array_equal(stored.record[name], value, err_msg=name)
    assert stored.verification.ok
    again = pdeode.run(stored)
    for name in ("w", "u", "y", "controller", "z"):
        np.testing.assert_array_equal(again[name].values, original[name].values, err_msg=name)
    with pytest.raises(pdeode.InputError, match="pde.resolution: the design was made for 50; the scenario has 200"):
        pdeode.load_design(path, scenario("natarajan_ex51"))


def test_a_regulating_design_reports_its_transfer_at_each_frequency(scenario):
    design = pdeode.design(scenario("regulation_ex51"))
    assert design.verification.ok
    assert [at["omega"] for at in design.verification.regulation] == [0.0, 0.5]
    # T(i omega_k) = 0 to rounding (docs/regulation.md); a missing frequency would leave O(1).
    assert all(at["relative"] < 1e-10 for at in design.verification.regulation)
    # The design saw the plant, the internal model (3 states) and the rod's mode 0.
    assert design.record["K"].shape == (1, 6)


def test_scenario_and_design_pickle_and_cross_processes(scenario):
    import concurrent.futures
    import multiprocessing
    import pickle
    loaded = pdeode.load_scenario(scenario("natarajan_ex51"), {"pde.resolution": 80})
    again = pickle.loads(pickle.dumps(loaded))
    assert again.text == loaded.text and again.overrides == loaded.overrides and again.resolution == 80
    d = pdeode.design(loaded)
    back = pickle.loads(pickle.dumps(d))
    # Read back from the stored design, not made again: the gains are the same numbers.
    np.testing.assert_array_equal(back.K, d.K)
    np.testing.assert_array_equal(back.L, d.L)
    assert back.law == d.law and back.verification.ok
    # Designs made in worker processes come back whole (what joblib and multiprocessing need).
    context = multiprocessing.get_context("fork")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=context) as pool:
        designs = list(pool.map(pdeode.design, [loaded, pdeode.load_scenario(loaded, {"pde.resolution": 60})]))
    np.testing.assert_array_equal(designs[0].K, d.K)
    assert designs[1].resolution == 60


def test_to_dict_reads_back_as_the_same_scenario(scenario):
    loaded = pdeode.load_scenario(scenario("natarajan_ex51"), {"pde.resolution": 70, "simulation.t_end": 3})
    spec = loaded.to_dict()
    assert spec["pde"]["resolution"] == 70 and isinstance(spec["pde"]["resolution"], int)
    assert spec["simulation"]["t_end"] == 3 and spec["pde"]["plugin"] == "diffusion"
    assert spec["plant"]["E"] == [[0, 1], [-1, 0]] and spec["simulation"]["rtol"] == 1e-8
    assert spec["pde"]["parameters"]["input_type"] == "flux" and spec["design"]["controller"]["poles"] == [-0.5, -1, -1.5]
    from_dict = pdeode.design(spec)
    np.testing.assert_array_equal(from_dict.K, pdeode.design(loaded).K)
