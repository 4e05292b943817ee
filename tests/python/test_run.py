"""pdeode.run, pdeode.open_run and pdeode.closed_loop.

- A run from Python is the command line's run: the same scenario and overrides give the same
  trajectory bit for bit (both integrate the same loop with the same solver settings).
- open_run's arrays are the file's (read with h5py here), with coordinates t, x, the index
  coordinates and t_profile = t[::k] for thinned profiles.
- closed_loop's matrices integrate, by scipy's matrix exponential, to the run's w(t): an
  independent integrator of the exported (A, x0), to the run's tolerance (rtol 1e-8).
"""
import os
import subprocess

import h5py
import numpy as np
import pytest
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

import pdeode

SMALL = {"pde.resolution": 60, "simulation.t_end": 4}


def cli_run(cli, scenario, path, sets):
    command = [cli, "run", scenario, "-o", str(path), "--force"]
    for key, value in sets.items():
        command += ["--set", f"{key}={value}"]
    subprocess.run(command, check=True, capture_output=True)


def test_run_is_the_command_lines_run(cli, scenario, tmp_path):
    cli_file = tmp_path / "cli.h5"
    cli_run(cli, scenario("natarajan_ex51"), cli_file, SMALL)
    ds = pdeode.run(scenario("natarajan_ex51"), overrides=SMALL)
    with h5py.File(cli_file, "r") as f:
        for name in ("w", "u", "y", "controller"):
            np.testing.assert_array_equal(ds[name].values, f["trajectory"][name][:], err_msg=name)
        np.testing.assert_array_equal(ds["z"].values, f["trajectory/z/z"][:])
        np.testing.assert_array_equal(ds["t"].values, f["trajectory/t"][:])
        np.testing.assert_array_equal(ds["x"].values, f["grid/x"][:])
        metrics = {key: f["metrics"][key][()] for key in f["metrics"]}
    assert ds.attrs["status"] == "complete"
    assert ds.attrs["overrides"] == "pde.resolution=60\nsimulation.t_end=4"
    summary = ds.pdeode.summary
    assert summary["verification"].ok and summary["output_rows"] == ds.sizes["t"] == 81
    for key, value in metrics.items():
        assert summary["metrics"][key] == pytest.approx(value, rel=0, abs=0) or np.isnan(value), key
        assert ds.pdeode.metrics[key] == pytest.approx(value, rel=0, abs=0) or np.isnan(value), key
    assert ds.pdeode.metrics.keys() == metrics.keys()


def test_output_file_kept_and_refused_without_force(scenario, tmp_path):
    path = tmp_path / "kept.h5"
    ds = pdeode.run(scenario("natarajan_ex51"), output=path, overrides=SMALL)
    assert path.exists()
    before = path.read_bytes()
    with pytest.raises(pdeode.InputError, match="exists"):
        pdeode.run(scenario("natarajan_ex51"), output=path, overrides=SMALL)
    assert path.read_bytes() == before
    reopened = pdeode.open_run(path)
    np.testing.assert_array_equal(reopened["w"].values, ds["w"].values)


def test_run_reuses_a_design(scenario):
    d = pdeode.design(scenario("natarajan_ex51"), overrides=SMALL)
    from_design = pdeode.run(d)
    from_scenario = pdeode.run(scenario("natarajan_ex51"), overrides=SMALL)
    np.testing.assert_array_equal(from_design["w"].values, from_scenario["w"].values)
    with pytest.raises(pdeode.InputError, match="finished design"):
        pdeode.run(d, overrides={"simulation.t_end": 1})


def test_thinned_profiles_have_their_own_time(scenario):
    ds = pdeode.run(scenario("natarajan_ex52"),
                    overrides={"simulation.t_end": 1, "storage.profiles.every": 4, "storage.profiles.nodes": 11})
    np.testing.assert_array_equal(ds["t_profile"].values, ds["t"].values[::4])
    assert ds["displacement"].dims == ("t_profile", "x") and ds.sizes["x"] == 11
    assert ds["error"].dims == ("t", "state")
    assert "units" not in ds["w_hat"].attrs and ds["t"].attrs["units"] == "s" and ds["x"].attrs["units"] == "m"


