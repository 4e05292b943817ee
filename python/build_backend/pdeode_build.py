"""The PEP 517 build backend of pdeode (pyproject.toml): `pip install .` builds a wheel with CMake.

Written with the standard library only, so pip's isolated build environment needs nothing from a
package index. A wheel is built in three steps (docs/python.md, "Installing into a virtual
environment or another interpreter"):

1. configure a fresh build folder for the interpreter running this backend (Release, no tests,
   no benchmarks), or reuse an existing one: `--config-settings=build-dir=DIR` or
   `PDEODE_BUILD_DIR=DIR` (then only what changed is rebuilt, and its configuration is kept);
2. build the target pdeode_python_wheel (the extension, libpdeode, the built-in plugins) and
   install the component python_wheel into a staging folder: the package pdeode/ with libpdeode in
   pdeode/_libs and the plugins beside it (python/CMakeLists.txt);
3. zip the staging folder with METADATA, WHEEL and RECORD.

Nothing is written into the source tree; a fresh build folder lives under the temporary
directory (TMPDIR) and is removed afterwards.
"""
import base64
import hashlib
import io
import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import tomllib
import zipfile

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
NAME = "pdeode"
WHEEL_TARGET = "pdeode_python_wheel"
WHEEL_COMPONENT = "python_wheel"
# Zip entries get one fixed time, so the same build gives the same wheel.
ZIP_TIME = (1980, 1, 1, 0, 0, 0)


class BuildError(RuntimeError):
    """A build that cannot go on; pip prints the message."""


def _version():
    """The version of project() in the top-level CMakeLists.txt, the project's one version."""
    text = (SOURCE_DIR / "CMakeLists.txt").read_text()
    found = re.search(r"project\(\s*pdeode\s+VERSION\s+([0-9][0-9.]*)", text)
    if not found:
        raise BuildError("pdeode build backend: no `project(pdeode VERSION x.y.z ...)` in CMakeLists.txt")
    return found.group(1)


def _dist_info_name():
    return f"{NAME}-{_version()}.dist-info"


def _metadata():
    """METADATA from pyproject.toml's [project] table (the dependencies are declared there)."""
    project = tomllib.loads((SOURCE_DIR / "pyproject.toml").read_text())["project"]
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {_version()}",
             f"Summary: {project['description']}", f"License: {project['license']['text']}",
             f"Requires-Python: {project['requires-python']}"]
    lines += [f"Requires-Dist: {dependency}" for dependency in project["dependencies"]]
    return "\n".join(lines) + "\n"


def _tag():
    """The wheel tag of the running interpreter: the extension is built for it and no other."""
    interpreter = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = interpreter + sys.abiflags
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{interpreter}-{abi}-{platform}"


def _wheel_file():
    return f"Wheel-Version: 1.0\nGenerator: pdeode_build\nRoot-Is-Purelib: false\nTag: {_tag()}\n"


def _run(command):
    print("pdeode build backend:", " ".join(str(part) for part in command), flush=True)
    result = subprocess.run([str(part) for part in command])
    if result.returncode != 0:
        raise BuildError(f"pdeode build backend: `{command[0]} {command[1]}` failed with exit status "
                         f"{result.returncode}; its output is above")


def _cmake():
    cmake = shutil.which("cmake")
    if not cmake:
        raise BuildError("pdeode build backend: cmake not found on PATH (Debian: apt-get install cmake; "
                         "tools/setup.sh installs everything the build needs)")
    return cmake


def _jobs():
    return os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)


def _requested_build_dir(config_settings):
    chosen = (config_settings or {}).get("build-dir") or os.environ.get("PDEODE_BUILD_DIR")
    if not chosen:
        return None
    build_dir = (SOURCE_DIR / pathlib.Path(chosen).expanduser()).resolve()  # relative: to the source tree
    if not (build_dir / "CMakeCache.txt").is_file():
        raise BuildError(f"pdeode build backend: build-dir {build_dir} is no configured CMake build folder "
                         "(no CMakeCache.txt); configure it first, or leave build-dir unset for a fresh build")
    return build_dir


def _configure(cmake, build_dir):
    _run([cmake, "-S", SOURCE_DIR, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
          f"-DPython3_EXECUTABLE={sys.executable}", "-DPDEODE_BUILD_PYTHON=ON", "-DPDEODE_BUILD_TESTS=OFF",
          "-DPDEODE_BUILD_BENCHMARKS=OFF"])


