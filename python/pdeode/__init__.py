"""pdeode from Python: PDE-ODE cascades, their Sylvester and backstepping designs, closed-loop runs.

    import pdeode
    d = pdeode.design("scenarios/natarajan_ex51.yaml")     # the paper's Example 5.1
    d.K                                   # numpy array, 1 x 3: [2.522576, -1.360868, -3.272576]
    run = pdeode.run("scenarios/natarajan_ex51.yaml")      # xarray.Dataset: w, u, y, z on t, x
    loop = pdeode.closed_loop(d)          # sparse (A, B, C, D) of the discretised closed loop
    rod = pdeode.model("diffusion", input_type="flux").discretize(100)   # scipy.sparse A, B, C, D

The same pipeline as the `pdeode` command (scenario -> design -> verification -> run file), the
same errors (pdeode.InputError is a ValueError and carries the command line's one-line message).
The whole API is documented in docs/python.md.
"""
from dataclasses import dataclass, field
import math
import numbers
import os
import tempfile

import numpy as np

from . import _pdeode
from ._convert import Replace, is_path, override_list, parameter_texts, path_text, scenario_text, whole_number
from ._pdeode import (DesignError, Error, InputError, IntegrationError, IoError, NumericalError, PluginError,
                      Scenario, __version__)
from ._runfile import attribute_text, open_run
from ._batch import batch, open_batch

__all__ = [
    "Design", "DesignError", "ClosedLoop", "Discretization", "Error", "InputError", "IntegrationError", "IoError",
    "Model", "NumericalError", "Plugin", "PluginError", "Scenario", "StateSpace", "Verification", "__version__", "closed_loop", "replace",
    "batch", "design", "load_design", "load_scenario", "model", "open_batch", "open_run", "plot", "plugins", "run",
    "set_log_level",
]


# ----------------------------------------------------------------------------------------------
# Plugins and scenarios


@dataclass(frozen=True)
class Plugin:
    """A plugin found on the search path (as `pdeode plugins --verbose` lists it)."""
    name: str
    version: str
    file: str
    description: str
    parameters: list  # [{name, type, allowed, default (typed), default_text, unit, doc}, ...]


def set_log_level(level):
    """The level of every pdeode logger (stderr): trace, debug, info, warn (the default), error,
    critical or off, in any case."""
    if not isinstance(level, str):
        raise TypeError(f"set_log_level: expected a level name, not {type(level).__name__}")
    _pdeode.set_log_level(level.strip().lower())


def plugins():
    """The PDE plugins found: the built-in folder next to libpdeode, then PDEODE_PLUGIN_PATH."""
    return [Plugin(name=p["name"], version=p["version"], file=str(p["file"]), description=p["description"],
                   parameters=p["parameters"]) for p in _pdeode._plugins()]


def replace(value):
    """In overrides: `value` (a dict) replaces the subtree at its key whole, as `--set key={...}`
    does, e.g. {"design.controller": pdeode.replace({"lqr": {"Q": q, "R": r}})}; a plain dict
    value is merged into the subtree key by key."""
    return Replace(value)


def load_scenario(source, overrides=None):
    """A checked scenario from a YAML file, a dict (the YAML's structure) or another Scenario.

    overrides: {"key.path": value}, nested dicts {"pde": {"resolution": 400}}, or
    ["key.path=value", ...], applied as `--set` is, e.g.
    {"pde.resolution": 400, "design.controller.poles": [-1, -2, -3]}.
    Raises pdeode.InputError (a ValueError) naming the file, line and key of what is wrong.
    """
    assignments = override_list(overrides)
    if isinstance(source, Scenario):
        return _pdeode._load_scenario_text(source.text, source.source, list(source.overrides) + assignments)
    if isinstance(source, dict):
        return _pdeode._load_scenario_text(scenario_text(source), "<dict>", assignments)
    if is_path(source):
        return _pdeode._load_scenario_file(path_text(source, "load_scenario"), assignments)
    raise TypeError(f"load_scenario: expected a path, a dict or a pdeode.Scenario, not {type(source).__name__}")


def _scenario(source, overrides):
    if isinstance(source, Scenario) and not overrides:
        return source
    return load_scenario(source, overrides)


# ----------------------------------------------------------------------------------------------
# Designs


