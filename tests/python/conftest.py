"""Shared fixtures of the Python module's tests (run by ctest: tests/python/CMakeLists.txt).

PYTHONPATH points at the build's package (build/<preset>/python); PDEODE_CLI is the build's host,
PDEODE_SOURCE_DIR the source tree (scenarios/)."""
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ["PDEODE_SOURCE_DIR"])


@pytest.fixture(scope="session")
def cli():
    return os.environ["PDEODE_CLI"]


@pytest.fixture(scope="session")
def scenario(source_dir):
    """scenario("natarajan_ex51") -> the path of scenarios/natarajan_ex51.yaml."""
    return lambda name: str(source_dir / "scenarios" / f"{name}.yaml")
