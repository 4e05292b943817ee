"""The heat_plate plugin against an independent computation (heat_plate_reference.py, beside this
file): G(s) by the double eigenfunction series Σ_jk ⟨C, φ_jk⟩⟨B, φ_jk⟩ / (s − λ_jk) with Richardson
extrapolation in the slow direction (estimated error ≤ 2e-14), where the plugin separates the
plate along its input edge into 1-D cosh/sinh problems; and Example 5.1's oscillator through the
plate (scenarios/heat_plate_ex51.yaml): Π B1 = Σ P_μ F1 G_s(μ) and K from scipy's place_poles.

Tolerances: the plugin's series is truncated below 1e-10 of its first term (docs/heat-plate.md)
and the reference is good to 2e-14, so G agrees to 1e-10; Π B1 comes from the exact G by the
design's contour projection (error estimate ~1e-17), so to 1e-10 as well, and K (a pole placement
with gains of order 5) to 1e-8.
"""
import os
import sys

import numpy as np
import pytest

import pdeode

sys.path.insert(0, os.path.dirname(__file__))
import heat_plate_reference as reference  # noqa: E402


def plugin_parameters(parameters):
    """The reference's parameters as the plugin takes them: Robin coefficients only for Robin edges."""
    return {key: value for key, value in parameters.items()
            if not (key.endswith("_robin") and parameters[key[: -len("_robin")]] != "robin")}


@pytest.mark.parametrize("name,parameters", reference.CONFIGS, ids=[name for name, _ in reference.CONFIGS])
def test_transfer_function_matches_the_double_eigenfunction_series(name, parameters):
    plate = pdeode.model("heat_plate", **plugin_parameters(parameters))
    for s in reference.S_VALUES:
        expected, error = reference.transfer_function(parameters, s)
        assert error < 1e-12
        got = complex(plate.transfer_function(s)[0, 0])
        assert abs(got - expected) <= 1e-10 * max(1.0, abs(expected)), (name, s, got, expected)


def example51_through(parameters):
    """Example 5.1's oscillator and controller, the plate as its actuator (a dict scenario)."""
    return {
        "name": "example51_plate",
        "plant": {"E": [[0, 1], [-1, 0]], "F": [0, 1], "G": [[1, 0]], "w0": [1, 1]},
        "pde": {"plugin": "heat_plate", "role": "actuator", "resolution": 40,
                "parameters": plugin_parameters(parameters)},
        "design": {"method": "sylvester", "type": "output",
                   "controller": {"poles": [-0.5, -1, -1.5]}, "observer": {"poles": [-0.5, -1, -1.5]}},
        "simulation": {"t_end": 20, "dt_output": 0.05},
    }


def test_example51_through_the_plate_matches_the_independent_design(scenario):
    parameters = reference.CONFIGS[1][1]  # L_y = 0.5, input on the middle half of the right edge
    design = pdeode.design(example51_through(parameters))
    np.testing.assert_allclose(design.PiB.ravel(), reference.pib1(parameters), atol=1e-10)
    np.testing.assert_allclose(design.K.ravel(), reference.stabilizing_gain(parameters).ravel(), rtol=1e-8)
    assert design.verification.ok
    assert design.verification.promised_abscissa == pytest.approx(-0.5)
    # The shipped scenario is this configuration.
    shipped = pdeode.design(scenario("heat_plate_ex51"))
    np.testing.assert_array_equal(shipped.K, design.K)


def test_a_plate_run_stores_its_profiles_on_the_grid(tmp_path, scenario):
    run = pdeode.run(scenario("heat_plate_ex51"), overrides={"pde.resolution": 10, "simulation.t_end": 2},
                     output=str(tmp_path / "plate.h5"))
    # 11 x 6 nodes (N_y = round(10 · 0.5)); the plate's axis y is profile_y (y is the output).
    assert run["z"].dims == ("t", "profile_y", "x")
    np.testing.assert_allclose(run["x"].values, np.linspace(0.0, 1.0, 11))
    np.testing.assert_allclose(run["profile_y"].values, np.linspace(0.0, 0.5, 6))
    # The plant sees the mean of z on the left edge (x = 0): the trapezoid rule on its 6 nodes,
    # so w2' = -w1 + mean, checked on the stored trajectory by central differences (dt = 0.05).
    mean = run["z"].isel(x=0).values @ (np.array([0.5, 1, 1, 1, 1, 0.5]) / 5)
    t, w = run["t"].values, run["w"].values
    derivative = (w[2:, 1] - w[:-2, 1]) / (t[2:] - t[:-2])
    np.testing.assert_allclose(derivative, -w[1:-1, 0] + mean[1:-1], atol=5e-3)


