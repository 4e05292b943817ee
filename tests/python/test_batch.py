"""pdeode.batch, pdeode.open_batch, DIR/index.h5 and `pdeode batch --json` / `report --json`.

Every number is checked against the run's own file, read here with h5py (its /metrics and the
`overrides` attribute that says which values it ran with), or against summary.csv's text: the
index and the Dataset must put each run's figures in that run's cell.
"""
import csv
import json
import math
import os
import subprocess

import h5py
import numpy as np
import pytest
import xarray as xr

import pdeode

# Example 5.1 made small and short (a run takes a fraction of a second), swept over a 2 x 3 grid
# whose keys are both numbers: a, real (1 and 1.5), and the resolution, integer.
GRID_SCENARIO = """\
name: ex51_grid
plant: {E: [[0, 1], [-1, 0]], F: [0, 1], G: [[1, 0]], w0: [1, 1]}
pde:
  plugin: diffusion
  role: actuator
  resolution: 30
  parameters: {length: 1, a: 1, input_type: flux, free_end_bc: neumann, output_type: value}
design:
  method: sylvester
  type: output
  controller: {poles: [-0.5, -1, -1.5]}
  observer: {poles: [-0.5, -1, -1.5]}
simulation: {t_end: 2, dt_output: 0.1}
sweep:
  values:
    pde.parameters.a: [1, 1.5]
    pde.resolution: [20, 30, 40]
"""


def run_file(path):
    """(status, {key: value text} of its overrides, {metric: value}) read from a run file."""
    status, overrides, metrics, _ = run_file_and_verdict(path)
    return status, overrides, metrics


def run_file_and_verdict(path):
    """run_file's and the /verification verdict (None without one)."""
    with h5py.File(path, "r") as f:
        status = f.attrs["status"]
        overrides = dict(line.split("=", 1) for line in f.attrs.get("overrides", "").split("\n") if line)
        metrics = {name: f["metrics"][name][()] for name in f["metrics"]} if "metrics" in f else {}
        verdict = f["verification"].attrs["verdict"] if "verification" in f else None
    return status, overrides, metrics, verdict


def same(a, b):
    """Equal to the last bit, or both NaN (a metric that does not exist)."""
    return a == b or (math.isnan(a) and math.isnan(b))


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    folder = tmp_path_factory.mktemp("grid")
    scenario = folder / "grid.yaml"
    scenario.write_text(GRID_SCENARIO)
    out = folder / "out"
    return scenario, out, pdeode.batch(scenario, out, jobs=2)


def test_a_grid_sweep_has_its_keys_as_dimensions_and_each_cell_is_its_runs(grid):
    _, out, ds = grid
    assert dict(ds.sizes) == {"pde.parameters.a": 2, "pde.resolution": 3}
    assert ds["pde.parameters.a"].dtype == np.float64 and list(ds["pde.parameters.a"].values) == [1.0, 1.5]
    assert ds["pde.resolution"].dtype == np.int64 and list(ds["pde.resolution"].values) == [20, 30, 40]
    metrics = ds.attrs["metric_names"].split("\n")
    assert {"decay_rate_spectrum", "decay_rate_fit", "control_energy", "final_norm"} <= set(metrics)
    checked = 0
    for a in ds["pde.parameters.a"].values:
        for n in ds["pde.resolution"].values:
            cell = ds.sel({"pde.parameters.a": a, "pde.resolution": n})
            assert cell.status.item() == "complete" and cell.message.item() == ""
            assert os.path.dirname(cell.path.item()) == str(out)
            status, overrides, stored = run_file(cell.path.item())
            assert status == "complete"
            assert float(overrides["pde.parameters.a"]) == a and int(overrides["pde.resolution"]) == n
            assert set(stored) == set(metrics)
            for name in metrics:
                assert same(cell[name].item(), stored[name]), (a, n, name)
                checked += 1
    assert checked == 6 * len(metrics)
    # The resolution changes the discrete loop, so its decay rate: the cells are not one run six times.
    assert len(set(ds.decay_rate_spectrum.values.ravel())) == 6


