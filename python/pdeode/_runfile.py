"""Run files (docs/hdf5-layout.md, layout 2) as xarray Datasets, and the `ds.pdeode` accessor."""
import json
import os
import signal

import h5py
import numpy as np
import xarray as xr

from ._convert import path_text
from ._pdeode import InputError, IoError


# Components of the small signals are named (w1, w2, ...; u1, ...; y1, ...) so that a selection or
# a legend says which; the PDE's and the controller's long state vectors keep their indices.
_COMPONENT_NAMES = {"state": "w", "input": "u", "output": "y", "plant_input": "u"}


def _complex_as_pair(value):
    if isinstance(value, complex):
        return {"__complex__": [value.real, value.imag]}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, "__dataclass_fields__"):  # a pdeode.Verification
        return {name: getattr(value, name) for name in value.__dataclass_fields__}
    raise TypeError(f"{type(value).__name__} is not stored in a run's attributes")


def _pair_as_complex(entry):
    return complex(*entry["__complex__"]) if set(entry) == {"__complex__"} else entry


def attribute_text(value):
    """A dict as the JSON text a netCDF attribute can hold (complex numbers as {"__complex__": [re, im]})."""
    return json.dumps(value, default=_complex_as_pair)


def attribute_dict(text, name):
    if isinstance(text, dict):
        return text
    if not isinstance(text, str):
        raise KeyError(f"this Dataset has no pdeode {name} (it was not made by pdeode.run or pdeode.open_run)")
    return json.loads(text, object_hook=_pair_as_complex)


@xr.register_dataset_accessor("pdeode")
class RunAccessor:
    """`ds.pdeode.metrics` and `ds.pdeode.summary`: the dicts a run's attributes hold as JSON text
    (netCDF attributes hold no dicts), so they survive `ds.to_netcdf()` and `xr.open_dataset()`."""

    def __init__(self, dataset):
        self._dataset = dataset

    @property
    def metrics(self):
        """The run's /metrics (docs/metrics.md) as a dict."""
        return attribute_dict(self._dataset.attrs.get("metrics"), "metrics")

    @property
    def summary(self):
        """What pdeode.run reported: integrator statistics, the verification (a pdeode.Verification),
        metrics and timings."""
        summary = attribute_dict(self._dataset.attrs.get("summary"), "summary")
        if isinstance(summary.get("verification"), dict):
            from . import _verification  # pdeode/__init__.py imports this module first
            summary["verification"] = _verification(summary["verification"])
        return summary


def _read_scalars(group):
    return {key: group[key][()].item() for key in group if group[key].shape == ()}


def _string(value):
    return value.decode() if isinstance(value, bytes) else value


def _reading_crashes(path):
    """Byte damage can make libhdf5 itself crash (a segmentation fault in its global heap, reading a
    string attribute), which would take the interpreter down: a forked child reads every attribute
    and the first and last element of every dataset first. The signal's name if it died, else ""."""
    if not hasattr(os, "fork"):
        return ""
    child = os.fork()
    if child == 0:
        try:
            with h5py.File(path, "r") as probe:
                def visit(_name, item):
                    for key in item.attrs:
                        item.attrs[key]
                    if isinstance(item, h5py.Dataset) and item.size:
                        item[(0,) * item.ndim]
                        item[tuple(n - 1 for n in item.shape)]
                visit("/", probe)
                probe.visititems(visit)
        except BaseException:  # Python-level errors are the real read's to report
            pass
        os._exit(0)
    _, status = os.waitpid(child, 0)
    if os.WIFSIGNALED(status):
        return signal.Signals(os.WTERMSIG(status)).name
    # The child ends with 0 whatever the read raised; another status is a crash that a sanitizer's
    # runtime turned into an exit.
    code = os.waitstatus_to_exitcode(status)
    return f"exit status {code}" if code != 0 else ""


