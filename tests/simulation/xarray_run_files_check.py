#!/usr/bin/env python3
"""Run files open in xarray (h5netcdf) with real coordinates, say what they hold, and plot.

Usage: xarray_run_files_check.py PDEODE SOURCE_DIR WORK_DIR

For runs that together write every kind of trajectory dataset (output feedback with its
controller state, an observer with w_hat and error, the Remark 3.8 filter input, the damped
wave's two profiles, an open loop, thinned profiles, no profiles):
  - xr.open_dataset(f, group="trajectory") has the coordinate t (1-D, the output times) and an
    integer index coordinate on axis 1 of every dataset, and its values are h5py's;
  - group="trajectory/z" has coordinates t (= t[::every]) and x (= /grid/x);
  - every trajectory dataset has a `long_name` and no `units` (a signal's unit is the model's),
    t has units "s" and x the plugin's length unit "m"; every string attribute of the file is a
    variable-length string (h5py gives str, not bytes; the dimension-scale markers
    CLASS and NAME are fixed-length by that standard); the root says layout_version 2;
  - tools/plot.py draws them.
"""
import os
import subprocess
import sys

import h5py
import numpy as np
import xarray as xr

CLI, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def run(name, scenario, sets):
    path = os.path.join(WORK, name + ".h5")
    command = [CLI, "run", os.path.join(SOURCE, "scenarios", scenario), "-o", path, "--force"]
    for assignment in sets:
        command += ["--set", assignment]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{name}: pdeode run failed:\n{result.stderr}")
    return path


def string_attributes_of(obj, where, found):
    for key, value in obj.attrs.items():
        found.append((f"{where}@{key}", value))
    if isinstance(obj, h5py.Group):
        for key, child in obj.items():
            string_attributes_of(child, f"{where}/{key}", found)


def check_file(name, path, expect_variables, expect_profiles, every=1):
    with h5py.File(path, "r") as raw:
        check(raw.attrs["layout_version"] == 2, f"{name}: layout_version {raw.attrs.get('layout_version')}")
        attributes = []
        string_attributes_of(raw, "", attributes)
        for where, value in attributes:
            # CLASS and NAME are the HDF5 dimension-scale standard's own (fixed-length) markers.
            if where.endswith("@CLASS") or where.endswith("@NAME"):
                continue
            check(not isinstance(value, (bytes, np.bytes_)), f"{name}: {where} is a fixed-length string")
        t_raw = raw["trajectory/t"][:]
        check(t_raw.ndim == 1, f"{name}: /trajectory/t has shape {t_raw.shape}")
        grid_x = raw["grid/x"][:]
        raw_values = {key: raw["trajectory"][key][:] for key in expect_variables}
        raw_profiles = {key: raw["trajectory/z"][key][:] for key in expect_profiles}

    trajectory = xr.open_dataset(path, engine="h5netcdf", group="trajectory")
    check("t" in trajectory.coords, f"{name}: no coordinate t")
    check(np.array_equal(trajectory["t"].values, t_raw), f"{name}: t differs from h5py's")
    check(set(trajectory.data_vars) == set(expect_variables),
          f"{name}: variables {sorted(trajectory.data_vars)}, expected {sorted(expect_variables)}")
    for key in expect_variables:
        if key not in trajectory:
            continue
        variable = trajectory[key]
        check(variable.dims[0] == "t", f"{name}: {key} has dims {variable.dims}")
        index = variable.dims[1]
        check(index in trajectory.coords and np.array_equal(trajectory[index].values, np.arange(variable.shape[1])),
              f"{name}: {key}'s axis 1 has no index coordinate 0..{variable.shape[1] - 1}")
        check(np.array_equal(variable.values, raw_values[key]), f"{name}: {key} differs from h5py's")
        check("units" not in variable.attrs and variable.attrs.get("long_name"),
              f"{name}: {key} attributes {dict(variable.attrs)}")
    check(trajectory["t"].attrs.get("long_name") == "time" and trajectory["t"].attrs.get("units") == "s",
          f"{name}: t attributes {dict(trajectory['t'].attrs)}")

    if expect_profiles:
        profiles = xr.open_dataset(path, engine="h5netcdf", group="trajectory/z")
        check(set(profiles.coords) == {"t", "x"}, f"{name}: profile coordinates {sorted(profiles.coords)}")
        check(np.array_equal(profiles["t"].values, t_raw[::every]), f"{name}: z/t is not t[::{every}]")
        check(np.array_equal(profiles["x"].values, grid_x), f"{name}: z/x is not /grid/x")
        check(profiles["x"].attrs.get("units") == "m" and profiles["t"].attrs.get("units") == "s",
              f"{name}: z/x, z/t units {profiles['x'].attrs.get('units')}, {profiles['t'].attrs.get('units')}")
        for key in expect_profiles:
            check(profiles[key].dims == ("t", "x"), f"{name}: {key} has dims {profiles[key].dims}")
            check(np.array_equal(profiles[key].values, raw_profiles[key]), f"{name}: profile {key} differs")
            check(profiles[key].attrs.get("every") == every, f"{name}: {key} every {profiles[key].attrs.get('every')}")
    else:
        with h5py.File(path, "r") as raw:
            check("z" not in raw["trajectory"], f"{name}: profiles stored although none were asked for")
    # The root opens too (attributes only) and gives the run's status.
    root = xr.open_dataset(path, engine="h5netcdf")
    check(root.attrs.get("status") == "complete", f"{name}: root status {root.attrs.get('status')}")


small = ["pde.resolution=20", "simulation.t_end=2"]
check_file("output_feedback", run("output_feedback", "natarajan_ex51.yaml", small), ["w", "u", "y", "controller"], ["z"])
check_file("observer_wave", run("observer_wave", "natarajan_ex52.yaml", small),
           ["w", "u", "y", "w_hat", "error"], ["displacement", "velocity"])
check_file("filter", run("filter", "compare_heat_dirichlet.yaml", small), ["w", "u", "y", "filter_input"], ["z"])
check_file("open_loop", run("open_loop", "natarajan_ex51.yaml", small + ["simulation.loop=open"]), ["w", "u", "y"], ["z"])
check_file("thinned", run("thinned", "natarajan_ex52.yaml", small + ["storage.profiles.every=3", "storage.profiles.nodes=6"]),
           ["w", "u", "y", "w_hat", "error"], ["displacement", "velocity"], every=3)
check_file("no_profiles", run("no_profiles", "natarajan_ex51.yaml", small + ["storage.profiles.nodes=none"]),
           ["w", "u", "y", "controller"], [])

# The plot script that `tools/run_example.sh` uses reads the same files (profiles beside their axes).
for name in ["output_feedback", "thinned", "no_profiles"]:
    png = os.path.join(WORK, name + ".png")
    if os.path.exists(png):
        os.remove(png)
    result = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "plot.py"), os.path.join(WORK, name + ".h5"),
                             "-o", png], capture_output=True, text=True)
    check(result.returncode == 0 and os.path.getsize(png) > 10000, f"{name}: plot.py failed:\n{result.stderr}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("every run file opens in xarray with coordinates t (and t, x for the profiles)")
