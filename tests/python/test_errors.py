"""Errors reach Python as pdeode exceptions with the command line's own one-line message; bad
input is a ValueError (pdeode.InputError), and nothing is written for a refused run."""
import subprocess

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
    assert str(raised.value) == expected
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
