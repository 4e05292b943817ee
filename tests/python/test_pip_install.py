"""`pip install <source tree>` into a virtual environment gives a self-contained package.

The venv is made from this test's interpreter (Debian's) with --system-site-packages and used as a
user uses it: its `bin/python` (not a name Debian's python3 packages know), its bin first on PATH,
no PYTHONPATH, from a folder outside the source tree. The wheel is built from the build tree this
test runs in (PDEODE_BUILD_TREE, set by ctest), passed as `--config-settings=build-dir=...`, so
nothing is recompiled. The installed package must be the venv's copy with its own libpdeode and
built-in plugins (none loaded from the build tree), and every example in examples/ must run with
the venv's interpreter, found through its `#!/usr/bin/env python3` shebang on that PATH.

--no-deps: Debian's python3-h5py registers itself as the distribution `h5py._debian_h5py_serial`,
so pip's resolver finds no `h5py` for pdeode's (or h5netcdf's) requirement; the imports themselves
find Debian's packages, which the examples exercise.
"""
import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ["PDEODE_SOURCE_DIR"])
BUILD_TREE = pathlib.Path(os.environ["PDEODE_BUILD_TREE"])
BUILD_PLUGIN_DIR = pathlib.Path(os.environ["PDEODE_BUILD_PLUGIN_DIR"])  # the build tree's built-in plugins
# Arguments an example needs besides `-o FILE`; any other example runs with `-o FILE` alone.
EXAMPLE_ARGUMENTS = {"paper_figure.py": ["2"]}
EXAMPLES = sorted(path.name for path in (SOURCE_DIR / "examples").glob("*.py"))


def run(command, env, cwd):
    result = subprocess.run([str(part) for part in command], env=env, cwd=cwd, capture_output=True, text=True,
                            timeout=240)
    assert result.returncode == 0, f"{command} failed:\n{result.stdout}\n{result.stderr}"
    return result.stdout


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    """(venv folder, environment with its bin first on PATH, a working folder outside the tree)."""
    root = tmp_path_factory.mktemp("pip_install")
    folder = root / "venv"
    work = root / "work"
    work.mkdir()
    env = {key: value for key, value in os.environ.items()
           if not key.startswith("PDEODE_") and key != "PYTHONPATH"}
    env["PATH"] = f"{folder / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    run([sys.executable, "-m", "venv", "--system-site-packages", folder], env, work)
    run([folder / "bin" / "python", "-m", "pip", "install", "--no-index", "--no-deps", "--disable-pip-version-check",
         f"--config-settings=build-dir={BUILD_TREE}", SOURCE_DIR], env, work)
    return folder, env, work


def in_venv(venv, code):
    folder, env, work = venv
    return run([folder / "bin" / "python", "-c", code], env, work)


def test_the_package_and_libpdeode_are_the_venvs(venv):
    folder = venv[0].resolve()
    out = in_venv(venv, "import pdeode\n"
                        "print(pdeode.__file__)\n"
                        "print('\\n'.join(sorted({line.split()[-1] for line in open('/proc/self/maps')\n"
                        "                         if 'libpdeode' in line or '_pdeode' in line})))")
    paths = [pathlib.Path(line).resolve() for line in out.split()]
    assert folder in paths[0].parents and "site-packages" in paths[0].parts, f"{paths[0]} is not the venv's"
    loaded = paths[1:]
    assert any(path.name.startswith("libpdeode.so") for path in loaded), out
    assert any(path.name.startswith("_pdeode.") for path in loaded), out
    for path in loaded:
        assert folder in path.parents, f"{path} was loaded from outside the venv"


def test_built_in_plugins_come_from_the_package(venv):
    folder = venv[0].resolve()
    out = in_venv(venv, "import pdeode\n"
                        "for p in pdeode.plugins(): print(p.name, p.file)")
    found = dict(line.split(" ", 1) for line in out.splitlines())
    built = {path.stem for path in BUILD_PLUGIN_DIR.glob("*.so")}
    assert built and set(found) == built
    for name, file in found.items():
        assert folder in pathlib.Path(file).resolve().parents, f"plugin {name} from {file}, outside the venv"


def test_the_shebangs_python3_is_the_venvs(venv):
    folder, env, work = venv
    out = run(["/usr/bin/env", "python3", "-c", "import sys, pdeode; print(sys.prefix); print(pdeode.__file__)"],
              env, work)
    prefix, package = (pathlib.Path(line).resolve() for line in out.split())
    assert prefix == folder.resolve() and folder.resolve() in package.parents, out


@pytest.mark.parametrize("example", EXAMPLES)
def test_example_runs_with_the_venvs_interpreter(venv, example):
    _, env, work = venv
    output = work / f"{pathlib.Path(example).stem}.png"
    # What the shebang `#!/usr/bin/env python3` does (the files need not be executable).
    run(["/usr/bin/env", "python3", SOURCE_DIR / "examples" / example, "-o", output,
         *EXAMPLE_ARGUMENTS.get(example, [])], env, work)
    assert output.read_bytes().startswith(b"\x89PNG")