def test_a_plate_run_writes_an_xdmf_description_of_its_profiles(tmp_path, scenario, cli):
    import subprocess
    import xml.etree.ElementTree as ElementTree

    import h5py

    output = tmp_path / "plate.h5"
    command = [cli, "run", scenario("heat_plate_ex51"), "-o", str(output), "--set", "pde.resolution=8",
               "--set", "simulation.t_end=1", "--set", "storage.profiles.every=4"]
    subprocess.run(command, check=True, capture_output=True)
    root = ElementTree.parse(tmp_path / "plate.xdmf").getroot()
    grids = root.find("Domain/Grid").findall("Grid")
    with h5py.File(output, "r") as f:
        times, z = f["trajectory/z/t"][:], f["trajectory/z/z"][:]
        x, y = f["trajectory/z/x"][:], f["trajectory/z/y"][:]
    assert len(grids) == len(times) == 6  # rows 0, 4, ..., 20 of t = 0, 0.05, ..., 1
    for row, grid in enumerate(grids):
        assert float(grid.find("Time").get("Value")) == times[row]
        assert grid.find("Topology").get("Dimensions") == f"{len(y)} {len(x)}"
        vx, vy = grid.find("Geometry").findall("DataItem")
        assert (vx.text, vy.text) == ("plate.h5:/trajectory/z/x", "plate.h5:/trajectory/z/y")
        selection, source = grid.find("Attribute/DataItem").findall("DataItem")
        start, stride, count = np.array(selection.text.split(), dtype=int).reshape(3, 3)
        assert source.text == "plate.h5:/trajectory/z/z"
        assert source.get("Dimensions") == " ".join(map(str, z.shape))
        # The hyperslab is exactly the stored profile of this row.
        picked = z[start[0]::stride[0]][: count[0], start[1]: start[1] + count[1], start[2]: start[2] + count[2]]
        np.testing.assert_array_equal(picked[0], z[row])
    # An existing description is not overwritten without --force, and nothing else is written.
    output.unlink()
    refused = subprocess.run(command, capture_output=True, text=True)
    assert refused.returncode == 2
    assert "plate.xdmf: exists" in refused.stderr and "--force" in refused.stderr
    assert not output.exists()


HALF_EDGES = [("bottom", 0.0, 0.5), ("top", 0.0, 0.5)]  # RORPack's heat_2d_1: inputs = outputs


def test_two_inputs_and_two_outputs_match_the_series_of_each_pair():
    """G_ij of the plate with two input and two output segments (the regulation problem of
    scenarios/regulation_plate_alone.yaml) is the double series of input segment j and output i."""
    (bottom, b_from, b_to), (top, t_from, t_to) = HALF_EDGES
    plate = pdeode.model("heat_plate", input_edge=bottom, input_from=b_from, input_to=b_to, input2_edge=top,
                         input2_from=t_from, input2_to=t_to, output_edge=bottom, output_from=b_from, output_to=b_to,
                         output2_edge=top, output2_from=t_from, output2_to=t_to)
    for s in reference.S_VALUES:
        got = plate.transfer_function(s)
        assert got.shape == (2, 2)
        for i, (out_edge, out_from, out_to) in enumerate(HALF_EDGES):
            for j, (in_edge, in_from, in_to) in enumerate(HALF_EDGES):
                parameters = reference._cfg(input_edge=in_edge, input_from=in_from, input_to=in_to,
                                            output_edge=out_edge, output_from=out_from, output_to=out_to)
                expected, error = reference.transfer_function(parameters, s)
                # The collocated pairs' series converge slowest: the reference's estimate is 1.1e-12.
                assert error < 1e-11
                assert abs(complex(got[i, j]) - expected) <= 1e-10 * max(1.0, abs(expected)), (i, j, s)
        # Collocated and symmetric: the plate is a passive two-port, G(s) = G(s)^T.
        assert abs(complex(got[0, 1]) - complex(got[1, 0])) <= 1e-12 * abs(complex(got[0, 1]))