@dataclass(frozen=True)
class Verification:
    """The design checked on the loop it drives (docs/pipeline.md)."""
    verdict: str                 # "ok" or "missed"
    summary: str
    eigenvalues: np.ndarray      # the decisive eigenvalues computed (complex)
    spectral_abscissa: float
    promised_abscissa: float
    pde_abscissa: float
    pde_part: str
    tolerance: float
    spectrum_method: str
    targets: list                # [{target, what, nearest, distance, met}, ...]
    findings: list
    regulation: list = field(default_factory=list)  # [{omega, norm, relative}]: T(i omega) to e (docs/regulation.md)

    @property
    def ok(self):
        return self.verdict == "ok"

    def __repr__(self):
        return f"<pdeode.Verification {self.summary}>"


def _verification(values):
    if values is None:
        return None
    values = dict(values)
    values["eigenvalues"] = np.asarray(values["eigenvalues"], dtype=complex)  # a list, read back from JSON
    return Verification(**values)


class Design:
    """One design of a scenario and its verification.

    Attributes: method, law, type, role, resolution, design_seconds, warnings, verification, and
    every entry of the method's record under its /design name (docs/hdf5-layout.md), e.g. for the
    Sylvester design K, L, PiB (actuator) or CPi (sensor), E1, eig_E1, margin, achieved_eigs_K;
    `record` holds them all as a dict. Matrices are numpy arrays, eigenvalues complex arrays.
    """

    def __init__(self, scenario, handle):
        info = _pdeode._design_info(handle)
        record = dict(_pdeode._design_record(handle))
        for value in record.values():
            if isinstance(value, np.ndarray):
                value.flags.writeable = False  # the design's gains: editing them would change nothing
        values = {
            "scenario": scenario, "_handle": handle, "method": info["method"], "law": info["law"],
            "type": info["type"], "role": info["role"], "resolution": info["resolution"],
            "design_seconds": info["design_seconds"], "warnings": tuple(info["warnings"]),
            "summary": info["summary"], "verification": _verification(info["verification"]), "record": record,
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"pdeode.Design is read-only ({name!r}): make a new design with other overrides")

    def __getattr__(self, name):
        record = self.__dict__.get("record", {})
        if name in record:
            return record[name]
        raise AttributeError(f"pdeode.Design has no attribute or record entry {name!r} "
                             f"(the record has: {', '.join(record) or 'nothing'})")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.record))

    def __reduce__(self):
        # Pickled as its scenario and the design file `pdeode design -o` writes; unpickling reads
        # the design back (pdeode.load_design: not made again, verified again on its loop).
        with tempfile.TemporaryDirectory(prefix="pdeode-") as folder:
            path = os.path.join(folder, "design.h5")
            _pdeode._write_design(self._handle, path)
            with open(path, "rb") as stored:
                return _unpickle_design, (self.scenario, stored.read())

    def __repr__(self):
        return f"<pdeode.Design {self.method}: {self.law}>"

    def __str__(self):
        verdict = f"\n  verification: {self.verification.summary}" if self.verification else ""
        return self.summary.rstrip("\n") + verdict


def _check_flag(function, name, value):
    if not isinstance(value, bool):
        raise TypeError(f"{function}: {name} must be True or False, not {value!r}")


def _unpickle_design(scenario, data):
    with tempfile.TemporaryDirectory(prefix="pdeode-") as folder:
        path = os.path.join(folder, "design.h5")
        with open(path, "wb") as stored:
            stored.write(data)
        return Design(scenario, _pdeode._design(scenario, False, path))


def design(scenario, overrides=None, strict=False):
    """The design of `scenario` (a path, dict or Scenario) by its `design.method`.

    strict=True raises pdeode.DesignError when the verification finds that the closed loop misses
    the eigenvalues the design promised (as `pdeode design --strict`); otherwise a miss is a
    warning on stderr and `Design.verification.ok` is False.
    """
    _check_flag("design", "strict", strict)
    loaded = _scenario(scenario, overrides)
    return Design(loaded, _pdeode._design(loaded, strict))


def load_design(path, scenario=None, overrides=None, strict=False):
    """The design stored in a run file or a `pdeode design -o` file, read back, not made again.

    scenario: the scenario it is to drive (a path, dict or Scenario); None: the file's own
    (its stored scenario text and overrides). The design must have been made for that
    scenario's plugin, PDE, plant and design section; pdeode.InputError names the first key that
    differs. Everything else (simulation, perturb, storage, w0) may differ. The design is
    verified on the loop it drives, as a new one is.
    """
    _check_flag("load_design", "strict", strict)
    path = path_text(path, "load_design")
    if scenario is None:
        import h5py
        if not os.path.isfile(path):
            raise InputError(f"load_design: {path}: no such file")
        try:
            with h5py.File(path, "r") as raw:
                text = raw.attrs["scenario_yaml"]
                source = raw.attrs.get("scenario_file", path)
                stored_overrides = raw.attrs.get("overrides", "")
        except (OSError, KeyError) as error:
            raise InputError(f"{path}: not a pdeode run or design file ({error})") from None
        assignments = [line for line in str(stored_overrides).split("\n") if line]
        loaded = _pdeode._load_scenario_text(str(text), str(source), assignments + override_list(overrides))
    else:
        loaded = _scenario(scenario, overrides)
    return Design(loaded, _pdeode._design(loaded, strict, path))


