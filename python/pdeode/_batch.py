"""Batches (docs/batch.md) from Python: run one with the `pdeode batch` command and read its index
(DIR/index.h5, docs/hdf5-layout.md "Batch index") as one xarray.Dataset."""
import json
import os
import shutil
import subprocess
import sys
import threading

import h5py
import numpy as np
import xarray as xr

from ._convert import is_path, override_list, path_text, scenario_text, whole_number
from ._pdeode import Error, InputError, IoError
from ._runfile import _reading_crashes

INDEX_LAYOUT = 2  # the index layout this module reads (framework/include/pdeode/batch/summary.h)
_TEXT_COLUMNS = ("run_id", "status", "message", "verification")


def _lines(text):
    return [line for line in str(text).split("\n") if line]


def _index_path(directory):
    """(folder, index file) of a batch folder, or of its index.h5 given directly."""
    path = path_text(directory, "open_batch")
    if os.path.isfile(path):
        return os.path.dirname(path) or ".", path
    if not os.path.isdir(path):
        raise InputError(f"open_batch: {path}: no such batch folder")
    index = os.path.join(path, "index.h5")
    if not os.path.isfile(index):
        raise InputError(f"open_batch: {index}: no batch index (the batch has not finished; "
                         "running the same 'pdeode batch' command again finishes it and writes one)")
    return path, index


def _read_index(index):
    """The index's root attributes and columns: {name: (numpy array, attributes)}."""
    crash = _reading_crashes(index)
    if crash:
        raise IoError(f"{index}: reading it crashed libhdf5 ({crash}): the file is damaged")
    try:
        with h5py.File(index, "r") as f:
            attrs = {key: (value.decode() if isinstance(value, bytes) else value) for key, value in f.attrs.items()}
            layout = int(attrs.get("layout_version", 1))
            if layout != INDEX_LAYOUT:
                raise InputError(f"{index}: batch index layout {layout}; open_batch reads layout {INDEX_LAYOUT} "
                                 "(running the same 'pdeode batch' command again rewrites it)")
            columns = {}
            for name, item in f.items():
                if not isinstance(item, h5py.Dataset):
                    continue
                data = item.asstr()[()] if h5py.check_string_dtype(item.dtype) else item[()]
                columns[name] = (np.asarray(data), {key: value for key, value in item.attrs.items()
                                                    if key not in ("DIMENSION_LIST", "REFERENCE_LIST", "CLASS",
                                                                   "NAME")})
    except OSError as error:
        raise IoError(f"{index}: not a readable HDF5 file ({error})") from None
    return attrs, columns


def _grid(key_columns):
    """For a sweep that is a complete grid of its keys' distinct values, each value once: the
    coordinates of every key (in order of first appearance: the sweep's order) and the flat
    position of each run in that grid. None for anything else (a zip sweep, two values that are
    equal as numbers such as 1 and 1.0, a NaN value)."""
    if not key_columns:
        return None
    axes, positions = [], []
    for column in key_columns:
        seen = {}
        index = [seen.setdefault(value.item() if hasattr(value, "item") else value, len(seen)) for value in column]
        axes.append(list(seen))
        positions.append(index)
    sizes = tuple(len(axis) for axis in axes)
    if int(np.prod(sizes)) != len(key_columns[0]):
        return None
    flat = np.ravel_multi_index(tuple(np.asarray(p) for p in positions), sizes)
    if len(np.unique(flat)) != len(flat):
        return None
    return axes, sizes, flat


def open_batch(directory):
    """A batch's summary (DIR/index.h5) as one xarray.Dataset, loaded into memory.

    A grid sweep (`mode: grid`, every combination) gets the swept keys as dimensions, named by
    their key paths, with their values as coordinates: ds.sel({"pde.parameters.a": 1.5}). A zip
    sweep, and a grid whose values do not form a complete grid (1 and 1.0, equal as numbers),
    get one dimension `run` with the swept keys as coordinates on it: its runs are not the cells
    of a grid, and a grid of them would be mostly empty.
    Variables: every metric (float64, NaN for a run that has none: failed, missing), `status`,
    `message` (why it failed), `verification`, `run_id`, `path` (the run's file) and `run` (the
    row of summary.csv). Numeric swept values are numbers, others their canonical YAML text.
    Attributes: the index's (scenario_file, sweep_mode, runs, complete, failed, ...) and `directory`.
    """
    folder, index = _index_path(directory)
    attrs, columns = _read_index(index)
    keys = _lines(attrs.get("swept_keys", ""))
    metrics = _lines(attrs.get("metric_names", ""))
    missing = [name for name in ["run", "file", *_TEXT_COLUMNS, *keys, *metrics] if name not in columns]
    if missing:
        raise InputError(f"{index}: not a pdeode batch index (no column {missing[0]!r})")
    paths = np.array([os.path.join(folder, name) for name in columns["file"][0]], dtype=object)
    variables = {name: columns[name] for name in [*metrics, *_TEXT_COLUMNS]}
    variables["path"] = (paths, {"long_name": "the run's file"})
    variables["run"] = columns["run"]
    grid = _grid([columns[key][0] for key in keys]) if attrs.get("sweep_mode") == "grid" else None
    if grid is None:
        coords = {"run": columns["run"][0]}
        coords.update({key: ("run", *columns[key]) for key in keys})
        data = {name: ("run", *value) for name, value in variables.items() if name != "run"}
        dataset = xr.Dataset(data, coords=coords)
        dataset["run"].attrs.update(columns["run"][1])
    else:
        axes, sizes, flat = grid
        coords = {key: (key, np.asarray(axis, dtype=columns[key][0].dtype), columns[key][1])
                  for key, axis in zip(keys, axes)}
        data = {}
        for name, (values, value_attrs) in variables.items():
            cells = np.empty(len(values), dtype=values.dtype)
            cells[flat] = values
            data[name] = (tuple(keys), cells.reshape(sizes), value_attrs)
        dataset = xr.Dataset(data, coords=coords)
    dataset.attrs.update({key: value for key, value in attrs.items()})
    dataset.attrs["directory"] = folder
    return dataset