def test_open_run_refuses_a_design_only_file(cli, scenario, tmp_path):
    path = tmp_path / "design.h5"
    subprocess.run([cli, "design", scenario("natarajan_ex51"), "-o", str(path)], check=True, capture_output=True)
    with pytest.raises(ValueError, match="no /trajectory"):
        pdeode.open_run(path)


def test_closed_loop_integrates_to_the_run(scenario):
    loop = pdeode.closed_loop(scenario("natarajan_ex51"), overrides=SMALL)
    assert scipy.sparse.issparse(loop.A)
    n = loop.A.shape[0]
    assert loop.B.shape[0] == n and loop.C.shape[1] == n and loop.x0.shape == (n,)
    assert loop.blocks["w"] == slice(0, 2)
    ds = pdeode.run(scenario("natarajan_ex51"), overrides=SMALL)
    a = loop.A.toarray()
    for t in (1.0, 4.0):
        x = scipy.linalg.expm(a * t) @ loop.x0
        w = ds["w"].sel(t=t).values
        np.testing.assert_allclose(x[loop.blocks["w"]], w, rtol=1e-6, atol=1e-7)
        y = (loop.C @ x)  # no disturbance: y = C x
        np.testing.assert_allclose(y, ds["y"].sel(t=t).values, rtol=1e-6, atol=1e-7)
    # The verification's rightmost eigenvalue is the loop's. The loop has every placed pole twice
    # (controller and observer, the separation principle), nearly defective pairs whose computed
    # eigenvalues differ between LAPACK (numpy) and Eigen by about sqrt(eps): 1e-6 here.
    rightmost = max(np.linalg.eigvals(a).real)
    d = pdeode.design(scenario("natarajan_ex51"), overrides=SMALL)
    assert rightmost == pytest.approx(d.verification.spectral_abscissa, abs=1e-5)


def test_open_loop_matrices_have_the_cascades_transfer_function(scenario):
    # Example 5.1's cascade alone, from u to y = w1: w' = E w + F z(0), z(0) = G(s) u with
    # G(s) = 1/(sqrt(s) sinh sqrt(s)), E = [[0, 1], [-1, 0]], F = [0, 1]': T(s) = G(s) / (s^2 + 1).
    loop = pdeode.closed_loop(scenario("natarajan_ex51"), overrides={"simulation.loop": "open"})
    assert set(loop.blocks) == {"w", "z"}
    n = loop.A.shape[0]
    for s in (0.3j, 2.0j, 1.0 + 1.0j):
        x = scipy.sparse.linalg.spsolve((s * scipy.sparse.identity(n, format="csc") - loop.A).tocsc(),
                                        loop.B.toarray().astype(complex))
        numeric = (loop.C @ x.reshape(n, -1) + loop.D.toarray())[0, 0]
        root = np.sqrt(s)
        exact = 1.0 / (root * np.sinh(root)) / (s * s + 1.0)
        # second-order differences at N = 200: relative error ~ |s| h^2 / 12 < 1e-4
        assert abs(numeric - exact) < 1e-4 * abs(exact), s


def test_dict_scenario(scenario):
    spec = {
        "name": "oscillator_through_a_rod",
        "plant": {"E": [[0, 1], [-1, 0]], "F": [0, 1], "G": [[1, 0]], "w0": [1, 1]},
        "pde": {"plugin": "diffusion", "role": "actuator", "resolution": 60,
                "parameters": {"input_type": "flux", "free_end_bc": "neumann", "output_type": "value"}},
        "design": {"method": "sylvester", "type": "output", "controller": {"poles": [-0.5, -1, -1.5]},
                   "observer": {"poles": [-0.5, -1, -1.5]}},
        "simulation": {"t_end": 4},
    }
    from_dict = pdeode.design(spec)
    from_file = pdeode.design(scenario("natarajan_ex51"), overrides={"pde.resolution": 60})
    np.testing.assert_array_equal(from_dict.K, from_file.K)
    assert from_dict.scenario.name == "oscillator_through_a_rod"
    spec["plant"]["E"] = [[0, 1]]
    with pytest.raises(pdeode.InputError, match=r"<dict>:\d+:\d+: plant"):
        pdeode.load_scenario(spec)


