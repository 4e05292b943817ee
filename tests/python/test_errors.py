"""Errors reach Python as pdeode exceptions with the command line's own one-line message; bad
input is a ValueError (pdeode.InputError), and nothing is written for a refused run."""
import os
import subprocess
import sys

import pytest

import pdeode


def cli_error(cli, *arguments):
    result = subprocess.run([cli, *arguments], capture_output=True, text=True)
    assert result.returncode == 2, result
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("pdeode: error: ")
    return line[len("pdeode: error: "):]


@pytest.mark.parametrize("key, value", [
    ("pde.resolution", "1"),
    ("design.controller.poles", "[1, -1, -2]"),
    ("simulation.t_end", "-3"),
    ("no_such_section.x", "1"),
    ("pde.parameters.free_end_bc", "sideways"),
])
def test_same_message_as_the_command_line(cli, scenario, key, value):
    expected = cli_error(cli, "design", scenario("natarajan_ex51"), "--set", f"{key}={value}")
    with pytest.raises(pdeode.InputError) as raised:
        pdeode.design(scenario("natarajan_ex51"), overrides=[f"{key}={value}"])
    # The same line, naming the override as Python passes it.
    assert str(raised.value) == expected.replace("--set ", "override ")
    assert isinstance(raised.value, ValueError) and isinstance(raised.value, pdeode.Error)


def test_missing_file(scenario):
    with pytest.raises(pdeode.InputError, match="no_such.yaml"):
        pdeode.load_scenario("no_such.yaml")


def test_exception_hierarchy():
    assert issubclass(pdeode.InputError, ValueError)
    assert issubclass(pdeode.DesignError, pdeode.Error)
    assert issubclass(pdeode.IntegrationError, RuntimeError)
    assert issubclass(pdeode.IoError, OSError)
    assert pdeode.InputError.__module__ == "pdeode"


def test_design_error_for_an_uncovered_configuration(cli, scenario):
    expected = cli_error(cli, "design", scenario("galloping_cable"), "--set", "design.method=backstepping")
    with pytest.raises(pdeode.DesignError) as raised:
        pdeode.design(scenario("galloping_cable"), overrides={"design.method": "backstepping"})
    assert str(raised.value) == expected


def test_refused_run_writes_nothing(scenario, tmp_path):
    path = tmp_path / "refused.h5"
    with pytest.raises(pdeode.InputError):
        pdeode.run(scenario("natarajan_ex51"), output=path, overrides={"simulation.dt_output": 0})
    assert not path.exists()


def test_bad_argument_types(scenario):
    with pytest.raises(TypeError, match="load_scenario"):
        pdeode.load_scenario(42)
    with pytest.raises(TypeError, match="key.path=value"):
        pdeode.load_scenario(scenario("natarajan_ex51"), overrides=[("pde.resolution", 3)])


def test_a_design_is_read_only_and_drives_its_own_scenario(scenario):
    d = pdeode.design(scenario("natarajan_ex51"), overrides={"pde.resolution": 30, "simulation.t_end": 1})
    with pytest.raises(AttributeError, match="read-only"):
        d.scenario = pdeode.load_scenario(scenario("natarajan_ex52"))
    with pytest.raises(ValueError):
        d.K[0, 0] = 1.0  # numpy: assignment destination is read-only
    with pytest.raises(pdeode.InputError, match="finished design"):
        pdeode.closed_loop(d, overrides={"simulation.loop": "open"})
    loop = pdeode.closed_loop(d)  # the design's own scenario: Example 5.1 at N = 30
    # [w; z_h] (2 + 31 states) and the controller's copy of it: the scenario at N = 30, not another
    assert loop.blocks["z"] == slice(2, 33) and loop.A.shape[0] == 2 * 33