def open_run(path):
    """The run file at `path` as an xarray.Dataset, loaded into memory (the file is closed).

    Coordinates: t (the output times, units "s" or the scenario's simulation.time_unit), x (the
    stored profile nodes, in the plugin's length unit), the named components state = w1, w2, ...,
    input = u1, ..., output = y1, ..., the integer indices of controller_state and the other long
    vectors, and t_profile when the profiles are stored at
    every k-th output only (storage.profiles.every = k > 1).
    Variables: w, u, y (and w_hat, error, controller, filter_input where the run has them) on
    (t, ...); each PDE profile (z, or displacement and velocity, ...) on (t or t_profile, x), a
    plate's on (t or t_profile, profile_y, x): its axis y is renamed, y is the measured output.
    Attributes (all netCDF-safe, so `to_netcdf` writes them): the file's root attributes (status,
    scenario_yaml, plugin, integrator, ...), `verification` (the verdict) and `metrics` (/metrics
    as JSON text; `ds.pdeode.metrics` gives the dict).
    """
    path = path_text(path, "open_run")
    if not os.path.isfile(path):
        raise InputError(f"open_run: {path}: no such file" if not os.path.exists(path)
                         else f"open_run: {path}: not a file")
    crash = _reading_crashes(path)
    if crash:
        raise IoError(f"open_run: {path}: damaged run file: reading its metadata crashed libhdf5 ({crash}) in a "
                      "child process; run the scenario again")
    try:
        raw = h5py.File(path, "r")
    except OSError as error:
        raise IoError(f"open_run: {path}: not an HDF5 file, or it cannot be read ({str(error).splitlines()[0]})") from None
    try:
        status = _string(raw.attrs.get("status", "?"))
    except (OSError, RuntimeError, KeyError, ValueError):
        status = "unreadable"
    try:
        return _read_run(raw, path)
    except (InputError, IoError):
        raise
    except Exception as error:  # noqa: BLE001 -- whatever h5py, h5netcdf or xarray raise on it
        # A full disk or a killed writer leaves metadata that points past the end of the file;
        # byte damage makes the readers fail in any of their ways.
        raise IoError(f"open_run: {path}: damaged or incomplete run file (status '{status}'; "
                      f"{str(error).splitlines()[0]}); run the scenario again") from None


def _read_run(raw, path):
    with raw:
        layout = int(raw.attrs.get("layout_version", 1))
        if layout < 2:
            raise InputError(f"{path}: run-file layout {layout}; pdeode.open_run reads layout 2 and later "
                             "(run the scenario again with this pdeode)")
        if "trajectory" not in raw:
            raise InputError(f"{path}: no /trajectory group (a design-only file from `pdeode design -o`?)")
        attributes = {key: _string(value) for key, value in raw.attrs.items()}
        metrics = _read_scalars(raw["metrics"]) if "metrics" in raw else None
        verdict = _string(raw["verification"].attrs["verdict"]) if "verification" in raw else None
        has_profiles = "z" in raw["trajectory"] and "t" in raw["trajectory/z"]
        if has_profiles:
            profile_times = raw["trajectory/z/t"][:]
            times = raw["trajectory/t"][:]
    trajectory = xr.open_dataset(path, engine="h5netcdf", group="trajectory").load()
    trajectory.close()
    parts = [trajectory]
    if has_profiles:
        profiles = xr.open_dataset(path, engine="h5netcdf", group="trajectory/z").load()
        profiles.close()
        if not (profile_times.shape == times.shape and np.array_equal(profile_times, times)):
            profiles = profiles.rename({"t": "t_profile"})
        # A profile or a plate's axis y named like a trajectory variable (the output y) gets a prefix.
        clashes = [name for name in profiles.variables if name in trajectory.variables and name != "t"]
        profiles = profiles.rename({name: "profile_" + name for name in clashes})
        parts.append(profiles)
    # "override" keeps each variable's own attributes (units, long_name); the dataset's are the file's.
    dataset = xr.merge(parts, combine_attrs="override")
    dataset.attrs.clear()
    dataset.attrs.update(attributes)
    if metrics is not None:
        dataset.attrs["metrics"] = attribute_text(metrics)
    for dimension, symbol in _COMPONENT_NAMES.items():
        if dimension in dataset.dims:
            long_name = dataset[dimension].attrs.get("long_name", dimension)
            dataset = dataset.assign_coords({dimension: [f"{symbol}{i + 1}" for i in range(dataset.sizes[dimension])]})
            dataset[dimension].attrs["long_name"] = long_name.replace(" index (from 0)", "")
    if verdict is not None:
        dataset.attrs["verification"] = verdict
    return dataset