@pytest.mark.parametrize("name, sets, profile, source", [
    # The transport line's inflow z(1) = u: the node is not a state, its value is the input.
    ("compare_transport_delay", {"pde.resolution": 40}, "z", "u"),
    # The heat rod with a value input z(1) = u (behind the Remark 3.8 filter: u is its state).
    ("natarajan_ex51", {"pde.resolution": 40, "pde.parameters.input_type": "value",
                        "design.controller.poles": "[-0.5, -1]", "design.observer.poles": "[-0.5, -1]"}, "z", "u"),
    # The string's end z(1) = G w = w1, driven by the plant (a sensor cascade).
    ("natarajan_ex52", {"pde.resolution": 40}, "displacement", "w1"),
])
def test_a_dirichlet_input_node_stores_the_input(tmp_path, scenario, name, sets, profile, source):
    path = tmp_path / "run.h5"
    pdeode.run(scenario(name), output=str(path), overrides={**SMALL, **sets})
    with h5py.File(path, "r") as f:
        last_node = f["trajectory/z"][profile][:, -1]
        expected = f["trajectory/w"][:, 0] if source == "w1" else f["trajectory/u"][:, 0]
        assert f["trajectory/z/x"][-1] == pytest.approx(1.0)
    assert np.abs(expected).max() > 0.1  # the input does move
    np.testing.assert_array_equal(last_node, expected)  # the same number, not an estimate of it


@pytest.mark.parametrize("integrator", ["bdf", "erk", "rk4", "characteristic"])
def test_no_method_evaluates_the_disturbance_past_t_end(scenario, integrator):
    # sqrt(0.3 - t) is not defined past t_end = 0.3 (= 3 * 0.1, which rounds to 0.30000000000000004):
    # the adaptive methods stop at t_end, the fixed-step ones step to it, the last row is t_end.
    sets = {"pde.resolution": 40, "pde.parameters.scheme": "upwind1", "simulation.integrator": integrator,
            "simulation.t_end": 0.3, "simulation.dt_output": 0.1, "simulation.disturbance": '["sqrt(0.3 - t)"]'}
    ds = pdeode.run(scenario("compare_transport_delay"), overrides=sets)
    assert ds.pdeode.summary["integrator"]["method"] == integrator
    assert ds["t"].values[-1] == 0.3
    assert np.isfinite(ds["u"].values).all()


def test_a_horizon_between_two_output_times_is_refused_naming_both_neighbours(scenario):
    with pytest.raises(pdeode.InputError, match=r"simulation\.t_end.*t_end = 0\.35 is not a whole number of output "
                                                r"intervals dt_output = 0\.1 \(3\.5 of them\).*t_end = 0\.3 or 0\.4"):
        pdeode.run(scenario("compare_transport_delay"), overrides={"simulation.t_end": 0.35, "simulation.dt_output": 0.1})


def test_a_speed_beyond_double_precision_is_an_error_of_pdeode_not_a_crash(scenario):
    # v = 1e200 over h = 1/200: the loop's entries overflow the spectral-radius estimate.
    with pytest.raises(pdeode.Error):
        pdeode.run(scenario("compare_transport_delay"), overrides={"simulation.integrator": "auto",
                                                                   "pde.parameters.speed": 1e200})


def test_a_solver_that_gives_up_says_what_that_usually_means(scenario):
    with pytest.raises(pdeode.IntegrationError, match=r"CV_CONV_FAILURE; .*simulation\.disturbance"):
        pdeode.run(scenario("compare_transport_delay"),
                   overrides={"simulation.integrator": "bdf", "simulation.disturbance": '["1e308*t*t"]'})