def test_the_index_opens_in_xarray_with_a_run_dimension_and_typed_values(grid):
    _, out, ds = grid
    index = xr.open_dataset(out / "index.h5", engine="h5netcdf")  # no phony_dims
    assert dict(index.sizes) == {"run": 6}
    assert index.attrs["layout_version"] == 2 and index.attrs["sweep_mode"] == "grid"
    assert index["pde.parameters.a"].dtype == np.float64 and index["pde.resolution"].dtype == np.int64
    decay = index.decay_rate_spectrum
    assert "units" not in decay.attrs and "decay rate" in decay.attrs["long_name"]
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [row["run_id"] for row in rows] == list(index.run_id.values)
    for i, row in enumerate(rows):
        assert float(row["pde.parameters.a"]) == index["pde.parameters.a"].values[i]
        assert int(row["pde.resolution"]) == index["pde.resolution"].values[i]
        assert float(row["final_norm"]) == index.final_norm.values[i]
        assert index.file.values[i] == row["run_id"] + ".h5"
    # The grid's first key varies slowest, as in the sweep.
    assert list(index["pde.parameters.a"].values) == [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]


def test_a_zip_sweep_has_a_run_dimension_and_its_failed_run_gives_nan(source_dir, tmp_path):
    fixture = source_dir / "tests" / "batch" / "fixtures" / "ex51_sweep.yaml"  # zip; run 4 fails
    ds = pdeode.batch(fixture, tmp_path / "out")
    assert dict(ds.sizes) == {"run": 6}
    assert ds["pde.parameters.a"].dims == ("run",)
    np.testing.assert_array_equal(ds["pde.parameters.a"].values, [1, 1.1, 1.2, 1.3, 1.4, 1.5])
    assert ds["design.controller.poles"].values[3] == "[-1, -2]"  # not a number: its YAML text
    assert list(ds.status.values) == ["complete"] * 3 + ["failed"] + ["complete"] * 2
    assert "poles" in ds.message.values[3]
    for name in ds.attrs["metric_names"].split("\n"):
        assert np.isnan(ds[name].values[3]), name
    for i in range(6):
        status, overrides, stored = run_file(ds.path.values[i])
        assert float(overrides["pde.parameters.a"]) == ds["pde.parameters.a"].values[i]
        if i == 3:
            assert status.startswith("failed") and stored == {}
            continue
        for name, value in stored.items():
            assert same(ds[name].values[i], value), (i, name)


def cli_json(cli, *arguments):
    result = subprocess.run([cli, *arguments, "--json"], capture_output=True, text=True)
    return result.returncode, json.loads(result.stdout), result


def test_batch_and_report_json_are_the_runs_files(cli, grid, tmp_path):
    scenario, _, _ = grid
    out = tmp_path / "json"
    code, first, _ = cli_json(cli, "batch", str(scenario), "-o", str(out), "-j", "2")
    assert code == 0
    assert (first["this_time"]["done"], first["this_time"]["failed"], first["this_time"]["skipped"]) == (6, 0, 0)
    code, again, _ = cli_json(cli, "batch", str(scenario), "-o", str(out))
    assert code == 0 and again["this_time"]["done"] == 0 and again["this_time"]["skipped"] == 6
    assert (again["runs"], again["complete"], again["failed"], again["other"]) == (6, 6, 0, 0)
    assert again["directory"] == str(out) and again["sweep_mode"] == "grid"
    assert again["swept_keys"] == ["pde.parameters.a", "pde.resolution"]
    for row in again["rows"]:
        status, overrides, stored, verdict = run_file_and_verdict(row["file"])
        assert row["status"] == status == "complete" and row["verification"] == verdict in ("ok", "missed")
        assert isinstance(row["values"]["pde.parameters.a"], float) and isinstance(row["values"]["pde.resolution"], int)
        assert row["values"]["pde.parameters.a"] == float(overrides["pde.parameters.a"])
        assert row["values"]["pde.resolution"] == int(overrides["pde.resolution"])
        assert set(row["metrics"]) == set(stored)
        for name, value in stored.items():
            assert (row["metrics"][name] is None and np.isnan(value)) or row["metrics"][name] == value, name
    code, report, _ = cli_json(cli, "report", str(out))
    assert code == 0 and report["rows"] == again["rows"]
    assert (report["runs"], report["complete"], report["failed"]) == (6, 6, 0)
    # With a plot, stdout still holds the JSON alone (the script's messages go to stderr).
    code, plotted, _ = cli_json(cli, "report", str(out), "--x", "pde.resolution", "--y", "final_norm",
                                "-o", str(tmp_path / "plot.png"))
    assert code == 0 and plotted == report