def _check_extension(staging):
    """The extension must be one the running interpreter can import: a reused build folder may have
    been configured for another Python (-DPython3_EXECUTABLE)."""
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    extensions = sorted(path.name for path in (staging / NAME).glob("_pdeode*.so"))
    if extensions != [f"_pdeode{suffix}"]:
        raise BuildError(f"pdeode build backend: the build has {extensions or 'no extension'}, but "
                         f"{sys.executable} imports _pdeode{suffix}; configure the build folder with "
                         f"-DPython3_EXECUTABLE={sys.executable}, or leave build-dir unset")


def _stage(config_settings, staging):
    """Builds (or brings up to date) and installs the wheel's files into `staging`."""
    cmake = _cmake()
    build_dir = _requested_build_dir(config_settings)
    fresh = build_dir is None
    if fresh:
        build_dir = pathlib.Path(tempfile.mkdtemp(prefix="pdeode-wheel-build-"))
    try:
        if fresh:
            _configure(cmake, build_dir)
        _run([cmake, "--build", build_dir, "--target", WHEEL_TARGET, "-j", _jobs()])
        _run([cmake, "--install", build_dir, "--component", WHEEL_COMPONENT, "--prefix", staging])
    finally:
        if fresh:
            shutil.rmtree(build_dir, ignore_errors=True)
    _check_extension(staging)


def _wheel_entries(staging):
    """(name in the wheel, file to read) for every file staged. A zip holds no symbolic links: a
    link is stored as the file it names, and the file it names is left out (the loader finds
    libpdeode by its soname, which is the link's name)."""
    files = sorted(path for path in staging.rglob("*") if path.is_file() or path.is_symlink())
    linked = {path.resolve() for path in files if path.is_symlink()}
    return [(path.relative_to(staging).as_posix(), path.resolve()) for path in files
            if path.is_symlink() or path.resolve() not in linked]


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _write_wheel(staging, wheel_directory):
    version = _version()
    wheel_name = f"{NAME}-{version}-{_tag()}.whl"
    dist_info = _dist_info_name()
    contents = [(name, source.read_bytes(), source.stat().st_mode) for name, source in _wheel_entries(staging)]
    contents += [(f"{dist_info}/METADATA", _metadata().encode(), 0o644),
                 (f"{dist_info}/WHEEL", _wheel_file().encode(), 0o644)]
    record = [_record_line(name, data) for name, data, _ in contents] + [f"{dist_info}/RECORD,,"]
    contents.append((f"{dist_info}/RECORD", ("\n".join(record) + "\n").encode(), 0o644))
    path = pathlib.Path(wheel_directory) / wheel_name
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as wheel:
        for name, data, mode in contents:
            entry = zipfile.ZipInfo(name, date_time=ZIP_TIME)
            entry.external_attr = (mode & 0o777 | 0o100000) << 16  # a regular file with its permissions
            entry.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(entry, data)
    return wheel_name


def _one_line_errors(hook):
    """A BuildError is printed as its one line and ends the hook with exit status 1: pip shows that
    line and the build's output instead of a traceback of this file."""
    def wrapped(*args, **kwargs):
        try:
            return hook(*args, **kwargs)
        except BuildError as error:
            print(error, file=sys.stderr, flush=True)
            raise SystemExit(1) from None
    wrapped.__name__, wrapped.__doc__ = hook.__name__, hook.__doc__
    return wrapped


# ---- the PEP 517 hooks -------------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


@_one_line_errors
def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = pathlib.Path(metadata_directory) / _dist_info_name()
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata())
    (dist_info / "WHEEL").write_text(_wheel_file())
    return dist_info.name


@_one_line_errors
def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    with tempfile.TemporaryDirectory(prefix="pdeode-wheel-stage-") as staging:
        staging = pathlib.Path(staging)
        _stage(config_settings, staging)
        return _write_wheel(staging, wheel_directory)


@_one_line_errors
def build_sdist(sdist_directory, config_settings=None):
    """The files git tracks (plus new ones not ignored), under pdeode-<version>/, with PKG-INFO."""
    git = shutil.which("git")
    if not git or not (SOURCE_DIR / ".git").exists():
        raise BuildError("pdeode build backend: an sdist lists its files with git; build it from a git clone")
    listed = subprocess.run([git, "-C", SOURCE_DIR, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            capture_output=True, check=True).stdout.decode().split("\0")
    base = f"{NAME}-{_version()}"
    name = f"{base}.tar.gz"
    with tarfile.open(pathlib.Path(sdist_directory) / name, "w:gz", format=tarfile.PAX_FORMAT) as sdist:
        for relative in sorted(entry for entry in listed if entry):
            path = SOURCE_DIR / relative
            if path.is_file():  # a tracked file deleted in the working tree is left out
                sdist.add(path, arcname=f"{base}/{relative}", recursive=False)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        info.mode = 0o644
        sdist.addfile(info, io.BytesIO(data))
    return name
