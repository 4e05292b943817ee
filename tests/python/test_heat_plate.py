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


def plate_run(tmp_path, scenario, cli, *extra):
    """A small plate run (8 x 8 cells, t = 0 .. 1, every 4th row: 6 profile rows) -> its file."""
    import subprocess

    output = tmp_path / "plate.h5"
    command = [cli, "run", scenario("heat_plate_ex51"), "-o", str(output), "--set", "pde.resolution=8",
               "--set", "simulation.t_end=1", "--set", "storage.profiles.every=4", *extra]
    subprocess.run(command, check=True, capture_output=True)
    return output, command


def test_a_plate_run_writes_an_xdmf_description_of_its_profiles(tmp_path, scenario, cli):
    import subprocess
    import xml.etree.ElementTree as ElementTree

    import h5py

    output, command = plate_run(tmp_path, scenario, cli)
    root = ElementTree.parse(tmp_path / "plate.xdmf").getroot()
    grids = root.find("Domain/Grid").findall("Grid")
    with h5py.File(output, "r") as f:
        times, z = f["trajectory/z/t"][:], f["trajectory/z/z"][:]
        x, y = f["trajectory/z/x"][:], f["trajectory/z/y"][:]
        points, quads = f["xdmf/points"][:], f["xdmf/quads"][:]
        assert len(grids) == len(times) == 6  # rows 0, 4, ..., 20 of t = 0, 0.05, ..., 1
        for row, grid in enumerate(grids):
            assert float(grid.find("Time").get("Value")) == times[row]
            topology, geometry = grid.find("Topology"), grid.find("Geometry")
            assert topology.get("TopologyType") == "Quadrilateral" and geometry.get("GeometryType") == "XYZ"
            assert topology.find("DataItem").text == "plate.h5:/xdmf/quads"
            assert geometry.find("DataItem").text == "plate.h5:/xdmf/points"
            item = grid.find("Attribute/DataItem")
            assert item.text == f"plate.h5:/xdmf/z/{row}"
            # Each time's dataset views exactly the stored profile of its row, node j * n_x + i.
            np.testing.assert_array_equal(f[f"xdmf/z/{row}"][()], z[row].ravel())
    # Node j * n_x + i sits at (x_i, y_j, 0); quads run counter-clockwise around each cell.
    assert points.shape == (len(x) * len(y), 3) and quads.shape == ((len(x) - 1) * (len(y) - 1), 4)
    np.testing.assert_array_equal(points[:, 0].reshape(len(y), len(x)), np.tile(x, (len(y), 1)))
    np.testing.assert_array_equal(points[:, 1].reshape(len(y), len(x)), np.tile(y[:, None], (1, len(x))))
    assert not points[:, 2].any()
    corners = points[quads][:, :, :2]  # (cells, 4, 2)
    signed_area = 0.5 * np.sum(corners[:, :, 0] * np.roll(corners[:, :, 1], -1, axis=1)
                               - np.roll(corners[:, :, 0], -1, axis=1) * corners[:, :, 1], axis=1)
    np.testing.assert_allclose(signed_area, (x[1] - x[0]) * (y[1] - y[0]), rtol=1e-12)
    # An existing description is not overwritten without --force, and nothing else is written.
    output.unlink()
    refused = subprocess.run(command, capture_output=True, text=True)
    assert refused.returncode == 2
    assert "plate.xdmf: exists" in refused.stderr and "--force" in refused.stderr
    assert not output.exists()


def test_meshio_reads_the_plate_at_every_stored_time(tmp_path, scenario, cli):
    meshio = pytest.importorskip("meshio")
    import h5py

    output, _ = plate_run(tmp_path, scenario, cli)
    with h5py.File(output, "r") as f:
        times, z = f["trajectory/z/t"][:], f["trajectory/z/z"][:]
    with meshio.xdmf.TimeSeriesReader(str(tmp_path / "plate.xdmf")) as reader:
        points, cells = reader.read_points_cells()
        assert points.shape == (z.shape[1] * z.shape[2], 3)
        assert cells[0].type == "quad" and len(cells[0].data) == (z.shape[1] - 1) * (z.shape[2] - 1)
        assert reader.num_steps == len(times)
        for row in range(reader.num_steps):
            t, point_data, _ = reader.read_data(row)
            assert t == times[row]
            np.testing.assert_array_equal(point_data["z"], z[row].ravel())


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


def test_paraview_reads_the_plate_at_every_stored_time(tmp_path, scenario, cli):
    """ParaView's own readers (Debian's paraview 5.11: the XDMF reader and both Xdmf3 readers, in
    pvbatch under xvfb) see the plate's grid and z at every stored time as the run file holds them."""
    import json
    import shutil
    import subprocess

    import h5py

    assert shutil.which("pvbatch") and shutil.which("xvfb-run"), "tools/setup.sh installs paraview and xvfb"
    output, _ = plate_run(tmp_path, scenario, cli)
    with h5py.File(output, "r") as f:
        times, z = f["trajectory/z/t"][:], f["trajectory/z/z"][:]
        x, y = f["trajectory/z/x"][:], f["trajectory/z/y"][:]
    script = os.path.join(os.path.dirname(__file__), "paraview_read_plate.py")
    report, picture = tmp_path / "paraview.json", tmp_path / "plate.png"
    # A 24-bit screen: xvfb-run's default is 8 bits deep, where VTK's OpenGL window can fail to start
    # (seen as a SIGABRT in vtkXOpenGLRenderWindow::Initialize, before any file is read). Under a
    # loaded machine (ctest -j2) the window still fails to open now and then, in CreateAWindow, again
    # before any file is read: that is the X server, not the reader under test, so it is tried again
    # (at most three times); any other failure fails at once.
    for attempt in range(3):
        done = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "pvbatch", script,
                               str(tmp_path / "plate.xdmf"), str(report), str(picture)],
                              capture_output=True, text=True, timeout=300)
        if done.returncode == 0 or "vtkXOpenGLRenderWindow::CreateAWindow" not in done.stderr:
            break
    assert done.returncode == 0, done.stderr[-2000:]
    nodes = np.stack(np.meshgrid(x, y), axis=-1).reshape(-1, 2)  # node j * n_x + i at (x_i, y_j)
    for reader, seen in json.loads(report.read_text()).items():
        np.testing.assert_array_equal(seen["times"], times, err_msg=reader)
        for row, frame in enumerate(seen["frames"]):
            assert frame["cells"] == (len(x) - 1) * (len(y) - 1), reader
            np.testing.assert_array_equal(np.asarray(frame["points"])[:, :2], nodes, err_msg=reader)
            np.testing.assert_array_equal(frame["z"], z[row].ravel(), err_msg=f"{reader} at row {row}")
    assert picture.stat().st_size > 10_000  # a rendered picture, not an empty canvas