# ----------------------------------------------------------------------------------------------
# Runs


def run(scenario, output=None, overrides=None, force=False, strict=False, max_output_gb=4.0, progress=None):
    """Designs, verifies and integrates the closed loop; returns the run as an xarray.Dataset.

    scenario: a path, dict, Scenario, or a Design (its design is reused, not made again).
    output: the HDF5 run file to keep (None: a temporary file, deleted after reading it back);
    an existing file is refused unless force=True. The summary (integrator statistics,
    verification, metrics, timings) is `dataset.pdeode.summary` (a dict; the attribute
    `summary` holds it as JSON text, as `metrics` holds `dataset.pdeode.metrics`).
    progress: None, or a callable progress(t, t_end) called during the integration (at most
    every 0.05 s, and at t_end); an exception it raises stops the run and is raised here.
    Ctrl-C (KeyboardInterrupt) stops the integration too; a kept output file is then marked
    `failed: interrupted ...`, never complete.
    """
    if progress is not None and not callable(progress):
        raise TypeError(f"run: progress must be a callable progress(t, t_end) or None, not {progress!r}")
    prepared = None
    if isinstance(scenario, Design):
        if overrides:
            raise InputError("run: overrides cannot change a finished design; pass the scenario instead")
        prepared, loaded = scenario._handle, None  # the design's own scenario (held by the handle)
    else:
        loaded = _scenario(scenario, overrides)
    if isinstance(max_output_gb, bool) or not isinstance(max_output_gb, (int, float)) \
            or not math.isfinite(max_output_gb) or max_output_gb <= 0:
        raise InputError(f"run: max_output_gb = {max_output_gb!r}: expected a positive number of GB")
    for flag, value in (("force", force), ("strict", strict)):
        _check_flag("run", flag, value)
    max_bytes = float(max_output_gb) * 1e9
    if output is None:
        with tempfile.TemporaryDirectory(prefix="pdeode-") as folder:
            path = os.path.join(folder, "run.h5")
            summary = _run_keeping_partial(loaded, path, False, strict, max_bytes, prepared, progress)
            dataset = open_run(path)
    else:
        path = path_text(output, "run: output")
        if os.path.exists(path) and not force and not os.path.isdir(path):
            raise InputError(f"{path}: output file exists; pass force=True to overwrite it")
        summary = _run_keeping_partial(loaded, path, force, strict, max_bytes, prepared, progress)
        dataset = open_run(path)
    dataset.attrs["summary"] = attribute_text(summary)  # ds.pdeode.summary: the dict (Verification inside)
    return dataset


def _run_keeping_partial(loaded, path, force, strict, max_bytes, prepared, progress=None):
    """_pdeode._run; a failed integration carries what was written before it failed as
    `error.dataset` (the run file's prefix, or None), since a temporary file is deleted."""
    try:
        return _pdeode._run(loaded, path, force, strict, max_bytes, prepared, progress)
    except IntegrationError as error:
        try:
            error.dataset = open_run(path)
        except Exception:  # noqa: BLE001 - nothing readable was written
            error.dataset = None
        raise


def plot(dataset, output=None, **options):
    """The figure tools/plot.py draws of a run, from its Dataset (pdeode.run, pdeode.open_run), as a
    matplotlib Figure; saved to `output` (.png, .pdf, .svg) when given. options: panel, times,
    title, size, font_size, window, log, scale (docs/python.md, docs/figures.md)."""
    from . import figures  # matplotlib is loaded on the first plot, not on `import pdeode`
    try:
        return figures.plot_dataset(dataset, output, **options)
    except figures.BadInput as error:
        raise InputError(str(error)) from None


# ----------------------------------------------------------------------------------------------
# Linear systems: the closed loop and the PDE's discrete view