def test_strict_applies_to_a_given_design(scenario, tmp_path):
    # N = 8 is too coarse for Example 5.1: the loop misses the observer pole -1 (verdict missed).
    d = pdeode.design(scenario("natarajan_ex51"), overrides={"pde.resolution": 8})
    assert not d.verification.ok
    with pytest.raises(pdeode.DesignError, match="misses"):
        pdeode.run(d, strict=True, output=tmp_path / "strict.h5")
    assert not (tmp_path / "strict.h5").exists()


def test_paths_and_files(scenario, tmp_path):
    path = tmp_path / "bytes.h5"
    ds = pdeode.run(scenario("natarajan_ex51"), output=bytes(path), overrides={"pde.resolution": 30,
                                                                               "simulation.t_end": 1})
    assert path.exists() and ds.sizes["t"] == 21
    with pytest.raises(pdeode.InputError, match="force=True"):
        pdeode.run(scenario("natarajan_ex51"), output=path, overrides={"pde.resolution": 30})
    with pytest.raises(pdeode.InputError, match="no such file"):
        pdeode.open_run(tmp_path / "missing.h5")
    text = tmp_path / "text.h5"
    text.write_text("not hdf5")
    with pytest.raises(pdeode.IoError, match="not an HDF5 file"):
        pdeode.open_run(text)
    with pytest.raises(TypeError):
        pdeode.open_run(None)
    with pytest.raises(pdeode.InputError, match="more than 1048576 bytes"):
        pdeode.load_scenario("/dev/zero")


def test_a_run_cut_short_by_a_full_disk_is_reported_not_a_traceback(scenario, tmp_path):
    """A file-size limit (RLIMIT_FSIZE, its signal ignored, so writes fail like on a full disk) leaves
    run files whose metadata points past their end: h5py raises RuntimeError on them. open_run must
    raise pdeode.IoError or InputError and tools/plot.py exit 2 with one line, at every cut."""
    import resource
    import signal
    plot = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "tools", "plot.py")
    for limit in (20_000, 60_000, 160_000):
        path = tmp_path / f"cut{limit}.h5"

        def limited(limit=limit):
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        ran = subprocess.run([os.environ["PDEODE_CLI"], "run", scenario("natarajan_ex51"), "-o", str(path),
                              "--set", "pde.resolution=10", "--set", "simulation.t_end=200"],
                             preexec_fn=limited, capture_output=True, text=True, timeout=120)
        assert ran.returncode == 2 and "File too large" in ran.stderr, ran.stderr
        with pytest.raises((pdeode.IoError, pdeode.InputError)) as caught:
            pdeode.open_run(path)
        assert str(path.name) in str(caught.value)
        drawn = subprocess.run([sys.executable, plot, str(path), "-o", str(tmp_path / "x.png")],
                               capture_output=True, text=True, timeout=120)
        assert drawn.returncode == 2, drawn.stderr
        assert "Traceback" not in drawn.stderr and drawn.stderr.count("\n") == 1, drawn.stderr
        assert "cut short" in drawn.stderr or "damaged or incomplete" in drawn.stderr, drawn.stderr


def test_byte_damage_never_takes_the_interpreter_down(scenario, tmp_path):
    """Three random bytes changed anywhere in a run file, 120 fixed seeds: some make libhdf5 itself
    crash on a string attribute (1 in 40 in our measurements); open_run reads the metadata in a
    forked child first, so each is a Dataset or a pdeode error, never a dead interpreter."""
    import random
    good = tmp_path / "good.h5"
    pdeode.run(scenario("natarajan_ex51"), output=good, overrides={"pde.resolution": 10, "simulation.t_end": 2})
    original = good.read_bytes()
    outcomes = {"read": 0, "refused": 0, "crash caught": 0}
    for seed in range(1, 121):
        damaged = bytearray(original)
        generator = random.Random(seed)
        for _ in range(3):
            damaged[generator.randrange(len(damaged))] = generator.randrange(256)
        path = tmp_path / "damaged.h5"
        path.write_bytes(bytes(damaged))
        try:
            pdeode.open_run(path)
            outcomes["read"] += 1
        except pdeode.Error as error:
            outcomes["crash caught" if "crashed libhdf5" in str(error) else "refused"] += 1
    print(outcomes)
    assert sum(outcomes.values()) == 120