def test_a_run_dataset_is_netcdf_with_cf_units_named_components_and_its_disturbance(scenario, tmp_path):
    # The disturbance is the expression evaluated at the output times, stored as it entered u.
    sets = dict(SMALL, **{"simulation.disturbance": '["(t > 1) ? 0.2 : 0"]'})
    ds = pdeode.run(scenario("natarajan_ex51"), overrides=sets)
    t = ds["t"].values
    np.testing.assert_array_equal(ds["disturbance"].values[:, 0], np.where(t > 1, 0.2, 0.0))
    assert ds["disturbance"].dims == ("t", "input")
    assert list(ds["state"].values) == ["w1", "w2"] and list(ds["input"].values) == ["u1"]
    assert list(ds["output"].values) == ["y1"]
    np.testing.assert_array_equal(ds["w"].sel(state="w2").values, ds["w"].values[:, 1])
    # CF: t in seconds (the default time unit), x in the plugin's length unit; labels say so.
    assert ds["t"].attrs["units"] == "s" and ds["x"].attrs["units"] == "m"
    import xarray as xr
    assert xr.plot.utils.label_from_attrs(ds["t"]) == "time [s]"
    # Every attribute is netCDF-safe: the Dataset writes and reads back whole.
    path = tmp_path / "run.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    back = xr.open_dataset(path, engine="h5netcdf").load()
    for name in ds.variables:
        np.testing.assert_array_equal(back[name].values, ds[name].values, err_msg=name)
    for key, value in ds.pdeode.metrics.items():
        assert back.pdeode.metrics[key] == value or (np.isnan(value) and np.isnan(back.pdeode.metrics[key])), key
    assert back.pdeode.summary["verification"].spectral_abscissa == ds.pdeode.summary["verification"].spectral_abscissa
    assert back["t"].attrs["units"] == "s" and back.attrs["status"] == "complete"


def test_the_time_unit_is_the_scenarios(scenario):
    ds = pdeode.run(scenario("natarajan_ex51"), overrides=dict(SMALL, **{"simulation.time_unit": "min"}))
    assert ds["t"].attrs["units"] == "min"
    with pytest.raises(pdeode.InputError, match=r"simulation\.time_unit.*fortnight"):
        pdeode.load_scenario(scenario("natarajan_ex51"), {"simulation.time_unit": "fortnight"})


def test_frequency_response_of_the_exported_statespace_is_the_cascades(scenario, tmp_path):
    # As above, T(i w) = G(i w) / (1 - w^2) from the disturbance to y = w1; the control of the open
    # loop is the disturbance itself (u = d), so its row of H is exactly 1.
    loop = pdeode.closed_loop(scenario("natarajan_ex51"), overrides={"simulation.loop": "open"})
    system = loop.to_statespace()
    assert system.outputs == ["y1", "u1"] and system.C.shape == (2, loop.A.shape[0])
    omega = np.array([[0.3, 2.0], [0.5, 3.0]])
    response = loop.frequency_response(omega)
    assert response.shape == (2, 2, 2, 1)
    for index in np.ndindex(omega.shape):
        root = np.sqrt(1j * omega[index])
        exact = 1.0 / (root * np.sinh(root)) / (1.0 - omega[index] ** 2)
        assert abs(response[index][0, 0] - exact) < 1e-4 * abs(exact), omega[index]
        assert response[index][1, 0] == 1.0
    with pytest.raises(pdeode.InputError, match="eigenvalue"):
        loop.frequency_response(1.0)  # i is an eigenvalue of the oscillator
    # The .mat file holds the same matrices (sparse), for MATLAB's ss(A, B, C, D).
    import scipy.io
    loop.savemat(tmp_path / "loop.mat")
    stored = scipy.io.loadmat(tmp_path / "loop.mat")
    assert (stored["A"] != loop.A).nnz == 0 and (stored["C"] != system.C).nnz == 0
    np.testing.assert_array_equal(stored["x0"].ravel(), loop.x0)


def test_sparse_eigenvalues_are_the_dense_ones_nearest_the_shift(scenario):
    # The cascade alone: simple eigenvalues (+-i, the rod's -(k pi)^2), so both methods give them to
    # near machine precision. (The closed loop places the controller's and the observer's poles at
    # the same points: double eigenvalues, which any two methods give only to about sqrt(eps).)
    loop = pdeode.closed_loop(scenario("natarajan_ex51"), overrides=dict(SMALL, **{"simulation.loop": "open"}))
    dense = loop.eigenvalues()
    assert np.all(np.diff(dense.real) <= 0)  # by decreasing real part
    for near in (0.1, -20.0):
        nearest = dense[np.argsort(np.abs(dense - near))[:6]]
        sparse = loop.eigenvalues(6, near=near)
        assert len(sparse) == 6 and np.all(np.diff(sparse.real) <= 0)
        for value in nearest:
            assert np.min(np.abs(sparse - value)) < 1e-8 * max(1.0, abs(value)), (near, value)
    with pytest.raises(pdeode.InputError, match="k = 0"):
        loop.eigenvalues(0)