# ----------------------------------------------------------------------------------------------
# Running a batch


def _find_cli():
    """The `pdeode` command: $PDEODE_CLI, else the one of this module's build or install (a
    bin/pdeode above the package: <build>/bin beside <build>/python, <prefix>/bin above
    <prefix>/lib/python3.X/dist-packages), else the first on PATH."""
    configured = os.environ.get("PDEODE_CLI")
    if configured:
        if not (os.path.isfile(configured) and os.access(configured, os.X_OK)):
            raise IoError(f"PDEODE_CLI={configured}: not an executable file")
        return configured
    folder = os.path.dirname(os.path.abspath(__file__))
    for _ in range(6):
        folder = os.path.dirname(folder)
        candidate = os.path.join(folder, "bin", "pdeode")
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    found = shutil.which("pdeode")
    if found is None:
        raise IoError("batch: cannot find the pdeode command (not beside this module, not on PATH); "
                      "set PDEODE_CLI to its path")
    return found


def _error_line(stderr_lines):
    """The command's one-line error, without its `pdeode: error: ` prefix."""
    for line in reversed(stderr_lines):
        if line.startswith("pdeode: error: "):
            return line[len("pdeode: error: "):]
    return next((line for line in reversed(stderr_lines) if line.strip()), "(no message)")


def batch(sweep, output_dir, jobs=1, overrides=None, force=False, strict=False):
    """Runs every run of a scenario's `sweep` section with `pdeode batch` and returns
    open_batch(output_dir).

    sweep: a scenario file with a `sweep` section, or a dict of one (written to
    output_dir/scenario.yaml, so that its errors name a line and the folder keeps what it ran).
    jobs: runs at a time (worker processes). overrides: {key.path: value} or ["key.path=value"],
    `--set` on every run (not a swept key). force: redo complete runs too. strict: fail runs whose
    design misses its verification. As on the command line, the complete runs of an earlier call
    into the same folder are kept. Progress goes to stderr. Runs that fail do not raise (their
    status says why); bad input raises pdeode.InputError with the command's one-line message.
    """
    folder = path_text(output_dir, "batch: output_dir")
    checked_jobs = whole_number(jobs, "batch: jobs", 1, 1024)
    if checked_jobs is None:
        raise InputError(f"batch: jobs = {jobs!r}: expected an integer in [1, 1024]")
    for flag, value in (("force", force), ("strict", strict)):
        if not isinstance(value, bool):
            raise TypeError(f"batch: {flag} must be True or False, not {value!r}")
    assignments = override_list(overrides)
    cli = _find_cli()
    if isinstance(sweep, dict):
        text = scenario_text(sweep)
        try:
            os.makedirs(folder, exist_ok=True)
            scenario = os.path.join(folder, "scenario.yaml")
            with open(scenario, "w", encoding="utf-8") as out:
                out.write(text + "\n")
        except OSError as error:
            raise IoError(f"batch: {folder}: cannot write the scenario ({error.strerror})") from None
    elif is_path(sweep):
        scenario = path_text(sweep, "batch: sweep")
    else:
        raise TypeError(f"batch: sweep: expected a scenario file or a dict, not {type(sweep).__name__}")
    command = [cli, "batch", scenario, "-o", folder, "-j", str(checked_jobs), "--json"]
    for assignment in assignments:
        command += ["--set", assignment]
    command += ["--force"] * force + ["--strict"] * strict
    code, summary, stderr_lines = _run(command)
    if code == 2:
        raise InputError(_error_line(stderr_lines))
    if code not in (0, 1) or summary is None:
        raise Error(f"pdeode batch ended with {'exit status ' + str(code) if code >= 0 else 'signal ' + str(-code)}: "
                    f"{_error_line(stderr_lines)}")
    return open_batch(summary.get("directory", folder))


def _run(command):
    """Runs the command with its stderr passed on line by line (the progress) and kept;
    (exit code, its JSON summary or None, stderr lines). Ctrl-C stops the batch too."""
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, errors="replace")
    stderr_lines = []

    def pass_on():
        for line in process.stderr:
            stderr_lines.append(line.rstrip("\n"))
            sys.stderr.write(line)
        sys.stderr.flush()

    # stdout is read here while a thread reads stderr: either pipe filling up would block the batch.
    reader = threading.Thread(target=pass_on, daemon=True)
    reader.start()
    try:
        output = process.stdout.read()
        code = process.wait()
    except BaseException:
        process.terminate()  # the batch ends its worker processes with it (docs/batch.md)
        process.wait()
        raise
    finally:
        reader.join()
    try:
        summary = json.loads(output) if output.strip() else None
    except ValueError:
        summary = None
    return code, summary, stderr_lines