def test_batch_json_of_a_failed_run_says_why(cli, source_dir, tmp_path):
    fixture = source_dir / "tests" / "batch" / "fixtures" / "ex51_sweep.yaml"
    code, summary, _ = cli_json(cli, "batch", str(fixture), "-o", str(tmp_path / "out"))
    assert code == 1  # the batch finished, one run did not complete
    assert (summary["runs"], summary["complete"], summary["failed"]) == (6, 5, 1)
    failed = summary["rows"][3]
    assert failed["status"] == "failed" and "poles" in failed["message"]
    assert failed["values"]["design.controller.poles"] == "[-1, -2]"
    assert failed["verification"] is None and all(value is None for value in failed["metrics"].values())


def test_a_dict_sweep_is_written_beside_its_runs(tmp_path):
    spec = {"name": "t_end_sweep", "plant": {"E": [[0, 1], [-1, 0]], "F": [0, 1], "G": [[1, 0]], "w0": [1, 1]},
            "pde": {"plugin": "diffusion", "role": "actuator", "resolution": 20,
                    "parameters": {"input_type": "flux", "free_end_bc": "neumann", "output_type": "value"}},
            "design": {"method": "sylvester", "type": "output", "controller": {"poles": [-0.5, -1, -1.5]},
                       "observer": {"poles": [-0.5, -1, -1.5]}},
            "simulation": {"t_end": 1, "dt_output": 0.1},
            "sweep": {"values": {"simulation.t_end": [1, 2]}}}
    ds = pdeode.batch(spec, tmp_path / "out")
    assert (tmp_path / "out" / "scenario.yaml").is_file()
    assert dict(ds.sizes) == {"simulation.t_end": 2} and ds["simulation.t_end"].dtype == np.int64
    for t_end in (1, 2):
        _, overrides, stored = run_file(ds.path.sel({"simulation.t_end": t_end}).item())
        assert overrides == {"simulation.t_end": str(t_end)}
        assert ds.final_norm.sel({"simulation.t_end": t_end}).item() == stored["final_norm"]


def test_bad_input_is_the_command_lines_one_line(cli, grid, tmp_path):
    scenario, _, _ = grid
    # A misspelt swept parameter: the batch is refused before anything runs, with the CLI's line.
    bad = tmp_path / "bad.yaml"
    bad.write_text(GRID_SCENARIO.replace("pde.parameters.a:", "pde.parameters.aa:"))
    cli_line = subprocess.run([cli, "batch", str(bad), "-o", str(tmp_path / "bad")], capture_output=True,
                              text=True).stderr.strip().split("\n")[-1]
    with pytest.raises(pdeode.InputError) as refused:
        pdeode.batch(bad, tmp_path / "bad")
    assert "pde.parameters.aa" in str(refused.value) and "unknown parameter" in str(refused.value)
    assert cli_line == "pdeode: error: " + str(refused.value)
    with pytest.raises(pdeode.InputError, match="pde.parameters.a"):
        pdeode.batch(scenario, tmp_path / "set", overrides={"pde.parameters.a": 2})  # a swept key
    with pytest.raises(pdeode.InputError, match=r"jobs = 0: expected an integer in \[1, 1024\]"):
        pdeode.batch(scenario, tmp_path / "jobs", jobs=0)
    with pytest.raises(pdeode.InputError, match="no such batch folder"):
        pdeode.open_batch(tmp_path / "nowhere")
    (tmp_path / "empty").mkdir()
    with pytest.raises(pdeode.InputError, match="no batch index"):
        pdeode.open_batch(tmp_path / "empty")
    with pytest.raises(TypeError, match="sweep"):
        pdeode.batch(42, tmp_path / "type")