@dataclass(frozen=True)
class ClosedLoop:
    """The discretised closed loop x' = A x + B d(t), y = C x + D d(t) (scipy.sparse matrices).

    d is the exogenous input: the disturbance added to the control (actuator) or the plant input
    (sensor). `blocks` maps each part of the state (w, z, controller_w, w_hat, ...) to its slice;
    U, U_ex give the control (actuator) or the plant input (sensor): u = U x + U_ex d;
    `plant_states` is the size of w; `error_map` (observers) gives e = w - w_hat = error_map x.
    For python-control: control.ss(*loop.dense()).
    """
    A: object
    B: object
    C: object
    D: object
    U: object
    U_ex: object
    x0: np.ndarray
    blocks: dict
    role: str
    plant_states: int
    error_map: object = None

    def dense(self):
        """(A, B, C, D) as dense numpy arrays."""
        return tuple(m.toarray() for m in (self.A, self.B, self.C, self.D))

    def eigenvalues(self, k=None, near=0.0):
        """The eigenvalues of A by decreasing real part: all of them (k=None; dense, for small
        loops), or the k nearest to `near` (sparse shift-invert ARPACK, any size)."""
        if k is None:
            values = np.linalg.eigvals(self.A.toarray())
        else:
            import scipy.sparse.linalg
            checked = whole_number(k, "eigenvalues", 1, self.A.shape[0] - 2)
            if checked is None:
                raise InputError(f"eigenvalues: k = {k!r}: expected an integer in [1, {self.A.shape[0] - 2}] "
                                 "(ARPACK finds at most n - 2; k=None gives all)")
            if isinstance(near, bool) or not isinstance(near, numbers.Number) or not np.isfinite(near):
                raise InputError(f"eigenvalues: near = {near!r}: expected a finite number")
            values = scipy.sparse.linalg.eigs(self.A.tocsc(), k=checked, sigma=complex(near),
                                              return_eigenvectors=False)
        return values[np.argsort(-values.real, kind="stable")]

    def to_statespace(self):
        """(A, B, C, D) with the control among the outputs, as python-control or MATLAB take them:
        the outputs are the measured y, then u (u = U x + U_ex d); `outputs` names the rows."""
        import scipy.sparse
        outputs = [f"y{i + 1}" for i in range(self.C.shape[0])] + [f"u{i + 1}" for i in range(self.U.shape[0])]
        return StateSpace(self.A, self.B, scipy.sparse.vstack([self.C, self.U]).tocsr(),
                          scipy.sparse.vstack([self.D, self.U_ex]).tocsr(), outputs)

    def frequency_response(self, omega):
        """H(i omega) = C_s (i omega I - A)^-1 B + D_s of to_statespace() for each omega (a number
        or an array): an array of shape omega.shape + (outputs, inputs), by one sparse LU each."""
        import scipy.sparse
        import scipy.sparse.linalg
        omega = np.asarray(omega, dtype=float)
        if not np.isfinite(omega).all():
            raise InputError("frequency_response: omega must be finite")
        system = self.to_statespace()
        identity = scipy.sparse.identity(self.A.shape[0], dtype=complex, format="csc")
        b = system.B.toarray().astype(complex)
        response = np.empty(omega.shape + (system.C.shape[0], system.B.shape[1]), dtype=complex)
        for index in np.ndindex(omega.shape):
            try:
                lu = scipy.sparse.linalg.splu((1j * omega[index] * identity - self.A).tocsc())
            except RuntimeError:  # singular: i omega is an eigenvalue of A
                raise InputError(f"frequency_response: i*{omega[index]:g} is an eigenvalue of A") from None
            response[index] = system.C @ lu.solve(b) + system.D.toarray()
        return response

    def savemat(self, path):
        """The loop in a MATLAB .mat file (scipy.io.savemat; sparse matrices stay sparse): A, B, C,
        D (to_statespace: y then u), U, U_ex, x0 and the block offsets, for ss(A, B, C, D) there."""
        import scipy.io
        system = self.to_statespace()
        blocks = {name: np.array([part.start, part.stop]) for name, part in self.blocks.items()}
        scipy.io.savemat(path_text(path, "savemat"), {
            "A": self.A.tocsc(), "B": self.B.tocsc(), "C": system.C.tocsc(), "D": system.D.tocsc(),
            "U": self.U.tocsc(), "U_ex": self.U_ex.tocsc(), "x0": np.asarray(self.x0).reshape(-1, 1),
            "outputs": np.array(system.outputs, dtype=object), "blocks": blocks}, do_compression=True)


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B d, [y; u] = C x + D d (scipy.sparse); `outputs` names C's rows.
    For python-control: control.ss(A.toarray(), B.toarray(), C.toarray(), D.toarray())."""
    A: object
    B: object
    C: object
    D: object
    outputs: list

    def dense(self):
        return tuple(m.toarray() for m in (self.A, self.B, self.C, self.D))


def closed_loop(scenario, overrides=None):
    """The discretised closed loop of a scenario (a path, dict, Scenario) or of a Design.

    It is the loop `pdeode run` integrates: the plant with the perturbed PDE where the scenario
    has a `perturb:` section, closed by the design's controller or observer (open loop: the cascade).
    """
    if isinstance(scenario, Design):
        if overrides:
            raise InputError("closed_loop: overrides cannot change a finished design; pass the scenario instead")
        loaded, handle = None, scenario._handle  # the design's own scenario (held by the handle)
    else:
        loaded, handle = _scenario(scenario, overrides), None
    loop = _pdeode._closed_loop(loaded, handle)
    blocks = {name: slice(offset, offset + size) for name, offset, size in loop.pop("blocks")}
    return ClosedLoop(blocks=blocks, **loop)


@dataclass(frozen=True)
class Discretization:
    """A PDE model's discrete view: z' = A z + B u, y = C z + D u (scipy.sparse), `nodes` the
    profile points (1-D for an interval; (number of nodes, 2) for a plate, whose `grid` is then
    [x axis, y axis] with x varying fastest in the node order), `gram` the state-space inner
    product, `profiles` {name: nodes x n map} and `profile_inputs` {name: nodes x m map} for
    the profiles that take the input at a node (a Dirichlet input node): the profile is
    profiles[name] @ z + profile_inputs[name] @ u."""
    A: object
    B: object
    C: object
    D: object
    nodes: np.ndarray
    gram: object
    profiles: dict = field(default_factory=dict)
    grid: list = field(default_factory=list)
    profile_inputs: dict = field(default_factory=dict)


class Model:
    """One configured PDE of a plugin (its parameters checked against the plugin's schema)."""

    def __init__(self, plugin, parameters):
        self.plugin = plugin
        self.parameters = dict(parameters)
        self._handle = _pdeode._model(plugin, parameter_texts(parameters))
        self.info = _pdeode._model_info(self._handle)

    def transfer_function(self, s):
        """G(s), a q x m complex numpy array (the exact, not the discretised, transfer function);
        for an array of s, an array of shape s.shape + (q, m). Raises pdeode.InputError at a pole
        (an eigenvalue of the PDE) or a non-finite s."""
        if isinstance(s, bool) or not isinstance(s, numbers.Number):
            points = np.asarray(s)
            if points.dtype == bool or not (np.issubdtype(points.dtype, np.number)) or points.ndim == 0:
                raise InputError(f"transfer_function: s = {s!r}: expected a number or an array of numbers")
            values = [_pdeode._transfer_function(self._handle, complex(point)) for point in points.ravel()]
            q, m = values[0].shape if values else (0, 0)
            return np.array(values, dtype=complex).reshape(points.shape + (q, m))
        return _pdeode._transfer_function(self._handle, complex(s))

    def eigenvalues(self, count):
        """The first `count` eigenvalues of the PDE's generator by decreasing real part, where the
        plugin knows them in closed form (an empty array otherwise)."""
        checked = whole_number(count, "eigenvalues", 0, 100000)
        if checked is None:
            raise InputError(f"eigenvalues: count {count!r}: expected an integer in [0, 100000]")
        return _pdeode._known_eigenvalues(self._handle, checked)

    def unstable_modes(self):
        """The eigenvalues with Re >= 0 that the framework moves into the ODE, as a list of dicts:
        `eigenvalue` (complex; for a pair, the one with Im > 0, its conjugate implied), `pair`,
        `output_coupling` C phi (q complex entries), `input_coupling` <B, psi> (m complex
        entries; their product is the residue of G at the eigenvalue) and `description`."""
        return _pdeode._unstable_modes(self._handle)

    def discretize(self, resolution=None):
        """The discrete view at `resolution` (default: the plugin's)."""
        if resolution is None:
            resolution = self.info["default_resolution"]
        checked = whole_number(resolution, "discretize", 2, 10_000_000)
        if checked is None:
            raise InputError(f"discretize: resolution {resolution!r}: expected an integer in [2, 1e7]")
        return Discretization(**_pdeode._discretize(self._handle, checked))

    def __repr__(self):
        return f"<pdeode.Model {self.plugin} {self.parameters}>"


def model(plugin, parameters=None, **named):
    """A PDE model of `plugin`, e.g. pdeode.model("diffusion", input_type="flux", a=0.5).
    Raises pdeode.InputError naming the parameter for an unknown name or a value out of range."""
    values = dict(parameters or {})
    values.update(named)
    return Model(plugin, values)