def test_bad_numbers_are_input_errors(scenario):
    rod = pdeode.model("diffusion")
    with pytest.raises(pdeode.InputError, match="pole"):
        rod.transfer_function(0)  # the rod's eigenvalue 0
    with pytest.raises(pdeode.InputError, match="finite"):
        rod.transfer_function(float("nan"))
    for count in (-1, 1.5, "3", 10**9):
        with pytest.raises(pdeode.InputError, match="count"):
            rod.eigenvalues(count)
    for resolution in (10**30, float("nan"), float("inf")):
        with pytest.raises(pdeode.InputError, match="resolution"):
            rod.discretize(resolution)
    for limit in (float("nan"), -1, 0):
        with pytest.raises(pdeode.InputError, match="max_output_gb"):
            pdeode.run(scenario("natarajan_ex51"), max_output_gb=limit)


def test_numpy_and_complex_values_in_dict_scenarios(scenario):
    import numpy as np
    spec = {"plant": {"E": np.array([[0, 1], [-1, 0]]), "F": [0, 1], "G": [[1, 0]], "w0": [1, 1]},
            "pde": {"plugin": "diffusion", "role": "actuator", "resolution": np.int64(40),
                    "parameters": {"input_type": "flux", "free_end_bc": "neumann", "output_type": "value"}},
            "design": {"method": "sylvester", "type": "output", "controller": {"poles": np.array([-0.5, -1, -1.5])},
                       "observer": {"poles": [-1 + 0.5j, -1 - 0.5j, -2]}}}
    d = pdeode.design(spec)
    np.testing.assert_allclose(np.sort_complex(d.achieved_eigs_L), np.sort_complex([-2, -1 - 0.5j, -1 + 0.5j]),
                               atol=1e-9)
    same = pdeode.design(scenario("natarajan_ex51"), overrides={"pde.resolution": 40})
    np.testing.assert_array_equal(d.K, same.K)


def test_nested_overrides_merge_key_by_key_and_a_misspelt_key_gets_the_nearest(scenario):
    nested = pdeode.load_scenario(scenario("natarajan_ex51"), {"pde": {"resolution": 123}, "simulation": {"t_end": 4}})
    dotted = pdeode.load_scenario(scenario("natarajan_ex51"), {"pde.resolution": 123, "simulation.t_end": 4})
    assert nested.overrides == dotted.overrides == ["pde.resolution=123", "simulation.t_end=4"]
    assert nested.resolution == 123 and nested.t_end == 4 and nested.plugin == "diffusion"
    with pytest.raises(pdeode.InputError,
                       match=r"override pde\.resolutoin: unknown key \(did you mean 'resolution'\?\); expected one of"):
        pdeode.load_scenario(scenario("natarajan_ex51"), {"pde": {"resolutoin": 40}})
    with pytest.raises(pdeode.InputError, match=r"unknown parameter \(did you mean 'free_end_bc'\?\)"):
        pdeode.design(scenario("natarajan_ex51"), {"pde": {"parameters": {"free_end_b": "neumann"}}})


@pytest.mark.parametrize("call", [
    lambda path: pdeode.design(path, strict="yes"),
    lambda path: pdeode.load_design(path, strict=1),
    lambda path: pdeode.run(path, force="no"),
])
def test_a_flag_that_is_not_a_bool_is_named_not_a_signature_dump(scenario, call):
    with pytest.raises(TypeError, match=r"must be True or False, not") as raised:
        call(scenario("natarajan_ex51"))
    assert "Invoked with" not in str(raised.value) and "incompatible function arguments" not in str(raised.value)
